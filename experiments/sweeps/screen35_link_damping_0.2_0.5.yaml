# Screen 35 (issue 13, results/README.md section 30): link damping and how long a gait lasts.
# The late loss is a stability problem (sections 27-28): the paper's GA trades gaits that walk
# 20000 steps for faster ones that fail soon after the 2000-step evaluation, and the failures
# are sudden ends of regular gaits that a 1e-3 change of an input can move by thousands of
# steps. Link damping (PyBullet's velocity damping of every link, 0.04 by default and never
# screened) drains a perturbation's energy from every link. Global sensing without its
# positions at torque 75, the setting with the most global-sensing walkers at 300 generations
# (4 of 6, section 26), whose champions of generation 60 walk 5000 steps in 4 of 6 and 20000
# steps in 1 of 6. Control: screen 32's x 0.001 point (the same seed and budget).
# Seed 2003, population 200, 6 replicates, 60 generations; champions re-run for 5000 steps here,
# and for 20000 by studies/walker_check.py --steps 20000.
#   bipedga sweep experiments/sweeps/screen35_link_damping_0.2_0.5.yaml --out runs/sweeps/screen35
base: ../global_sensing.yaml
points:
  - {physics.linear_damping: 0.2, physics.angular_damping: 0.2}
  - {physics.linear_damping: 0.5, physics.angular_damping: 0.5}
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen35),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  actuator: {max_torque: 75.0}
  network: {position_input_scale: 0.001, weight_scale: 3.0}
  ga: {generations: 60}
specs: ../../results/screens/screen35/specs
rerun_steps: 5000
