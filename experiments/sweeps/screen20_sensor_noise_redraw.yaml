# Screen 20 (issue 13, results/README.md): a noise stream redrawn every generation, a named option
# beyond the paper. Screen 17's one fixed stream made gaits that tolerate noise of that size (9 of 18
# re-runs walk in streams they never saw, against 2 of 24 for noise-free champions) but only 2 of its
# 6 champions walk without noise: they were selected on one draw of the noise. With
# episode.sensor_noise_redraw generation g evaluates in stream g (seed 0 + g), and the kept genomes
# are scored again in it, so a genome survives only by walking in draw after draw. Controls: screen
# 17 (the fixed stream) and screen 15b's generation-59 champions (no noise), the same seed and budget.
# The sweep re-runs each champion in the stream it was scored in; the notebook adds re-runs without
# noise (the paper's world) and in unseen streams.
#   bipedga sweep experiments/sweeps/screen20_sensor_noise_redraw.yaml --out runs/sweeps/screen20
base: ../decoupled.yaml
grid:
  episode.sensor_noise_redraw: [true]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen20),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  episode: {sensor_noise: 0.02}
  ga: {generations: 60}
  actuator: {max_torque: 60.0}
  network: {weight_scale: 3.0, position_input_scale: 1.0}
specs: ../../results/screens/screen20/specs
rerun_steps: 5000
