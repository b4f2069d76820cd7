"""Do champions speed up just before the evaluation ends? (issue 13)

    .venv/bin/python -m studies.sprint_before_end RUN_DIR_OR_CHAMPION.h5... [--window 200] [--csv OUT.csv]

A gait that can tell the time (global sensing's positions grow with every step) can be selected
to lunge in the last steps of the evaluation and fall after it: the fitness is read at the end,
and a fall after the end is never seen. From each champion's stored evaluation (no simulation),
the waist's forward travel in the last --window steps is compared with its median travel per
window over the rest of the evaluation (after the first window, the take-over's transient). A
ratio near 1 is a steady gait; near 2, the gait doubles its speed at the end.
"""

from __future__ import annotations

import argparse
import csv
import sys

import numpy as np

from bipedga.episode import STOP_REASONS
from bipedga.spec import spec_from_text
from bipedga.store import read_champion
from studies.walker_check import champions, write_csv  # this folder's champion-file finder and CSV writer

COLUMNS = ["champion", "controller", "steps", "stop", "last_window", "median_window", "ratio"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("paths", nargs="+")
    ap.add_argument("--window", type=int, default=200)
    ap.add_argument("--csv")
    args = ap.parse_args()
    w = args.window
    out = csv.DictWriter(sys.stdout, COLUMNS)
    out.writeheader()
    rows = []
    for path in champions(args.paths):
        champ = read_champion(path, with_trajectory=True)
        spec = spec_from_text(champ.spec_text, source=str(path))
        x = champ.trajectory["waist_position"][:, 0]
        n, full = len(x), spec.episode.steps
        row = {"champion": str(path), "controller": spec.controller, "steps": n, "stop": STOP_REASONS[champ.stop_reason]}
        if n == full and n >= 4 * w:
            last = float(x[n - 1] - x[n - 1 - w])
            median = float(np.median([x[a + w] - x[a] for a in range(w, n - 1 - w, w)]))
            row |= {"last_window": round(last, 3), "median_window": round(median, 3),
                    "ratio": round(last / median, 2) if median > 0 else ""}
        rows.append(row)
        out.writerow(row)
    if args.csv and rows:
        write_csv(args.csv, rows, COLUMNS)


if __name__ == "__main__":
    main()
