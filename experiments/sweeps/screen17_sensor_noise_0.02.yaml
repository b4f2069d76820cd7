# Screen 17 (issue 13, results/README.md section 10): selection that sees robustness, a named option
# beyond the paper. The evolved walkers are fragile (section 7: a sensor noise of 0.02 stops 4 of 10
# re-runs of the decoupled walker at torsional friction 0), and the failure left under the defaults
# is the late loss: champions that complete the 2000-step evaluation and fall after it (screen 15b:
# 3 of 6 at generation 60; screen 18: 6 of 6 in global sensing without the positions). With
# episode.sensor_noise every evaluation senses through one fixed noise stream (std 0.02, 1 % of a
# sensor's range). Control: screen 15b's generation-59 champions (3 of 6 walkers, 2 fall after
# step 2000), the same seed and budget without the noise.
# The sweep re-runs champions with the spec's own noise (the world they were evolved in); the
# notebook adds re-runs without it.
#   bipedga sweep experiments/sweeps/screen17_sensor_noise_0.02.yaml --out runs/sweeps/screen17
base: ../decoupled.yaml
grid:
  episode.sensor_noise: [0.02]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen17),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  ga: {generations: 60}
  actuator: {max_torque: 60.0}
  network: {weight_scale: 3.0, position_input_scale: 1.0}
specs: ../../results/screens/screen17/specs
rerun_steps: 5000
