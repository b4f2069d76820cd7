# Screen 22 (issue 13, results/README.md sections 16 and 20): is the evaluation's horizon what stops
# global sensing? Under the defaults (results/global_sensing) 1 of 6 final champions walks; three
# fall inside the 2000 steps after 8-12 ul, which pays more than a slow walk, and fast gains that
# fail just after step 2000 are kept in both conditions (the late loss, sections 8 and 13). At
# 4000 steps a walk pays twice what it pays at 2000, a fall at step 1900 the same. This is a named
# departure from the paper's 2000 steps, never a default: it asks whether the horizon is the
# cause. Global sensing with the paper's inputs (positions x 1), the paper's 300 generations.
# Control: results/global_sensing (2000 steps), the same seed. Champions are re-run for 5000
# steps, the issue's bar; studies/walker_check.py --steps 8000 can ask whether they outlast their horizon.
#   bipedga sweep experiments/sweeps/screen22_steps_4000_300_generations.yaml --out runs/sweeps/screen22
base: ../global_sensing.yaml
grid:
  episode.steps: [4000]
# What it depends on (issue 28): no results folder keeps this screen's run; every setting of the
# defaults it was written under (commit 72e8cd30f7) that is no longer the default is written out in
# overrides, so that it still runs what it was written to run.
overrides:
  actuator: {max_torque: 60.0}
  network: {weight_scale: 3.0, position_input_scale: 1.0}
rerun_steps: 5000
