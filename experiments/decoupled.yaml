# The paper's experiment at its own scale: population 200, 300 generations, 6 replicates, 2000 steps.
# About an hour per replicate on this 2-core machine.
name: decoupled
controller: decoupled
ga:
  population: 200
  generations: 300
episode:
  steps: 2000
run:
  seed: 2003
  replicates: 6
