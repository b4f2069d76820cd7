# Screen 8 (issue 13, results/README.md): the torque ceiling between screen 4's 45 and 60. At 60
# the stance hip roll can hold the body on one leg by force (about 57 is needed), so a gait need
# not rock; 50 and 55 keep the ceiling below that. Same seed, population and 60 generations as
# screens 3-4 (control: results/screens/control_generation59.csv).
#   bipedga sweep experiments/sweeps/screen8.yaml --out runs/sweeps/screen8
base: ../decoupled.yaml
grid:
  actuator.max_torque: [50.0, 55.0]
overrides:
  ga: {generations: 60}
rerun_steps: 5000
