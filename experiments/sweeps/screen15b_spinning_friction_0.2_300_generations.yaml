# Screen 15b (issue 13, results/README.md section 7): screen 15 (decoupled, torsional friction 0.2)
# at the paper's 300 generations. results/decoupled (spinning friction 0) had 4 of 6 walkers at
# generations 60-200 and 1 of 6 at 300: between generations 200 and 250 two champions gained
# 0.10-0.15 ul inside the 2000-step evaluation with gaits that twist off or fall after step 3800.
# Screen 15 had no twister at 60 generations. Does a foot that cannot pivot keep the walkers to the
# end? Its first 60 generations are screen 15's, generation for generation (same seed and spec).
#   bipedga sweep experiments/sweeps/screen15b_spinning_friction_0.2_300_generations.yaml --out runs/sweeps/screen15b
base: ../decoupled.yaml
grid:
  physics.spinning_friction: [0.2]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen15b),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  ga: {generations: 300}
  actuator: {max_torque: 60.0}
  network: {weight_scale: 3.0, position_input_scale: 1.0}
specs: ../../results/screens/screen15b/specs
rerun_steps: 5000
