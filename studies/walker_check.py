"""An independent stable-walker test (issue 13), written apart from bipedga.analysis on purpose.

    .venv/bin/python -m studies.walker_check RUN_DIR_OR_CHAMPION.h5... [--steps 5000] [--csv OUT.csv]
        [--set SECTION.FIELD=VALUE ...]   (re-run under a changed setting, e.g. episode.sensor_noise=0)

Each champion (a run's replicate-*/best.h5, or a champion file) is re-run for --steps steps with
its stored spec and classed. It is a walker when all of these hold:
- the re-run completes (no fall, twist, airborne or unstable stop);
- in the second half, each foot touches down at least MIN_TOUCHDOWNS times, where a touch-down
  ends a lift of at least MIN_LIFT steps (a shorter lift is contact chatter, not a step);
- in the second half, the feet switch at least MIN_SWITCHES times and at least half of
  consecutive touch-downs are by alternate feet;
- the waist gains at least MIN_GAIN ul forward in each quarter of the second half.
"""

from __future__ import annotations

import argparse
import csv
import sys
from collections.abc import Iterable
from pathlib import Path

import numpy as np
import yaml

from bipedga import episode
from bipedga.spec import spec_from_text
from bipedga.store import read_champion

MIN_LIFT = 3
MIN_TOUCHDOWNS = 3
MIN_SWITCHES = 10
MIN_GAIN = 0.1


def touchdowns(contact: np.ndarray) -> list[int]:
    """Steps at which a foot comes down after a lift of at least MIN_LIFT steps."""
    out, lifted = [], 0
    for t, c in enumerate(contact):
        if c:
            if lifted >= MIN_LIFT:
                out.append(t)
            lifted = 0
        else:
            lifted += 1
    return out


def check(traj: dict[str, np.ndarray], stop: str, steps: int) -> tuple[bool, dict]:
    n = len(traj["time"])
    half = n // 2
    contact = np.asarray(traj["foot_contact"], dtype=bool)
    downs = [[t for t in touchdowns(contact[:, k]) if t >= half] for k in range(2)]
    seq = [k for _, k in sorted((t, k) for k in range(2) for t in downs[k])]
    switches = sum(1 for a, b in zip(seq, seq[1:]) if a != b)
    x = np.asarray(traj["waist_position"])[:, 0]
    quarters = np.linspace(half, n - 1, 5).astype(int)
    gains = np.diff(x[quarters])
    facts = {"stop": stop, "steps": n, "distance": float(x[-1] - x[0]), "touchdowns_2nd_half": (len(downs[0]), len(downs[1])),
             "switches": switches, "min_quarter_gain": float(gains.min()) if len(gains) else float("nan")}
    ok = (stop == "completed" and n == steps and min(len(d) for d in downs) >= MIN_TOUCHDOWNS
          and switches >= MIN_SWITCHES and switches >= 0.5 * max(1, len(seq) - 1) and gains.min() >= MIN_GAIN)
    return bool(ok), facts


def parse_sets(items: list[str]) -> dict[str, dict]:
    """--set SECTION.FIELD=VALUE options as Spec.with_overrides keyword arguments."""
    changes: dict[str, dict] = {}
    for item in items:
        field, _, value = item.partition("=")
        section, _, name = field.partition(".")
        if not (section and name and value):
            sys.exit(f"error: --set {item!r}: expected SECTION.FIELD=VALUE")
        changes.setdefault(section, {})[name] = yaml.safe_load(value)
    return changes


def write_csv(path, rows: list[dict], columns: list[str] | None = None) -> None:
    """Write rows (dicts) to a CSV file, in the order of `columns` (default: the first row's keys)."""
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns or list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def stream_csv(rows: Iterable[dict], columns: list[str], path: str | None = None) -> list[dict]:
    """Print each row to stdout as CSV as soon as it is made (a long study shows its progress and a
    killed one keeps what it printed), then write them all to `path` if given."""
    out = csv.DictWriter(sys.stdout, columns)
    out.writeheader()
    done = []
    for row in rows:
        done.append(row)
        out.writerow(row)
        sys.stdout.flush()
    if path and done:
        write_csv(path, done, columns)
    return done


def champions(paths: list[str]) -> list[Path]:
    """Champion files: each path's replicate-*/best.h5 at any depth (a run, a sweep point or a
    whole sweep), or the path itself when it is a file."""
    out = []
    for p in map(Path, paths):
        out += sorted(p.glob("**/replicate-*/best.h5")) if p.is_dir() else [p]
    return out


def champion_runs(paths: list[str], changes: dict[str, dict]):
    """(path, champion, spec) for each champion file under `paths`: its stored spec with `changes`
    (parse_sets' --set options) applied."""
    for path in champions(paths):
        champ = read_champion(path, with_trajectory=False)
        spec = spec_from_text(champ.spec_text, source=str(path))
        yield path, champ, spec.with_overrides(**changes) if changes else spec


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("paths", nargs="+")
    ap.add_argument("--steps", type=int, default=5000)
    ap.add_argument("--csv")
    ap.add_argument("--set", action="append", default=[], metavar="SECTION.FIELD=VALUE",
                    help="re-run every champion with this spec field changed (repeatable)")
    args = ap.parse_args()
    rows = []
    for path, champ, spec in champion_runs(args.paths, parse_sets(args.set)):
        r = episode.evaluate(spec, champ.genome, record=True, steps=args.steps)
        ok, facts = check(r.trajectory, r.stop_name, args.steps)
        rows.append({"champion": str(path), "fitness": champ.fitness, "walker": ok, **facts})
        print(f"{path}: fitness {champ.fitness:.2f}  {'WALKER' if ok else 'no'}  {facts}", flush=True)
    if args.csv:
        write_csv(args.csv, rows)
    print(f"{sum(r['walker'] for r in rows)} of {len(rows)} walkers", file=sys.stderr)


if __name__ == "__main__":
    main()
