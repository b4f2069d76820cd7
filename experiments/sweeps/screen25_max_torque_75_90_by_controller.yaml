# Screen 25 (issue 13, results/README.md sections 18-19): torque ceilings above 60. The default
# actuator.max_torque 60 [U] is the least ceiling of those screened at which walkers evolved
# (screens 4 and 8: 30, 45, 50, 55 gave 0-1 of 6, 60 gave 4 of 6) and about the least at which
# the stance hip roll can carry the body on one leg (about 57 is needed). No ceiling above 60 has
# been run. A gait on a body at the edge of what it can carry may be what makes the champions so
# fragile (they fall inside or just after the evaluation, and 10 of 10 end sooner when the
# position inputs change by a tenth: studies/position_input_scaling.py). The paper says only
# "relatively low". Both conditions, a first round at the screening budget. Controls (x 60, the
# same seed and budget): screen 15b at generation 60 (decoupled, 3 of 6) and screen 16 (global
# sensing, 0 of 6). Seed 2003, population 200, 6 replicates, 60 generations.
#   bipedga sweep experiments/sweeps/screen25_max_torque_75_90_by_controller.yaml --out runs/sweeps/screen25
base: ../decoupled.yaml
grid:
  controller: [decoupled, global_sensing]
  actuator.max_torque: [75.0, 90.0]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen25),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  ga: {generations: 60}
  network: {weight_scale: 3.0, position_input_scale: 1.0}
specs: ../../results/screens/screen25/specs
rerun_steps: 5000
