"""How often does a champion pass walker_check when its re-run is perturbed by far less than any sensor could tell?

    .venv/bin/python -m studies.perturbed_twins RUN_DIR_OR_CHAMPION.h5... [--steps 5000] [--twins 20]
        [--noise 1e-9] [--csv OUT.csv] [--set SECTION.FIELD=VALUE ...]

The gaits of this body are chaotic (results/README.md, section 31): two re-runs whose joint-angle
sensors differ by 1e-9 separate by a factor of about e every 60-100 steps, under the networks and
under open-loop hip sinusoids alike, so by step 2000 they are different walks. A single
deterministic re-run, which the issue's test is, is then one draw from the walks the gait makes.
This re-runs each champion `--twins` times with Gaussian noise of `--noise` on its six angle
sensors (episode.sensor_noise, streams 1..twins) and classes every twin by walker_check's test.
The fraction that walks is the chance that such a gait passes the deterministic test; the median
step at which the failing twins stop says when the gait ends.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from bipedga import episode
from studies.walker_check import champion_runs, check, parse_sets, write_csv  # this folder's independent test


def twin_spec(spec, noise: float, stream: int):
    """The spec's world with angle-sensor noise of std `noise` from stream `stream`: one twin."""
    return spec.with_overrides(episode={"sensor_noise": noise, "sensor_noise_seed": stream, "sensor_noise_redraw": False})


def survival(spec, genome, steps: int, twins: int, noise: float) -> tuple[bool, list[bool], list[int]]:
    """(the unperturbed re-run walks, each twin walks, each twin's length in steps)."""
    r = episode.evaluate(spec, genome, record=True, steps=steps)
    own, _ = check(r.trajectory, r.stop_name, steps)
    walks, lengths = [], []
    for stream in range(1, twins + 1):
        t = episode.evaluate(twin_spec(spec, noise, stream), genome, record=True, steps=steps)
        ok, facts = check(t.trajectory, t.stop_name, steps)
        walks.append(ok)
        lengths.append(facts["steps"])
    return own, walks, lengths


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("paths", nargs="+")
    ap.add_argument("--steps", type=int, default=5000)
    ap.add_argument("--twins", type=int, default=20)
    ap.add_argument("--noise", type=float, default=1e-9, help="std of the angle-sensor noise of each twin")
    ap.add_argument("--csv")
    ap.add_argument("--set", action="append", default=[], metavar="SECTION.FIELD=VALUE",
                    help="re-run every champion with this spec field changed (repeatable)")
    args = ap.parse_args()
    if args.twins < 1 or args.noise <= 0:
        sys.exit("error: --twins must be at least 1 and --noise positive")
    rows = []
    for path, champ, spec in champion_runs(args.paths, parse_sets(args.set)):
        if spec.episode.sensor_noise:
            sys.exit(f"error: {path}: evolved with episode.sensor_noise {spec.episode.sensor_noise}; its twins would replace that noise")
        own, walks, lengths = survival(spec, champ.genome, args.steps, args.twins, args.noise)
        failed = [n for n, w in zip(lengths, walks) if not w]
        row = {"champion": str(path), "fitness": round(champ.fitness, 3), "walker": own, "twins": args.twins,
               "twins_walking": sum(walks), "twins_completing": sum(n == args.steps for n in lengths),
               "median_failing_length": int(np.median(failed)) if failed else ""}
        rows.append(row)
        print(f"{path}: fitness {champ.fitness:.2f}  own re-run {'WALKER' if own else 'no'}  "
              f"twins walking {sum(walks)}/{args.twins}  median failing length {row['median_failing_length']}", flush=True)
    if args.csv:
        write_csv(args.csv, rows)
    print(f"{sum(r['walker'] for r in rows)} of {len(rows)} walk unperturbed; "
          f"{sum(r['twins_walking'] for r in rows)} of {sum(r['twins'] for r in rows)} twins walk", file=sys.stderr)


if __name__ == "__main__":
    main()
