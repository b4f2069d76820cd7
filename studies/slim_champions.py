"""Which committed champion files can drop their trajectory, because a re-run re-makes it bit for bit? Drop it there.

    .venv/bin/python -m studies.slim_champions results [--dry-run]

A champion file's trajectory is derived data: `bipedga.rundir.evaluation_trajectory` re-makes it
from the genome and the stored spec whenever report, compare, plot or page need it. Each champion
file under the given folders (every .h5 but evolution files) is re-run for its stored steps; only
where every stored trajectory field comes out identical is the file rewritten without its
trajectory (genome, spec, fitness, steps and stop unchanged). A file that does not re-make itself
keeps its trajectory and is listed.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

from bipedga import episode, store
from bipedga.errors import BipedgaError
from bipedga.spec import spec_from_text


def remakes_itself(champ: store.Champion) -> bool:
    """True when a re-run of the stored spec and genome gives the stored fitness, stop and every trajectory field."""
    spec = spec_from_text(champ.spec_text, source=str(champ.path))
    r = episode.evaluate(spec, champ.genome, record=True)  # the stored spec's own length, as rundir re-makes it
    if (r.fitness, r.steps, r.stop_reason) != (champ.fitness, champ.steps, champ.stop_reason):
        return False
    return all(name in r.trajectory and np.array_equal(r.trajectory[name], v, equal_nan=True)
               for name, v in champ.trajectory.items())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folders", nargs="+", type=Path)
    ap.add_argument("--dry-run", action="store_true", help="only say what would be dropped")
    args = ap.parse_args()
    kept, slimmed, saved = [], 0, 0
    for path in sorted(p for folder in args.folders for p in folder.rglob("*.h5") if p.name != "evolution.h5"):
        try:
            champ = store.read_champion(path)
        except BipedgaError as exc:
            kept.append(f"{path}: not a champion file ({exc})")
            continue
        if champ.trajectory is None:
            continue
        if not remakes_itself(champ):
            kept.append(f"{path}: a re-run does not re-make its trajectory; kept")
            continue
        before = path.stat().st_size
        if not args.dry_run:
            store.write_champion(path, replace(champ, trajectory=None))
        slimmed += 1
        saved += before - (path.stat().st_size if not args.dry_run else 0)
    print(f"{slimmed} champion files {'would lose' if args.dry_run else 'lost'} their trajectory"
          + ("" if args.dry_run else f" ({saved / 1e6:.1f} MB)") + f"; {len(kept)} kept as they were")
    for line in kept:
        print("  " + line, file=sys.stderr)


if __name__ == "__main__":
    main()
