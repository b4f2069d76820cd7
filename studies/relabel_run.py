"""Give a finished run a new spec name, in its spec.yaml and in every champion file it holds.

    .venv/bin/python -m studies.relabel_run RUN_DIR NAME

A run made as a screen point carries the point's label in its name ("decoupled
[network.weight_scale=1]"); once that setting became the default, the label reads as a variant
of the experiment it now is. The name is outside the science hash (Spec.science_hash), so this
changes no result: each file is rewritten only after its new spec is checked to hash as before,
and a file whose spec does not parse or whose hash would change stops the whole relabel with
nothing written.
"""

from __future__ import annotations

import sys
from dataclasses import replace
from pathlib import Path

import yaml

from bipedga import store
from bipedga.spec import load_spec, spec_from_text


def renamed(spec_text: str, name: str) -> str:
    # hashed as replay reads a stored spec (spec_from_text: the legacy fields it predates filled in)
    old = spec_from_text(spec_text, source="stored spec").science_hash()
    data = yaml.safe_load(spec_text)
    data["name"] = name
    text = yaml.safe_dump(data, sort_keys=False)
    if spec_from_text(text, source="relabelled spec").science_hash() != old:
        raise SystemExit(f"relabel: the science hash would change for {name!r}; nothing written")
    return text


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[0], file=sys.stderr)
        return 2
    run_dir, name = Path(argv[0]), argv[1]
    spec_path = run_dir / "spec.yaml"
    load_spec(spec_path)  # refuses a missing or broken spec with its own message
    files = sorted(run_dir.glob("best.h5")) + sorted(run_dir.glob("replicate-*/best.h5"))
    # read and check everything first, then write: a refused file leaves the run as it was
    champions = [(f, store.read_champion(f)) for f in files]
    new = [(f, replace(c, spec_text=renamed(c.spec_text, name))) for f, c in champions]
    spec_text = renamed(spec_path.read_text(), name)
    for f, c in new:
        store.write_champion(f, c)
    spec_path.write_text(spec_text)
    print(f"{run_dir}: {len(new)} champion files and spec.yaml now named {name!r}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
