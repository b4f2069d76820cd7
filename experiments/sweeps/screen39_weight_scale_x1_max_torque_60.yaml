# Screen 39 (issue 13, results/README.md section 33): does weight = gene x 1 need torque 75?
# Torque 75 became the working ceiling for global sensing with weight x 3 (section 19: at 60 its
# populations fall inside the evaluation); the defaults keep 60 as nearer the paper's "relatively
# low". Screen 37 found robust, paper-speed global-sensing walkers at x 1 and torque 75. If x 1
# walks at 60 too, the defaults can change the weight scale alone (and global sensing's positions).
# Global sensing, positions x 0.001, weight x 1, torque 60. Control: screen 37's x 1 point at 75
# (runs/ext/gs_w1_300, generation 59). Seed 2003, population 200, 6 replicates, 60 generations.
#   bipedga sweep experiments/sweeps/screen39_weight_scale_x1_max_torque_60.yaml --out runs/sweeps/screen39
base: ../global_sensing.yaml
points:
  - {actuator.max_torque: 60.0}
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen39),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  network: {weight_scale: 1.0, position_input_scale: 0.001}
  ga: {generations: 60}
specs: ../../results/screens/screen39/specs
rerun_steps: 5000
