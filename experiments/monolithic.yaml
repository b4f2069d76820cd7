# A control condition at the paper's scale (monolithic; see docs/model.md#networks for its wiring).
name: monolithic
controller: monolithic
ga:
  population: 200
  generations: 300
run:
  seed: 2003
  replicates: 6
