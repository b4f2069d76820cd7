# Screen 2 (issue 13, results/README.md): on the final engine settings (merged legs, 10 solver
# iterations), which fitness point lets walking evolve, for both of the paper's conditions?
# Weight = gene x 3 (the one lead of earlier screens), the paper's population of 200, 50 of its
# 300 generations, 3 replicates with common seeds; champions re-run and classed over 5000 steps.
#   bipedga sweep experiments/sweeps/screen2.yaml --out runs/sweeps/screen2
base: ../decoupled.yaml
grid:
  controller: [decoupled, global_sensing]
  episode.fitness: [rearmost, waist]
overrides:
  network: {weight_scale: 3}
  ga: {population: 200, generations: 50}
  run: {seed: 7, replicates: 3}
rerun_steps: 5000
