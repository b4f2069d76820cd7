"""Class each replicate's champion of one generation by both walker tests (issue 13).

    .venv/bin/python -m studies.champions_by_generation RUN_DIR GENERATION [--steps 5000] [--set SECTION.FIELD=VALUE ...]

A run extended from G to 300 generations is, generation for generation, the same run as one that
stopped at G (replicate r's generation g draws from (seed, r, g)), so the champion of generation
G - 1 of a 300-generation run is what a G-generation screen of the same spec and seed ends with.
This gives a screen's control point from a finished run without evolving it again.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from bipedga import episode, store
from bipedga import spec as spec_module
from bipedga.sweep import outcome_of
from studies.walker_check import check, parse_sets  # this folder's independent test


def run_spec(run_dir: Path) -> spec_module.Spec:
    """The spec a run directory was evolved under (fields it predates at their legacy values)."""
    return spec_module.spec_from_text((run_dir / "spec.yaml").read_text(), source=str(run_dir / "spec.yaml"))


def classed(spec: spec_module.Spec, genome, steps: int) -> tuple[dict, bool]:
    """One re-run of `steps` steps classed by both tests: bipedga's outcome and walker_check's verdict."""
    r = episode.evaluate(spec, genome, record=True, steps=steps)
    ok, _ = check(r.trajectory, r.stop_name, steps)
    return outcome_of(r), ok


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("generation", type=int, help="0-based generation whose champion is classed")
    ap.add_argument("--steps", type=int, default=5000)
    ap.add_argument("--set", action="append", default=[], metavar="SECTION.FIELD=VALUE",
                    help="re-run every champion with this spec field changed (repeatable)")
    args = ap.parse_args()
    spec = run_spec(args.run_dir)
    changes = parse_sets(args.set)
    if changes:
        spec = spec.with_overrides(**changes)
    print("replicate,generation,fitness,outcome,rerun_distance,rerun_steps,stop,touchdowns,alternations,walker_check")
    for path in sorted(args.run_dir.glob("replicate-*/evolution.h5")):
        ev = store.read_evolution(path)
        g = min(args.generation, len(ev.champion_fitness) - 1)
        o, ok = classed(spec, ev.champion_genome[g], args.steps)
        print(f"{path.parent.name},{g},{ev.champion_fitness[g]:.3f},{o['outcome']},{o['rerun_distance']:.2f},"
              f"{o['rerun_steps']},{o['stop_reason']},{o['touchdowns_left']}/{o['touchdowns_right']},{o['alternations']},"
              f"{'yes' if ok else 'no'}", flush=True)


if __name__ == "__main__":
    main()
