# Screen 15 (issue 13, results/README.md): torsional friction at the feet. A cylinder foot touches the
# ground at one point in most steps, and PyBullet's spinning friction is 0, so nothing but the other
# foot resists the stance foot's turn about the vertical; at 300 generations the decoupled champions
# trade heading for speed and twist off in 5000-step re-runs. Does a gait evolved against torsional
# friction hold its heading? 0.2 is a foot lying along its whole length (friction x length / 4).
# Control: results/decoupled's generation-59 champions (spinning friction 0; studies/champions_by_generation.py).
# One point first, the strongest reading (a foot that cannot pivot on its contact). Otherwise the
# defaults (decoupled, τ_max 60, seed 2003, population 200, 6 replicates, 60 generations).
#   bipedga sweep experiments/sweeps/screen15_spinning_friction_0.2.yaml --out runs/sweeps/screen15
base: ../decoupled.yaml
grid:
  physics.spinning_friction: [0.2]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen15),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  ga: {generations: 60}
  actuator: {max_torque: 60.0}
  network: {weight_scale: 3.0, position_input_scale: 1.0}
specs: ../../results/screens/screen15/specs
rerun_steps: 5000
