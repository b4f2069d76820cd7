# Screen 32 (issue 13, results/README.md section 23): global sensing's position inputs at torque 75.
# Freezing WP and FP at step 2000 (studies/position_clock_shift.py) turns 9 of the 13 champions of screens
# 27-30 that complete the 5000 steps but stop stepping into walkers: their rhythm runs down as
# the positions push its neuron out of its range. Two readings of "proportional to position"
# that take the clock away: positions x 0.001 (practically none), and x 10, at which a
# position's pull saturates a neuron within the first ul and then stays constant. At 60 (screens
# 18 and 24) neither walked. Control: screen 25's global-sensing point at 75 (1 of 6 walkers).
# Seed 2003, population 200, 6 replicates, 60 generations.
#   bipedga sweep experiments/sweeps/screen32_position_scale_x0.001_x10.yaml --out runs/sweeps/screen32
base: ../global_sensing.yaml
points:
  - {network.position_input_scale: 0.001}
  - {network.position_input_scale: 10.0}
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen32),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  actuator: {max_torque: 75.0}
  ga: {generations: 60}
  network: {weight_scale: 3.0}
specs: ../../results/screens/screen32/specs
rerun_steps: 5000
