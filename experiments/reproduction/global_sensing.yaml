# The reduced budget that fits this 2-core machine (see results/README.md):
# population 100, 40 generations, 6 replicates; every other setting is the paper's default.
name: global_sensing
controller: global_sensing
ga: {population: 100, generations: 40}
run: {seed: 2003, replicates: 6, workers: 2}
record: {champion_trajectories: none}
