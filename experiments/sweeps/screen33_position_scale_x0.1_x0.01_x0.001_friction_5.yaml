# Issue 13, results/README.md section 27: global sensing's position inputs where decoupled meets its bar.
# Decoupled at torque 75 and friction 5 keeps 4 of 6 walkers at the paper's 300 generations
# (screen 31, section 26); global sensing there keeps 1 of 6 with the paper's positions (x 1,
# screen 27). The paper says only that WP and FP are "proportional to position without further
# normalization": the constant is not given. Three constants below the paper's ul, against the
# control of screen 27's friction-5 point (x 1, the same seed and budget: 2 of 6 at 60 generations).
# Seed 2003, population 200, 6 replicates, 60 generations.
#   bipedga sweep experiments/sweeps/screen33.yaml --out runs/sweeps/screen33
base: ../global_sensing.yaml
points:
  - {network.position_input_scale: 0.1}
  - {network.position_input_scale: 0.01}
  - {network.position_input_scale: 0.001}
overrides:
  actuator: {max_torque: 75.0}
  physics: {friction: 5.0}
  ga: {generations: 60}
rerun_steps: 5000
