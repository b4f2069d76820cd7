# The demo: one decoupled replicate at the paper's population, 25 of its 300 generations (48 s
# of evolution on 2 idle cores, 2287 evaluations). With the seed of experiments/decoupled.yaml this is
# results/decoupled's replicate 0 (generation g of replicate r draws from (seed, r, g)), whose
# champion first walks at generation 16 and, by generation 24, walks about 26 ul in 5000 steps.
# Everything not written here takes its default (see `bipedga validate experiments/quick.yaml`).
name: quick
controller: decoupled
ga:
  population: 200
  generations: 25
run:
  seed: 2003
  replicates: 1
  workers: 2
