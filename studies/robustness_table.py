"""The robustness table of results/README.md from the `bipedga robustness` CSVs of several champions.

    .venv/bin/python -m studies.robustness_table results/robustness [--csv OUT.csv]

Each sub-folder is one champion (CONDITION-NN/robustness.csv). A trial survives when its re-run
completes, and walks on when it is also still a stable walker at the end (a biped that stops and
stands survives without walking); each cell is "walking / survived of trials (mean distance)".
Per condition, both counts are also summed over its champions at every level.
"""

from __future__ import annotations

import argparse
import csv
from collections import defaultdict
from pathlib import Path


def read(folder: Path) -> dict[str, list[dict[str, str]]]:
    return {d.name: list(csv.DictReader((d / "robustness.csv").open()))
            for d in sorted(folder.iterdir()) if (d / "robustness.csv").is_file()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", type=Path)
    ap.add_argument("--csv", type=Path, help="Also write the per-condition sums here.")
    args = ap.parse_args()
    champions = read(args.folder)
    tests = list(dict.fromkeys((r["test"], r["level"]) for rows in champions.values() for r in rows
                               if float(r["level"]) != 0.0))
    print("| champion | " + " | ".join(f"{t} {lv}" for t, lv in tests) + " |")
    print("|---|" + "---|" * len(tests))
    sums: dict[str, dict[tuple[str, str], list[int]]] = defaultdict(lambda: defaultdict(lambda: [0, 0, 0]))
    for name, rows in champions.items():
        by = {(r["test"], r["level"]): r for r in rows}
        cells = []
        for key in tests:
            r = by[key]
            cells.append(f"{r['walking']} / {r['survived']} of {r['trials']} ({float(r['mean_distance_ul']):.1f})")
            s = sums[name.rsplit("-", 1)[0]][key]
            s[0] += int(r["walking"])
            s[1] += int(r["survived"])
            s[2] += int(r["trials"])
        print(f"| {name} | " + " | ".join(cells) + " |")
    print()
    print("| condition | " + " | ".join(f"{t} {lv}" for t, lv in tests) + " |")
    print("|---|" + "---|" * len(tests))
    for cond, s in sums.items():
        print(f"| {cond} | " + " | ".join(f"{s[k][0]} / {s[k][1]} of {s[k][2]}" for k in tests) + " |")
    if args.csv:
        with args.csv.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["condition", "test", "level", "walking", "survived", "trials"])
            for cond, s in sums.items():
                for (t, lv), (walking, survived, trials) in s.items():
                    w.writerow([cond, t, lv, walking, survived, trials])


if __name__ == "__main__":
    main()
