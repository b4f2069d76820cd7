# Screen 9 (issue 13, results/README.md): global sensing at screen 4's torque ceiling of 60, the
# paper's population and seed of experiments/global_sensing.yaml (2003), 6 replicates, its first
# 60 generations (extend a point to the paper's 300 with `bipedga resume DIR --generations 300`).
#   bipedga sweep experiments/sweeps/screen9_global_sensing_max_torque_60.yaml --out runs/sweeps/screen9
base: ../global_sensing.yaml
grid:
  actuator.max_torque: [60.0]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen9),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  ga: {generations: 60}
  physics: {spinning_friction: 0.0}
  network: {weight_scale: 3.0, position_input_scale: 1.0}
specs: ../../results/screens/screen9/specs
rerun_steps: 5000
