# Screen 12 (issue 13, results/README.md): global sensing practically without its position inputs.
# With network.position_input_scale 0.001 (the field must be > 0) WP and FP stay under 0.05 over a
# 5000-step walk, so the networks see the decoupled sensors plus the yaw (WO): does the yaw input,
# or do the positions, keep screens 9 and 10 from walking? Otherwise screen 9 (τ_max 60, seed 2003).
#   bipedga sweep experiments/sweeps/screen12.yaml --out runs/sweeps/screen12
base: ../global_sensing.yaml
grid:
  network.position_input_scale: [0.001]
overrides:
  ga: {generations: 60}
rerun_steps: 5000
