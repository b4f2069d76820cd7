# Issue 13, results/README.md section 27: global sensing's position inputs where decoupled meets its bar.
# Decoupled at torque 75 and friction 5 keeps 4 of 6 walkers at the paper's 300 generations
# (screen 31, section 26); global sensing there keeps 1 of 6 with the paper's positions (x 1,
# screen 27). The paper says only that WP and FP are "proportional to position without further
# normalization": the constant is not given. Three constants below the paper's ul, against the
# control of screen 27's friction-5 point (x 1, the same seed and budget: 2 of 6 at 60 generations).
# Seed 2003, population 200, 6 replicates, 60 generations.
#   bipedga sweep experiments/sweeps/screen33_position_scale_x0.1_x0.01_x0.001_friction_5.yaml --out runs/sweeps/screen33
base: ../global_sensing.yaml
points:
  - {network.position_input_scale: 0.1}
  - {network.position_input_scale: 0.01}
  - {network.position_input_scale: 0.001}
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen33),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  actuator: {max_torque: 75.0}
  physics: {friction: 5.0}
  ga: {generations: 60}
  network: {weight_scale: 3.0}
specs: ../../results/screens/screen33/specs
rerun_steps: 5000
