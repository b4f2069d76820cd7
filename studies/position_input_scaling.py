"""Do global sensing's champions stop where their position inputs say, or where their body does? (issue 13)

    .venv/bin/python -m studies.position_input_scaling CHAMPION.h5_OR_RUN_DIR... [--scales 0.8,0.9,1,1.1,1.25] [--steps 5000] [--csv OUT.csv]

WP and FP are positions in ul without normalisation, so they grow with every step the biped
travels: a network can read them as a clock. Each champion is re-run with the position inputs
multiplied by each scale (network.position_input_scale times its own value) and nothing else
changed. If a gait ends because its positions reach some reading, it ends at about the same
*reading*, i.e. at a travel of that reading / scale: the distance at the stop goes as 1 / scale
and scale x distance stays put. If it ends for a mechanical reason the stop should not follow the
scale. Each line gives the stop, the step, the waist's forward travel at the stop and scale x
that travel.
"""

from __future__ import annotations

import argparse
import sys

from bipedga import episode
from bipedga.spec import spec_from_text
from bipedga.store import read_champion
from studies.walker_check import champions, stream_csv  # this folder's champion-file finder and CSV printer

COLUMNS = ["champion", "scale", "stop", "steps", "waist_travel", "scaled_travel", "fitness"]


def global_sensing_champions(paths: list[str]):
    """(path, champion, spec) of each global-sensing champion file under `paths`; others are named and skipped."""
    for path in champions(paths):
        champ = read_champion(path, with_trajectory=False)
        spec = spec_from_text(champ.spec_text, source=str(path))
        if spec.controller != "global_sensing":
            print(f"{path}: not a global-sensing champion, skipped", file=sys.stderr)
            continue
        yield path, champ, spec


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("paths", nargs="+")
    ap.add_argument("--scales", default="0.8,0.9,1,1.1,1.25")
    ap.add_argument("--steps", type=int, default=5000)
    ap.add_argument("--csv")
    args = ap.parse_args()
    scales = [float(s) for s in args.scales.split(",")]
    stream_csv(scaled_runs(args.paths, scales, args.steps), COLUMNS, args.csv)


def scaled_runs(paths: list[str], scales: list[float], steps: int):
    """Each global-sensing champion re-run at each position scale, one row each."""
    for path, champ, spec in global_sensing_champions(paths):
        base = spec.network.position_input_scale
        for s in scales:
            r = episode.evaluate(spec.with_overrides(network={"position_input_scale": base * s}), champ.genome,
                                 record=True, steps=steps)
            travel = float(r.trajectory["waist_position"][-1, 0] - r.trajectory["waist_position"][0, 0])
            yield {"champion": str(path), "scale": s, "stop": r.stop_name, "steps": int(r.steps),
                   "waist_travel": round(travel, 2), "scaled_travel": round(s * travel, 2),
                   "fitness": round(float(r.fitness), 2)}

if __name__ == "__main__":
    main()
