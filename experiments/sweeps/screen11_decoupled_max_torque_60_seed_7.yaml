# Screen 11 (issue 13, results/README.md): does screen 4's result hold on other seeds? Decoupled at
# the new default torque ceiling of 60 with seed 7 (screen 2's seed: its decoupled/rearmost point,
# 3 replicates at τ_max 45, evolved no walker in 50 generations), 6 replicates, 60 generations.
#   bipedga sweep experiments/sweeps/screen11_decoupled_max_torque_60_seed_7.yaml --out runs/sweeps/screen11
base: ../decoupled.yaml
grid:
  actuator.max_torque: [60.0]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen11),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  ga: {generations: 60}
  run: {seed: 7}
  physics: {spinning_friction: 0.0}
  network: {weight_scale: 3.0, position_input_scale: 1.0}
specs: ../../results/screens/screen11/specs
rerun_steps: 5000
