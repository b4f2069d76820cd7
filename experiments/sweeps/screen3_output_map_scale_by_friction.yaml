# Screen 3 (issue 13, results/README.md): does the lab's pure-scale motor map (knee straight for
# half of its outputs) and a near no-slip friction get the paper's GA past the lunge optimum?
# Decoupled, the paper's population and seed of experiments/decoupled.yaml (2003), 6 replicates,
# 60 generations: generation g of replicate r draws from (seed, r, g), so the control point
# (output_map range, friction 1, τ_max 45) is the first 60 generations of the τ_max-45 run
# (results/previous_defaults/decoupled_tau45, evolution files in git history), and a point's
# run directory can be extended to the full 300 with `bipedga resume DIR --generations 300`.
#   bipedga sweep experiments/sweeps/screen3_output_map_scale_by_friction.yaml --out runs/sweeps/screen3
base: ../decoupled.yaml
grid:
  actuator.output_map: [scale]
  physics.friction: [1.0, 5.0]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen3),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  ga: {generations: 60}
  actuator: {max_torque: 45.0}
  physics: {spinning_friction: 0.0}
  network: {weight_scale: 3.0, position_input_scale: 1.0}
specs: ../../results/screens/screen3/specs
rerun_steps: 5000
