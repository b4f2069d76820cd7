#!/usr/bin/env bash
# How everything in results/previous_defaults/ was made (under the defaults of its day; the paths are those of that time) (about 5 hours of 2 cores in all). Run from the repository root.
# `resume --generations N` extends a finished run bit for bit as if N had been asked for from the start.
set -euo pipefail
B=.venv/bin/bipedga
for c in decoupled global_sensing monolithic both_sides coupled decoupled_rear_foot; do
  $B evolve experiments/reproduction/$c.yaml --out results/$c --overwrite   # 100 x 40
done
# Every condition extended to 100 generations.
for c in decoupled global_sensing decoupled_rear_foot monolithic coupled both_sides; do
  $B resume results/$c --generations 100
done
# The two main conditions extended to the paper's 300 generations (session 3, with the compiled
# step loop: the same results, about 45 minutes each on one worker, both side by side).
for c in decoupled global_sensing; do
  $B resume results/$c --generations 300 --workers 1 &
done
wait
# The paper's table, the statistics across conditions, and the figures of each condition.
ALL="results/decoupled results/global_sensing results/monolithic results/both_sides results/coupled results/decoupled_rear_foot"
$B report $ALL --paper --out results
$B compare $ALL --out results
for c in decoupled global_sensing monolithic both_sides coupled decoupled_rear_foot; do
  $B plot results/$c --out results/$c/figures --steps 5000
done
# Robustness of the one champion per main condition that survives 5000 undisturbed steps
# (the others fall, so they survive nothing).
$B robustness results/global_sensing/replicate-04/best.h5 --trials 5 --out results/global_sensing/robustness-replicate-04
$B robustness results/decoupled/replicate-05/best.h5 --trials 5 --out results/decoupled/robustness-replicate-05
# What the body and the networks can do at all (results/README.md).
.venv/bin/python -m studies.open_loop_sinusoids 20 30 45 > results/open_loop.txt
.venv/bin/python -m studies.intrinsic_oscillation > results/intrinsic_oscillation.txt
