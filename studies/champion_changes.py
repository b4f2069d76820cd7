"""Every change of champion in a run, with what it bought and what it cost (issue 13, the late loss).

    .venv/bin/python -m studies.champion_changes RUN_DIR [--from 0] [--steps 5000]

For each replicate: each generation whose champion differs from the one before, its 2000-step
fitness gain, how many genes differ from the previous champion, and how its re-run of --steps steps
ends by both walker tests (bipedga's outcome and studies/walker_check.py). A new champion is only
ever fitter inside the evaluation's 2000 steps; this shows whether it is also a walker after them.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from bipedga import store
from studies.champions_by_generation import classed, run_spec  # this folder's re-run under both walker tests


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("--from", dest="first", type=int, default=0,
                    help="first generation listed (each replicate's last champion is listed whatever its generation)")
    ap.add_argument("--steps", type=int, default=5000)
    args = ap.parse_args()
    spec = run_spec(args.run_dir)
    print("replicate,generation,fitness,gain,genes_changed,outcome,rerun_distance,rerun_steps,stop,walker_check")
    for path in sorted(args.run_dir.glob("replicate-*/evolution.h5")):
        ev = store.read_evolution(path)
        fit, genomes = np.asarray(ev.champion_fitness), np.asarray(ev.champion_genome)
        changes = [g for g in range(len(fit)) if g == 0 or not np.array_equal(genomes[g], genomes[g - 1])]
        for g in changes:
            if g < args.first and g != changes[-1]:
                continue
            o, ok = classed(spec, genomes[g], args.steps)
            gain = fit[g] - fit[g - 1] if g else float("nan")
            genes = int((genomes[g] != genomes[g - 1]).sum()) if g else 0
            print(f"{path.parent.name},{g},{fit[g]:.3f},{gain:.3f},{genes},{o['outcome']},{o['rerun_distance']:.2f},"
                  f"{o['rerun_steps']},{o['stop_reason']},{'yes' if ok else 'no'}", flush=True)


if __name__ == "__main__":
    main()
