# Screen 19 (issue 14 and 13, results/README.md section 12): PyBullet's MLCP projected Gauss-Seidel
# constraint solver, a change of the physics, not a setting at equal science. It costs 0.64 of the
# default solver per step, but open-loop hip sinusoids travel a median 175 % farther under it and
# 29 of 72 change class (benchmarks/physics_settings.py), as if the feet slipped less than under the
# default's 50 sequential-impulse sweeps. Does walking evolve under it, and does
# global sensing walk? Controls: screen 15b at generation 60 (decoupled, 3 of 6) and screen 16
# (global sensing, 0 of 6). Seed 2003, population 200, 6 replicates, 60 generations.
#   bipedga sweep experiments/sweeps/screen19_mlcp_pgs_solver_by_controller.yaml --out runs/sweeps/screen19
base: ../decoupled.yaml
grid:
  controller: [decoupled, global_sensing]
  physics.constraint_solver: [mlcp_pgs]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen19),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  ga: {generations: 60}
  actuator: {max_torque: 60.0}
  network: {weight_scale: 3.0, position_input_scale: 1.0}
specs: ../../results/screens/screen19/specs
rerun_steps: 5000
