# A tiny run for tests: seconds, not minutes.
name: smoke
controller: decoupled
episode:
  steps: 200
ga:
  population: 8
  generations: 3
run:
  seed: 3
  replicates: 2
  workers: 1
