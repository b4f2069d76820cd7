# The paper's controls under the defaults chosen by issue 13 (results/README.md): the monolithic
# network of ref. [9], two shared-weight networks that each see both legs (the Discussion's
# "both sides"), and the decoupled network with explicit contralateral connections. Do walkers
# need the decoupling, or do the other wirings walk as often? Control: results/decoupled
# (screen 15b, whose first 60 generations are generation for generation this budget).
# Seed 2003, population 200, 6 replicates, 60 of the paper's 300 generations.
#   bipedga sweep experiments/sweeps/controls.yaml --out runs/sweeps/controls
base: ../decoupled.yaml
grid:
  controller: [monolithic, both_sides, coupled]
overrides:
  ga: {generations: 60}
rerun_steps: 5000
