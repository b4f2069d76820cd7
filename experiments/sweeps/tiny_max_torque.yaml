# The sweep the tests run: two torque ceilings, one replicate each, seconds in all.
# What it depends on (issue 28): today's defaults, on purpose (the tests' fixture: nothing stored was made by it,
# so it pins nothing, and sweep says so when it runs). A sweep whose results are kept pins its settings:
# see results/screens/*/sweep.yaml.
spec:
  name: tiny-sweep
  controller: decoupled
  episode: {steps: 200}
  run: {seed: 5, replicates: 1, workers: 2}
grid:
  actuator.max_torque: [30, 45]
overrides:
  ga: {population: 6, generations: 3}
rerun_steps: 400
