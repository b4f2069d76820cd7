# Screen 31 (issue 13, results/README.md section 22): decoupled at torque ceiling 75 with ground
# friction 5, the one setting of screens 27-30 under which global sensing did not lose ground
# (2 walkers of 6 against 1, every population completing). A default must serve both conditions.
# Control: screen 25's decoupled point at 75 (the same seed and budget: 5 of 6 walkers).
# Seed 2003, population 200, 6 replicates, 60 generations.
#   bipedga sweep experiments/sweeps/screen31_decoupled_friction_5.yaml --out runs/sweeps/screen31
base: ../decoupled.yaml
points:
  - {physics.friction: 5.0}
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen31),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  actuator: {max_torque: 75.0}
  ga: {generations: 60}
  network: {weight_scale: 3.0, position_input_scale: 1.0}
specs: ../../results/screens/screen31/specs
rerun_steps: 5000
