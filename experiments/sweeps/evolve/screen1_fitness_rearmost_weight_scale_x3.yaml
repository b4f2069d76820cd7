# Screen 1 (issue 13): does the fitness point (waist vs the feet's mean) and the gene->weight
# scale decide whether walking evolves? Population 200 (the paper's), 50 generations, 3 replicates.
name: s1_rearmost_x3
controller: decoupled
network:
  weight_scale: 3
episode:
  fitness: rearmost
ga:
  population: 200
  generations: 50
run:
  seed: 7
  replicates: 3
