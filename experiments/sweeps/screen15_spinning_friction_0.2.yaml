# Screen 15 (issue 13, results/README.md): torsional friction at the feet. A cylinder foot touches the
# ground at one point in most steps, and PyBullet's spinning friction is 0, so nothing but the other
# foot resists the stance foot's turn about the vertical; at 300 generations the decoupled champions
# trade heading for speed and twist off in 5000-step re-runs. Does a gait evolved against torsional
# friction hold its heading? 0.2 is a foot lying along its whole length (friction x length / 4).
# Control: results/decoupled's generation-59 champions (spinning friction 0; champions_at.py).
# One point first, the strongest reading (a foot that cannot pivot on its contact). Otherwise the
# defaults (decoupled, τ_max 60, seed 2003, population 200, 6 replicates, 60 generations).
#   bipedga sweep experiments/sweeps/screen15.yaml --out runs/sweeps/screen15
base: ../decoupled.yaml
grid:
  physics.spinning_friction: [0.2]
overrides:
  ga: {generations: 60}
rerun_steps: 5000
