# Screen 36 (issue 13, results/README.md section 31): link damping 0.2 for decoupled, at the
# paper's 300 generations. Screen 35 found that link damping 0.2 gave global sensing (positions
# x 0.001, torque 75) the most walkers that last 20000 steps at 60 generations (3 of 6, against
# 1 of 6 at PyBullet's 0.04), and its point is being extended to 300 generations
# (runs/ext/gs_damp02_300). Damping can only become a default if decoupled keeps its bar
# (4 of 6 at 300 generations) under it too, so this is decoupled under the same candidate set:
# torque 75, link damping 0.2, positions x 0.001 (decoupled has no position inputs, the field
# is set only so that the two conditions differ in the controller alone).
# Control: results/README.md section 19 (decoupled, torque 75, damping 0.04): 3 of 6 at 300.
# Seed 2003, population 200, 6 replicates, 300 generations; champions re-run for 5000 steps
# here, classed by generation with studies/champions_by_generation.py (--steps 5000 and 20000).
#   bipedga sweep experiments/sweeps/screen36_decoupled_link_damping_0.2_300_generations.yaml --out runs/sweeps/screen36
base: ../decoupled.yaml
points:
  - {physics.linear_damping: 0.2, physics.angular_damping: 0.2}
# What it depends on (issue 28): no results folder keeps this screen's run; every setting of the
# defaults it was written under (commit a1ce11b5a3) that is no longer the default is written out in
# overrides, so that it still runs what it was written to run.
overrides:
  actuator: {max_torque: 75.0}
  network: {position_input_scale: 0.001, weight_scale: 3.0}
rerun_steps: 5000
