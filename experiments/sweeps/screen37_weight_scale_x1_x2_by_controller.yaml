# Screen 37 (issue 13, results/README.md section 32): gene -> weight under today's other settings.
# weight = gene x 3 became the default when the fitness was the waist's travel and the torque
# ceiling 45; x 1 (the most literal reading: a weight *is* its gene) and x 2 were never tried
# for decoupled since the rearmost fitness, torque 75 and torsional friction 0.2 (x 2 only for
# global sensing with its positions, screen 30: no walker). The paper's walkers are slow (7-10 ul
# in 2000 steps, 15.6 ul mean in 5000) and last; bipedga's at x 3 are about twice as fast
# (12-16 ul) and most end after the evaluation (sections 27-28). A weaker network may give
# slower gaits that last. Global sensing without its positions (x 0.001) and decoupled, at
# torque 75. Controls: screen 32's x 0.001 point (global sensing, x 3: 4 of 6 walkers at
# 5000 steps, 1 at 20000) and screen 25's decoupled point at 75 (x 3; its generation-59
# champions, studies/champions_by_generation.py).
# Seed 2003, population 200, 6 replicates, 60 generations; champions re-run for 5000 steps here,
# and for 20000 by studies/walker_check.py --steps 20000.
#   bipedga sweep experiments/sweeps/screen37_weight_scale_x1_x2_by_controller.yaml --out runs/sweeps/screen37
base: ../global_sensing.yaml
points:
  - {network.weight_scale: 1.0}
  - {network.weight_scale: 2.0}
  - {controller: decoupled, network.weight_scale: 1.0}
# What it depends on (issue 28): no results folder keeps this screen's run; every setting of the
# defaults it was written under (commit 8b69e7a408) that is no longer the default is written out in
# overrides, so that it still runs what it was written to run.
overrides:
  actuator: {max_torque: 75.0}
  network: {position_input_scale: 0.001}
  ga: {generations: 60}
rerun_steps: 5000
