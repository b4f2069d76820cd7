# Screen 31 (issue 13, results/README.md section 22): decoupled at torque ceiling 75 with ground
# friction 5, the one setting of screens 27-30 under which global sensing did not lose ground
# (2 walkers of 6 against 1, every population completing). A default must serve both conditions.
# Control: screen 25's decoupled point at 75 (the same seed and budget: 5 of 6 walkers).
# Seed 2003, population 200, 6 replicates, 60 generations.
#   bipedga sweep experiments/sweeps/screen31.yaml --out runs/sweeps/screen31
base: ../decoupled.yaml
points:
  - {physics.friction: 5.0}
overrides:
  actuator: {max_torque: 75.0}
  ga: {generations: 60}
rerun_steps: 5000
