# Screen 16 (issue 13, results/README.md section 7): torsional friction for global sensing with the
# paper's inputs (|Δyaw| shared by both legs, positions in ul, not normalised). At 60 generations
# 4 of screen 9's 6 champions stepped and twisted off; the |Δyaw| input cannot tell a left turn
# from a right one, and a cylinder foot on one contact point pivots freely at spinning friction 0.
# Does a foot that resists the pivot let the paper's global sensing walk? 0.2, screen 15's value (a
# foot lying along its whole length), the strongest reading first. Control: screen 9 (0 of 6).
# Otherwise the defaults (seed 2003, population 200, 6 replicates, 60 generations).
#   bipedga sweep experiments/sweeps/screen16.yaml --out runs/sweeps/screen16
base: ../global_sensing.yaml
grid:
  physics.spinning_friction: [0.2]
overrides:
  ga: {generations: 60}
rerun_steps: 5000
