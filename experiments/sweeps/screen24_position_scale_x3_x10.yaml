# Screen 24 (issue 13, results/README.md section 17): the constant of global sensing's position
# inputs, above 1. The paper's WP and FP are "proportional to position without further
# normalization": the constant is open, and bipedga reads it as 1 (x 0.001, 0.1 and 1/3 are
# screened: sections 5, 9 and 14). studies/position_input_scaling.py shows that under the defaults the
# non-walking champions are tuned to the exact positions they saw: with the inputs x 0.9 or x 1.1
# (nothing else changed) all 10 of their re-runs end sooner (steps 701-1764, against 1516-2778 at
# x 1), while the one walker completes 5000 steps from x 0.8 to x 1.1. With a large constant a position
# saturates any neuron it feeds within the first ul of travel, so it cannot serve as a clock, and
# only a weighted difference FP - WP (the phase of the gait, the paper's stated purpose for them)
# stays informative. A first round at the screening budget. Controls: screen 16 (x 1, 0 of 6 at
# 60 generations) and screen 15b at generation 60 (decoupled, 3 of 6).
# Seed 2003, population 200, 6 replicates, 60 generations.
#   bipedga sweep experiments/sweeps/screen24_position_scale_x3_x10.yaml --out runs/sweeps/screen24
base: ../global_sensing.yaml
grid:
  network.position_input_scale: [3.0, 10.0]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen24),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  ga: {generations: 60}
  actuator: {max_torque: 60.0}
  network: {weight_scale: 3.0}
specs: ../../results/screens/screen24/specs
rerun_steps: 5000
