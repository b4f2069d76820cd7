# Screen 18 (issue 13, results/README.md section 9): global sensing practically without the
# position inputs, at the default torsional friction 0.2. At 0 (screens 12 and 14b) the paper's
# |Δyaw| heading gave 1 of 6 walkers with 4 twisting off, the mirrored heading 3 of 6 with none;
# at 0.2 with the paper's positions (screen 16) 0 of 6 walk and none twists. Does a foot that
# resists the pivot let global sensing walk once the positions no longer act as a clock, and does
# the heading input still matter when the foot itself stops the twist? Control: screen 16.
# Otherwise the defaults (seed 2003, population 200, 6 replicates, 60 of the 300 generations).
#   bipedga sweep experiments/sweeps/screen18_heading_input_positions_x0.001.yaml --out runs/sweeps/screen18
base: ../global_sensing.yaml
grid:
  network.heading_input: [magnitude, mirrored]
  network.position_input_scale: [0.001]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen18),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  ga: {generations: 60}
  actuator: {max_torque: 60.0}
  network: {weight_scale: 3.0}
specs: ../../results/screens/screen18/specs
rerun_steps: 5000
