#!/usr/bin/env bash
# Evolve the confirmatory arms (results/confirmatory/PROTOCOL.md) in the protocol's order, one
# after another, each resumable: run it again after an interruption and it continues every arm
# from its last complete generation (complete replicates are kept).
#   studies/confirmatory/run.sh [RUNS_DIR] [BIPEDGA]
# Run it from a checkout of the protocol's commit so that editing the working tree cannot touch
# what the workers import mid-run.
set -uo pipefail
cd "$(dirname "$0")/../.."
RUNS=${1:-runs/confirmatory}
BIPEDGA=${2:-.venv/bin/bipedga}
ARMS="c1_decoupled c1_global_sensing c2_decoupled_spin0 c2_global_sensing_paper_spin0
      c2_global_sensing_shipped_spin0 c4_fitness_waist c4_torque60 c4_mutate_crossover c4_body_table1_8ul"
for arm in $ARMS; do
  spec=experiments/confirmatory/$arm.yaml
  out=$RUNS/$arm
  if [ -f "$out/spec.yaml" ]; then mode=--resume; else mode=; fi
  echo "$(date -u +%FT%TZ) start $arm $mode"
  "$BIPEDGA" evolve "$spec" --out "$out" --workers 2 $mode || { echo "$(date -u +%FT%TZ) FAILED $arm"; exit 1; }
  echo "$(date -u +%FT%TZ) done $arm"
done
