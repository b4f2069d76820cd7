#!/usr/bin/env bash
# How everything in results/ was made (about 1.5 hours on 2 cores). Run from the repository root.
set -euo pipefail
B=.venv/bin/bipedga
for c in decoupled global_sensing monolithic both_sides coupled; do
  $B evolve experiments/reproduction/$c.yaml --out results/$c --overwrite
done
# The paper's table, the statistics across conditions, and the figures of each condition.
$B report results/decoupled results/global_sensing results/monolithic results/both_sides results/coupled --paper --out results
$B compare results/decoupled results/global_sensing results/monolithic results/both_sides results/coupled --out results
for c in decoupled global_sensing monolithic both_sides coupled; do
  $B plot results/$c --out results/$c/figures --steps 5000
done
# Robustness of one champion per main condition that survives 5000 undisturbed steps (the best
# champions fall, so they survive nothing): global_sensing replicate 0 and decoupled replicate 1.
$B robustness results/global_sensing/replicate-00/best.h5 --trials 5 --out results/global_sensing/robustness-replicate-00
$B robustness results/decoupled/replicate-01/best.h5 --trials 5 --out results/decoupled/robustness-replicate-01
