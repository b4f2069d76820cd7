# The demo: one decoupled replicate at the paper's population, 31 of its 300 generations. With the
# seed of experiments/decoupled.yaml this is results/decoupled's replicate 0 (generation g of
# replicate r draws from (seed, r, g)), whose champion of generation 30 walks about 42 ul in 5000
# steps (its champion of generations 16-29 walks 18.2 ul and falls at step 2347).
# Everything not written here takes its default (see `bipedga validate experiments/quick.yaml`).
name: quick
controller: decoupled
ga:
  population: 200
  generations: 31
run:
  seed: 2003
  replicates: 1
  workers: 2
