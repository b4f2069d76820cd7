# The sweep the tests run: two torque ceilings, one replicate each, seconds in all.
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
