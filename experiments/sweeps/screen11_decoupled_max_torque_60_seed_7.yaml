# Screen 11 (issue 13, results/README.md): does screen 4's result hold on other seeds? Decoupled at
# the new default torque ceiling of 60 with seed 7 (screen 2's seed: its decoupled/rearmost point,
# 3 replicates at τ_max 45, evolved no walker in 50 generations), 6 replicates, 60 generations.
#   bipedga sweep experiments/sweeps/screen11.yaml --out runs/sweeps/screen11
base: ../decoupled.yaml
grid:
  actuator.max_torque: [60.0]
overrides:
  ga: {generations: 60}
  run: {seed: 7}
rerun_steps: 5000
