# Screen 2 (issue 13, results/README.md): on the final engine settings (merged legs, 10 solver
# iterations), which fitness point lets walking evolve, for both of the paper's conditions?
# Weight = gene x 3 (the one lead of earlier screens), the paper's population of 200, 50 of its
# 300 generations, 3 replicates with common seeds; champions re-run and classed over 5000 steps.
#   bipedga sweep experiments/sweeps/screen2_controller_by_fitness.yaml --out runs/sweeps/screen2
base: ../decoupled.yaml
grid:
  controller: [decoupled, global_sensing]
  episode.fitness: [rearmost, waist]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen2),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  network: {weight_scale: 3, position_input_scale: 1.0}
  ga: {population: 200, generations: 50}
  run: {seed: 7, replicates: 3}
  actuator: {max_torque: 45.0}
  physics: {spinning_friction: 0.0}
specs: ../../results/screens/screen2/specs
rerun_steps: 5000
