# A control condition at the paper's scale (both_sides; see docs/model.md#networks for its wiring).
name: both_sides
controller: both_sides
ga:
  population: 200
  generations: 300
run:
  seed: 2003
  replicates: 6
