# Screen 13 (issue 13, results/README.md): global sensing's position inputs x 1/3, which undoes
# the x 3 weight scale for them alone (a position of p ul enters a hidden neuron with up to p,
# as with weight = gene). Between screen 9 (x 1) and screen 10 (x 0.1); otherwise the same
# (τ_max 60, seed 2003, 6 replicates, 60 generations).
#   bipedga sweep experiments/sweeps/screen13_position_scale_x0.333.yaml --out runs/sweeps/screen13
base: ../global_sensing.yaml
grid:
  network.position_input_scale: [0.333333]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen13),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  ga: {generations: 60}
  actuator: {max_torque: 60.0}
  physics: {spinning_friction: 0.0}
  network: {weight_scale: 3.0}
specs: ../../results/screens/screen13/specs
rerun_steps: 5000
