# Issue 13, results/README.md section 21: what makes a global-sensing gait outlast the evaluation.
# At torque ceiling 75 all six global-sensing populations of the paper's budget complete the 2000
# steps, and 4 of 6 final champions stop soon after them (steps 2105-2947, section 19). One setting
# at a time that could make gaits recover rather than end where the evaluation ends, against the
# control of screen 25 (global sensing, torque 75, the same seed and budget: 1 of 6 walkers).
# Seed 2003, population 200, 6 replicates, 60 generations.
# This one: weight = gene x 2 (default x 3): the positions drive a hidden neuron by at most 2 per ul.
#   bipedga sweep experiments/sweeps/screen30_weight_scale_x2.yaml --out runs/sweeps/screen30
base: ../global_sensing.yaml
grid:
  network.weight_scale: [2.0]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen30),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  actuator: {max_torque: 75.0}
  ga: {generations: 60}
  network: {position_input_scale: 1.0}
specs: ../../results/screens/screen30/specs
rerun_steps: 5000
