# A screening sweep of the torque ceiling (docs/sweeps.md): the paper's decoupled experiment at a
# screening budget, 3 replicates per point with the same seeds, each champion re-run for 5000 steps.
#   bipedga sweep experiments/sweeps/example_max_torque.yaml --out runs/sweeps/torque
# What it depends on (issue 28): today's defaults, on purpose (the README's example: nothing stored was made by it,
# so it pins nothing, and sweep says so when it runs). A sweep whose results are kept pins its settings:
# see results/screens/*/sweep.yaml.
base: ../decoupled.yaml
grid:
  actuator.max_torque: [30, 45, 60]
overrides:
  ga: {population: 60, generations: 30}
  run: {seed: 1, replicates: 3}
rerun_steps: 5000
