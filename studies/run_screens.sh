#!/usr/bin/env bash
# Run (or resume) screen specs one after another: studies/run_screens.sh SPEC...
# Each spec's run directory is runs/screens/NAME; resumable: a finished run is skipped.
set -u
cd "$(dirname "$0")/.."
for spec in "$@"; do
  name=$(basename "$spec" .yaml)
  out=runs/screens/$name
  if [ -d "$out" ]; then .venv/bin/bipedga resume "$out" || true
  else .venv/bin/bipedga evolve "$spec" --out "$out" || true; fi
done
