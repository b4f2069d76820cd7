# The paper's controls under the defaults chosen by issue 13 (results/README.md): the monolithic
# network of ref. [9], two shared-weight networks that each see both legs (the Discussion's
# "both sides"), and the decoupled network with explicit contralateral connections. Do walkers
# need the decoupling, or do the other wirings walk as often?
# Seed 2003, population 200, 6 replicates, 150 of the paper's 300 generations: under weight = gene
# (the default since 2026-12-20) the first 50-55 generations are the airborne plateau (results/README.md
# section 32), so 60 would measure the plateau rather than the wiring. Control: results/decoupled's
# run at generation 150 (its evolution files, runs/ext/dec_w1_300, classed by studies/champions_by_generation.py
# at 149: 6 of 6 walk 5000 steps).
#   bipedga sweep experiments/sweeps/controls_wiring_by_controller.yaml --out runs/sweeps/controls
base: ../decoupled.yaml
grid:
  controller: [monolithic, both_sides, coupled]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/controls_w1),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  ga: {generations: 150}
specs: ../../results/screens/controls_w1/specs
rerun_steps: 5000
