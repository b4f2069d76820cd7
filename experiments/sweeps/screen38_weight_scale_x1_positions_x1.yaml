# Screen 38 (issue 13, results/README.md section 32): global sensing with the paper's own inputs
# once weight = gene x 1. The positions WP and FP were taken down to x 0.001 (screens 24, 32, 33)
# because, with every weight = gene x 3, inputs that grow without bound as the biped travels
# drive its neurons into a clock that ends the gait (sections 17, 23). Screen 37 found that the
# literal reading, weight = gene, evolves robust, paper-speed walkers for global sensing at x 0.001
# (3 of the first 4 replicates: 9.0-9.2 ul in 2000 steps, 22.9-23.5 in 5000, all last 20000 steps).
# Whether it also walks with the positions the paper feeds ("proportional to position without
# further normalization", x 1) decides whether the positions' constant must stay a departure.
# Control: screen 37's x 0.001 point. Seed 2003, population 200, 6 replicates, 60 generations.
#   bipedga sweep experiments/sweeps/screen38_weight_scale_x1_positions_x1.yaml --out runs/sweeps/screen38
base: ../global_sensing.yaml
points:
  - {network.position_input_scale: 1.0}
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen38),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  actuator: {max_torque: 75.0}
  network: {weight_scale: 1.0}
  ga: {generations: 60}
specs: ../../results/screens/screen38/specs
rerun_steps: 5000
