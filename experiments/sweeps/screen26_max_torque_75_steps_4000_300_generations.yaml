# Screen 26 (issue 13, results/README.md sections 19-20): is the evaluation's horizon what stops global
# sensing, where the late loss is its only failure? At torque ceiling 75 and the paper's budget,
# 2 of 6 global-sensing champions walk and all four others complete the 2000 steps and fall or
# leave the ground at steps 2105-2947 (screen 25 extended to 300 generations). At 4000 steps a
# walk pays twice what it pays at 2000; a gait that fails at step 2300 pays what it paid. A
# named departure from the paper's 2000 steps, never a default. Screen 22 asks the same at the
# default ceiling of 60, where half of the failures still come inside the evaluation.
# Control: screen 25's global-sensing point at 75, extended to 300 generations (the same seed).
#   bipedga sweep experiments/sweeps/screen26_max_torque_75_steps_4000_300_generations.yaml --out runs/sweeps/screen26
base: ../global_sensing.yaml
grid:
  actuator.max_torque: [75.0]
  episode.steps: [4000]
# What it depends on (issue 28): no results folder keeps this screen's run; every setting of the
# defaults it was written under (commit 86e1eee8a3) that is no longer the default is written out in
# overrides, so that it still runs what it was written to run.
overrides:
  network: {weight_scale: 3.0, position_input_scale: 1.0}
rerun_steps: 5000
