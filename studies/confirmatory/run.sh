#!/usr/bin/env bash
# Evolve the confirmatory arms (results/confirmatory/PROTOCOL.md) in the protocol's order, one
# after another, each resumable: run it again after an interruption and it continues every arm
# from its last complete generation (complete replicates are kept). Only the replicates not yet
# harvested into results/confirmatory/ARM/ are run (evolve --replicate K: bit for bit replicate K
# of the whole run), so a lost run directory (a new machine) costs only its unharvested replicates.
#   [GROUP=N] studies/confirmatory/run.sh [RUNS_DIR] [BIPEDGA] [HARVESTED]
# GROUP: how many replicates one evolve takes at a time (default all of an arm's unharvested ones).
# A run directory does not outlive its machine, and an unharvested replicate is lost with it, so
# smaller groups finish (and are harvested, into HARVESTED, after each group) before a session
# ends; results never depend on it (replicate r draws only from (seed, r, generation)).
# Run it from a checkout of its own (not the working tree being edited), so that no edit can
# touch what the workers import mid-run; any commit since the protocol's gives the same bits.
set -uo pipefail
cd "$(dirname "$0")/../.."
RUNS=${1:-runs/confirmatory}
BIPEDGA=${2:-.venv/bin/bipedga}
HARVESTED=${3:-results/confirmatory}  # where finished replicates are committed (main's results/confirmatory)
GROUP=${GROUP:-0}
PYTHON=$(dirname "$BIPEDGA")/python
ARMS="c1_decoupled c1_global_sensing c2_decoupled_spin0 c2_global_sensing_paper_spin0
      c2_global_sensing_shipped_spin0 c4_fitness_waist c4_torque60 c4_mutate_crossover c4_body_table1_8ul"
for arm in $ARMS; do
  spec=experiments/confirmatory/$arm.yaml
  out=$RUNS/$arm
  reps=$(sed -n 's/^  replicates: //p' "$spec")
  missing=()
  for ((r = 0; r < reps; r++)); do
    [ -f "$HARVESTED/$arm/$(printf 'replicate-%02d' "$r")/best.h5" ] || missing+=("$r")
  done
  [ ${#missing[@]} -eq 0 ] && { echo "$(date -u +%FT%TZ) $arm: every replicate harvested"; continue; }
  size=$GROUP; [ "$size" -gt 0 ] || size=${#missing[@]}
  for ((i = 0; i < ${#missing[@]}; i += size)); do
    chosen=()
    for r in "${missing[@]:i:size}"; do chosen+=(--replicate "$r"); done
    mode=; [ -f "$out/spec.yaml" ] && mode=--resume  # a complete replicate is kept as it is
    echo "$(date -u +%FT%TZ) start $arm $mode ${chosen[*]}"
    "$BIPEDGA" evolve "$spec" --out "$out" --workers 2 $mode "${chosen[@]}" || { echo "$(date -u +%FT%TZ) FAILED $arm"; exit 1; }
    "$PYTHON" -m studies.confirmatory.harvest "$RUNS" --out "$HARVESTED" || { echo "$(date -u +%FT%TZ) HARVEST FAILED $arm"; exit 1; }
    echo "$(date -u +%FT%TZ) done $arm ${chosen[*]} (harvested into $HARVESTED)"
  done
done
