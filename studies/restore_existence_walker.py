"""Store the existence walker's genome again under today's default spec (issue 13).

    .venv/bin/python -m studies.restore_existence_walker

results/existence/walker.h5 must hold the spec of the defaults (tests/test_handmade.py checks it),
so when a default changes the same genome (bipedga.handmade.EXISTENCE_WALKER) is evaluated again
under the new defaults and stored with them; the file it replaces is kept beside it under the
name given by --keep-as, still replaying bit for bit under its own spec.
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

from bipedga import episode, handmade, store
from bipedga.spec import Spec, dump_spec

HERE = Path(__file__).resolve().parent


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--keep-as", help="file name in results/existence/ for the replaced walker.h5")
    args = ap.parse_args()
    path = HERE / "existence" / "walker.h5"
    old = store.read_champion(path, with_trajectory=False)
    if args.keep_as:
        store.copy_champion(path, path.with_name(args.keep_as))
    spec = Spec(name="existence")
    r = episode.evaluate(spec, handmade.existence_walker(), record=True)
    store.write_champion(path, replace(old, spec_text=dump_spec(spec), genome=handmade.existence_walker(),
                                       fitness=r.fitness, steps=r.steps, stop_reason=r.stop_reason, trajectory=r.trajectory))
    print(f"{path}: fitness {old.fitness:.3f} -> {r.fitness:.3f} in {r.steps} steps ({r.stop_name})")


if __name__ == "__main__":
    main()
