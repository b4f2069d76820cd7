# Screen 19 (issue 14 and 13, results/README.md section 12): PyBullet's MLCP projected Gauss-Seidel
# constraint solver, a change of the physics, not a setting at equal science. It costs 0.64 of the
# default solver per step, but open-loop hip sinusoids travel a median 175 % farther under it and
# 29 of 72 change class (benchmarks/physics_settings.py), as if the feet slipped less than under the
# default's 50 sequential-impulse sweeps. Does walking evolve under it, and does
# global sensing walk? Controls: screen 15b at generation 60 (decoupled, 3 of 6) and screen 16
# (global sensing, 0 of 6). Seed 2003, population 200, 6 replicates, 60 generations.
#   bipedga sweep experiments/sweeps/screen19.yaml --out runs/sweeps/screen19
base: ../decoupled.yaml
grid:
  controller: [decoupled, global_sensing]
  physics.constraint_solver: [mlcp_pgs]
overrides:
  ga: {generations: 60}
rerun_steps: 5000
