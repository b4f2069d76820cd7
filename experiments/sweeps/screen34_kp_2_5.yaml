# Screen 34 (issue 13, results/README.md section 28): the actuators' gain k_p and the late loss.
# 20000-step re-runs (section 27) show that every walker decoupled loses between generations 60
# and 300 is replaced by a faster gait that ends long after the evaluation: at torque 75 and
# friction 5 all 6 champions of generation 60 walk 20000 steps, 3 of 6 of generation 300. The
# gain from angle error to joint velocity (k_p, 3 /s from the lab's later code, never screened)
# sets how fast a joint follows its command, and so how fast a gait can be. Two values either
# side of 3, against the control of screen 31 (k_p 3: 6 of 6 at 5000 and at 20000 steps).
# Seed 2003, population 200, 6 replicates, 60 generations.
#   bipedga sweep experiments/sweeps/screen34_kp_2_5.yaml --out runs/sweeps/screen34
base: ../decoupled.yaml
points:
  - {actuator.kp: 2.0}
  - {actuator.kp: 5.0}
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen34),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  actuator: {max_torque: 75.0}
  physics: {friction: 5.0}
  ga: {generations: 60}
  network: {weight_scale: 3.0, position_input_scale: 1.0}
specs: ../../results/screens/screen34/specs
rerun_steps: 5000
