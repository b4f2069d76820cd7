# Screen 8 (issue 13, results/README.md): the torque ceiling between screen 4's 45 and 60. At 60
# the stance hip roll can hold the body on one leg by force (about 57 is needed), so a gait need
# not rock; 50 and 55 keep the ceiling below that. Same seed, population and 60 generations as
# screens 3-4 (control: results/screens/control_generation59.csv).
#   bipedga sweep experiments/sweeps/screen8_max_torque_50_55.yaml --out runs/sweeps/screen8
base: ../decoupled.yaml
grid:
  actuator.max_torque: [50.0, 55.0]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen8),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  ga: {generations: 60}
  physics: {spinning_friction: 0.0}
  network: {weight_scale: 3.0, position_input_scale: 1.0}
specs: ../../results/screens/screen8/specs
rerun_steps: 5000
