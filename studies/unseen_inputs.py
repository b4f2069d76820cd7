"""Do global sensing's champions meet input values after the evaluation that it never showed them?

    .venv/bin/python -m studies.unseen_inputs RUN_DIR_OR_CHAMPION.h5... [--steps 5000]

WO (the heading input, |yaw - initial yaw| capped at episode.max_yaw) and WP (the waist's forward
travel) change slowly: a gait can use them as a clock. Each champion is re-run for --steps steps
with its stored spec; printed per champion: where it stopped, the largest WO and WP within the
evaluation's episode.steps, and WO and WP over the last 100 steps before the stop (or the end).
A gait that stops once an input leaves the evaluation's range has learnt the range, not a cycle.
"""

from __future__ import annotations

import argparse

import numpy as np

from bipedga import episode
from bipedga.spec import spec_from_text
from bipedga.store import read_champion
from studies.walker_check import champions  # this folder's


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("paths", nargs="+")
    ap.add_argument("--steps", type=int, default=5000)
    args = ap.parse_args()
    print("champion,stop,steps,max_wo_eval,max_wp_eval,wo_last100,wp_last100,signed_yaw_end")
    for path in champions(args.paths):
        champ = read_champion(path, with_trajectory=False)
        spec = spec_from_text(champ.spec_text, source=str(path))
        r = episode.evaluate(spec, champ.genome, record=True, steps=args.steps)
        yaw = np.asarray(r.trajectory["yaw"])
        wo = np.minimum(np.abs(yaw - yaw[0]), spec.episode.max_yaw)
        wp = np.asarray(r.trajectory["waist_position"])[:, 0] - r.trajectory["waist_position"][0][0]
        n, e = len(yaw), spec.episode.steps
        tail = slice(max(0, n - 100), n)
        print(f"{path.parent.parent.name[:40]}/{path.parent.name},{r.stop_name},{n},{wo[:e].max():.3f},{wp[:e].max():.2f},"
              f"{wo[tail].mean():.3f},{wp[tail].mean():.2f},{yaw[-1] - yaw[0]:+.3f}", flush=True)


if __name__ == "__main__":
    main()
