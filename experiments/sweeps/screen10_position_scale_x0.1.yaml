# Screen 10 (issue 13, results/README.md): global sensing's position inputs. WP and FP are the
# forward positions in ul, "proportional to position without further normalisation"; with
# weight = gene x 3 a walker 10 ul on drives its hidden neurons with up to 30 per weight, so its
# gait changes as it travels. A factor of 0.1 keeps them proportional, in about [0, 4] over a
# 5000-step walk. Screen 9's setting otherwise (torque ceiling 60, seed 2003, 60 generations).
#   bipedga sweep experiments/sweeps/screen10_position_scale_x0.1.yaml --out runs/sweeps/screen10
base: ../global_sensing.yaml
grid:
  network.position_input_scale: [0.1]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen10),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  actuator: {max_torque: 60.0}
  ga: {generations: 60}
  physics: {spinning_friction: 0.0}
  network: {weight_scale: 3.0}
specs: ../../results/screens/screen10/specs
rerun_steps: 5000
