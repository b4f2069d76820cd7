# Screen 40 (issue 13, results/README.md section 36): gene -> weight between the new default (x 1)
# and the old (x 3). Screen 37 ran x 1 (now the default: results/decoupled and
# results/global_sensing) but never its x 2 point. Is x 1 a peak, or the edge of a plateau that
# x 2 shares? Both conditions at x 2 under today's defaults (torque 75, positions x 0.001).
# Controls: results/decoupled and results/global_sensing at generation 60
# (champions_by_generation_5000.csv: 3 of 6 and 5 of 6 walk 5000 steps).
# Seed 2003, population 200, 6 replicates, 60 generations; champions re-run for 5000 steps.
#   bipedga sweep experiments/sweeps/screen40_weight_scale_x2_by_controller.yaml --out runs/sweeps/screen40
base: ../decoupled.yaml
grid:
  controller: [decoupled, global_sensing]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen40),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  network: {weight_scale: 2.0}
  ga: {generations: 60}
specs: ../../results/screens/screen40/specs
rerun_steps: 5000
