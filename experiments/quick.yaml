# The demo: one decoupled replicate at the paper's population, 80 of its 300 generations. With the
# seed of experiments/decoupled.yaml this is results/decoupled's replicate 0 (generation g of
# replicate r draws from (seed, r, g)). Its first 50 generations sit on the airborne plateau
# (weak weight = gene networks lift both feet at step 12: results/README.md, section 32); its
# champion walks from generation 65 on, and that of generation 80 walks about 23 ul in 5000 steps.
# Everything not written here takes its default (see `bipedga validate experiments/quick.yaml`).
name: quick
controller: decoupled
ga:
  population: 200
  generations: 80
run:
  seed: 2003
  replicates: 1
  workers: 2
