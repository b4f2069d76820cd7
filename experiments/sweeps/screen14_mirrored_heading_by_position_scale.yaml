# Screen 14 (issue 13, results/README.md): global sensing with a signed, mirrored heading input.
# The paper's WO is |yaw - initial yaw| in [0, 0.9], the same for both legs: it says how far the biped
# veered, not to which side, and in screen 12 four of five stepping champions twisted off course.
# network.heading_input 'mirrored' gives each leg's network the signed turn toward its own side.
# Crossed with the position inputs as the paper has them (x 1, screen 9: 0 of 6 walkers) and
# practically without them (x 0.001, screen 12: 1 of 6). Otherwise screen 9 (τ_max 60, seed 2003,
# population 200, 6 replicates, 60 of the 300 generations).
#   bipedga sweep experiments/sweeps/screen14_mirrored_heading_by_position_scale.yaml --out runs/sweeps/screen14
base: ../global_sensing.yaml
grid:
  network.heading_input: [mirrored]
  network.position_input_scale: [1.0, 0.001]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen14),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  ga: {generations: 60}
  actuator: {max_torque: 60.0}
  physics: {spinning_friction: 0.0}
  network: {weight_scale: 3.0}
specs: ../../results/screens/screen14/specs
rerun_steps: 5000
