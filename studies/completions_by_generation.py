"""How many of a population complete the evaluation, generation by generation (issue 13).

    .venv/bin/python -m studies.completions_by_generation RUN_DIR... [--generations 10,30,60,100,150,200,250,299] [--csv OUT.csv]

Reads only the evolution files (no simulation). For each replicate and generation it prints how
many of the population ran the whole evaluation (no fall, twist or airborne stop), the
champion's fitness and the step its evaluation stopped at, and the best fitness of a genome that
completed. Under the paper's fitness (the distance at the stop) a gait that falls at step 1870
after 8 ul outranks a walk of 7.6 ul, and the GA keeps the best half: this shows when such a
faller takes a population over, and whether anything that completes is left in it.
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

import numpy as np

from bipedga import store
from studies.champions_by_generation import run_spec  # this folder's shared helpers
from studies.walker_check import write_csv

COLUMNS = ["run", "replicate", "generation", "complete", "population", "champion_fitness",
           "champion_steps", "best_complete_fitness"]


def rows(run_dir: Path, generations: list[int]):
    """One row per replicate and asked-for generation (the last complete one if the run is shorter)."""
    horizon = run_spec(run_dir).episode.steps
    for path in sorted(run_dir.glob("replicate-*/evolution.h5")):
        ev = store.read_evolution(path)
        for g in sorted({min(g, ev.generations - 1) for g in generations}):
            fit, steps = ev.fitness[g], ev.steps[g]
            full = steps >= horizon
            c = int(np.argmax(fit))
            yield {"run": str(run_dir), "replicate": path.parent.name, "generation": g,
                   "complete": int(full.sum()), "population": len(fit),
                   "champion_fitness": round(float(fit[c]), 3), "champion_steps": int(steps[c]),
                   "best_complete_fitness": round(float(fit[full].max()), 3) if full.any() else ""}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dirs", nargs="+", type=Path)
    ap.add_argument("--generations", default="10,30,60,100,150,200,250,299",
                    help="0-based generations, comma-separated")
    ap.add_argument("--csv", type=Path, help="also write the table here")
    args = ap.parse_args()
    generations = [int(g) for g in args.generations.split(",")]
    table = [r for d in args.run_dirs for r in rows(d, generations)]
    out = csv.DictWriter(sys.stdout, COLUMNS)
    out.writeheader()
    out.writerows(table)
    if args.csv:
        write_csv(args.csv, table, COLUMNS)


if __name__ == "__main__":
    main()
