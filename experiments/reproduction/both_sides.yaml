# The reduced budget that fits this 2-core machine (see results/README.md):
# population 100, 40 generations, 6 replicates (3 run first, 3 added with resume --replicates 6);
# every other setting is the paper's default.
name: both_sides
controller: both_sides
ga: {population: 100, generations: 40}
run: {seed: 2003, replicates: 6, workers: 2}
record: {champion_trajectories: none}
