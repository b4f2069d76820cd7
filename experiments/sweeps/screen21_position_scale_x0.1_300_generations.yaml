# Screen 21 (issue 13, results/README.md): global sensing's position inputs on the scale of the
# evaluation, at the paper's budget. The paper's WP and FP are "proportional to position without
# further normalisation"; the constant is not given, and bipedga's default reads it as 1 (ul). At
# weight = gene x 3 a position of 5 ul drives a hidden neuron by up to 15, so by mid-evaluation the
# positions saturate the networks and the gait changes as the biped travels: under the defaults, 1
# of 6 final champions walks and 3 fall inside the 2000 steps (results/global_sensing). At x 0.1 a
# position of the evaluation's distance (about 10 ul) reads about 1, the range of every other sensor. 60-generation screens understate global sensing (its
# one walker under the defaults came at generation 267), so this runs the paper's 300.
# Control: results/global_sensing (x 1), the same seed.
#   bipedga sweep experiments/sweeps/screen21_position_scale_x0.1_300_generations.yaml --out runs/sweeps/screen21
base: ../global_sensing.yaml
grid:
  network.position_input_scale: [0.1]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen21),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  actuator: {max_torque: 60.0}
  network: {weight_scale: 3.0}
specs: ../../results/screens/screen21/specs
rerun_steps: 5000
