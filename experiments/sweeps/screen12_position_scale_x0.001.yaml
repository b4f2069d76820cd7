# Screen 12 (issue 13, results/README.md): global sensing practically without its position inputs.
# With network.position_input_scale 0.001 (the field must be > 0) WP and FP stay under 0.05 over a
# 5000-step walk, so the networks see the decoupled sensors plus the yaw (WO): does the yaw input,
# or do the positions, keep screens 9 and 10 from walking? Otherwise screen 9 (τ_max 60, seed 2003).
#   bipedga sweep experiments/sweeps/screen12_position_scale_x0.001.yaml --out runs/sweeps/screen12
base: ../global_sensing.yaml
grid:
  network.position_input_scale: [0.001]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen12),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  ga: {generations: 60}
  actuator: {max_torque: 60.0}
  physics: {spinning_friction: 0.0}
  network: {weight_scale: 3.0}
specs: ../../results/screens/screen12/specs
rerun_steps: 5000
