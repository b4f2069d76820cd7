"""Does each results folder's spec.yaml still resolve to the spec its champions ran? Where not, write it out from them.

    .venv/bin/python -m studies.resolve_run_specs results [--dry-run]

A run's spec.yaml is what `resume`, `report` and a re-make read. One written before a field
existed is read today with that field's *default*, while the champion files' own spec texts are
read with its *legacy* value (spec.LEGACY_VALUES), so the two can disagree (results/
previous_defaults/decoupled_spin0: spinning friction 0 in its champions, 0.2 in its spec.yaml).
For every folder holding spec.yaml and replicate-NN/best.h5 whose champions agree on one
science hash, spec.yaml is rewritten as the champions' resolved spec (every field written out,
the folder's own name, run size and seed kept) unless it already hashes the same.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from bipedga.errors import BipedgaError
from bipedga.spec import dump_spec, load_spec, spec_from_text
from bipedga.store import read_champion


def resolved_from_champions(folder: Path):
    """The spec the folder's champions ran (their one science hash), with spec.yaml's name and run size; or None."""
    stored = load_spec(folder / "spec.yaml")
    specs = [spec_from_text(read_champion(p, with_trajectory=False).spec_text, source=str(p))
             for p in sorted(folder.glob("replicate-*/best.h5"))]
    if not specs or len({s.science_hash() for s in specs}) != 1:
        return None
    ran = specs[0]
    return ran.model_copy(update={"name": stored.name, "run": ran.run.model_copy(update={"replicates": stored.run.replicates})})


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("root", type=Path)
    ap.add_argument("--dry-run", action="store_true")
    args = ap.parse_args()
    for spec_path in sorted(args.root.rglob("spec.yaml")):
        folder = spec_path.parent
        if "screens" in folder.parts or folder.parent.name.startswith("replicate-"):
            continue  # screens keep specs/ and a pinned sweep.yaml of their own
        try:
            ran = resolved_from_champions(folder)
        except BipedgaError as exc:
            print(f"{folder}: {exc}")
            continue
        if ran is None:
            continue
        if load_spec(spec_path).science_hash() == ran.science_hash():
            print(f"{folder}: spec.yaml resolves as its champions ran")
            continue
        print(f"{folder}: spec.yaml {'would be' if args.dry_run else 'is'} rewritten from its champions")
        if not args.dry_run:
            spec_path.write_text(dump_spec(ran))


if __name__ == "__main__":
    main()
