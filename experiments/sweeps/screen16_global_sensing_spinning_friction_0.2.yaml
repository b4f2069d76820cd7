# Screen 16 (issue 13, results/README.md section 7): torsional friction for global sensing with the
# paper's inputs (|Δyaw| shared by both legs, positions in ul, not normalised). At 60 generations
# 4 of screen 9's 6 champions stepped and twisted off; the |Δyaw| input cannot tell a left turn
# from a right one, and a cylinder foot on one contact point pivots freely at spinning friction 0.
# Does a foot that resists the pivot let the paper's global sensing walk? 0.2, screen 15's value (a
# foot lying along its whole length), the strongest reading first. Control: screen 9 (0 of 6).
# Otherwise the defaults (seed 2003, population 200, 6 replicates, 60 generations).
#   bipedga sweep experiments/sweeps/screen16_global_sensing_spinning_friction_0.2.yaml --out runs/sweeps/screen16
base: ../global_sensing.yaml
grid:
  physics.spinning_friction: [0.2]
# What it depends on (issue 28): every setting it ran under that is no longer the default is written
# out in overrides, and specs: holds the resolved spec of every point it ran (results/screens/screen16),
# so the sweep refuses, naming the setting, if a later change of defaults would run anything else
# (--todays-defaults runs today's resolution on purpose).
overrides:
  ga: {generations: 60}
  actuator: {max_torque: 60.0}
  network: {weight_scale: 3.0, position_input_scale: 1.0}
specs: ../../results/screens/screen16/specs
rerun_steps: 5000
