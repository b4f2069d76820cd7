# Screen 9 (issue 13, results/README.md): global sensing at screen 4's torque ceiling of 60, the
# paper's population and seed of experiments/global_sensing.yaml (2003), 6 replicates, its first
# 60 generations (extend a point to the paper's 300 with `bipedga resume DIR --generations 300`).
#   bipedga sweep experiments/sweeps/screen9.yaml --out runs/sweeps/screen9
base: ../global_sensing.yaml
grid:
  actuator.max_torque: [60.0]
overrides:
  ga: {generations: 60}
rerun_steps: 5000
