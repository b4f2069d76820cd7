# A control condition at the paper's scale (coupled; see docs/model.md#networks for its wiring).
name: coupled
controller: coupled
ga:
  population: 200
  generations: 300
run:
  seed: 2003
  replicates: 6
