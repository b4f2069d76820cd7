# Screen 4 (issue 13, results/README.md): the torque ceiling under the rearmost fitness. tau_max
# 45 was chosen under the waist fitness (at 30 a forward fall paid almost as well as walking);
# open-loop hip sinusoids walk 4.3 ul at 30 and 10.5 ul at 45 in 2000 steps, so a higher
# ceiling may make walking pay more than the lunge optimum of the τ_max-45 paper-budget run.
# Same seed, population and 60 generations as screen 3; the control is that run's own first 60
# generations (results/screens/control_generation59.csv, from studies/champions_by_generation.py).
#   bipedga sweep experiments/sweeps/screen4_max_torque_30_60.yaml --out runs/sweeps/screen4
base: ../decoupled.yaml
grid:
  actuator.max_torque: [30.0, 60.0]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen4),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  ga: {generations: 60}
  physics: {spinning_friction: 0.0}
  network: {weight_scale: 3.0, position_input_scale: 1.0}
specs: ../../results/screens/screen4/specs
rerun_steps: 5000
