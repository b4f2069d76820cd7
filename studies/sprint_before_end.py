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

import numpy as np

from bipedga.episode import STOP_REASONS
from bipedga.rundir import evaluation_trajectory
from bipedga.spec import spec_from_text
from bipedga.store import read_champion
from studies.walker_check import champions, stream_csv  # this folder's champion-file finder and CSV printer

COLUMNS = ["champion", "controller", "steps", "stop", "last_window", "median_window", "ratio"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("paths", nargs="+")
    ap.add_argument("--window", type=int, default=200)
    ap.add_argument("--csv")
    args = ap.parse_args()
    stream_csv(sprint_rows(args.paths, args.window), COLUMNS, args.csv)


def sprint_rows(paths: list[str], w: int):
    """Each champion's forward travel over its last window against its median window."""
    for path in champions(paths):
        champ = read_champion(path)
        spec = spec_from_text(champ.spec_text, source=str(path))
        # Committed champions keep no trajectory (a re-run re-makes it bit for bit, checked on the way).
        x = evaluation_trajectory(champ, spec)["waist_position"][:, 0]
        n, full = len(x), spec.episode.steps
        row = {"champion": str(path), "controller": spec.controller, "steps": n, "stop": STOP_REASONS[champ.stop_reason]}
        if n == full and n >= 4 * w:
            last = float(x[n - 1] - x[n - 1 - w])
            median = float(np.median([x[a + w] - x[a] for a in range(w, n - 1 - w, w)]))
            row |= {"last_window": round(last, 3), "median_window": round(median, 3),
                    "ratio": round(last / median, 2) if median > 0 else ""}
        yield row

if __name__ == "__main__":
    main()
