"""A sweep's tables and figure (sweep.csv, sweep-replicates.csv, sweep.md, sweep.png and the Rich
table `bipedga sweep` prints), made from its directory alone: the manifest and each replicate's
rerun.json, which bipedga.sweep writes. A resumed or half-finished sweep is tabled the same way.
"""

from __future__ import annotations

import csv
import json
import math
import statistics
from pathlib import Path
from typing import Any

from bipedga import analysis
from bipedga.errors import BipedgaError
from bipedga.evolve import replicate_dir
from bipedga.sweep import RERUN_FILE, ReplicateOutcome, read_json, read_manifest
from bipedga.sweepfile import show_value

COUNT_COLUMNS = {"walker": "walkers", "stepper": "steppers", "faller": "fallers", "stander": "standers",
                 "twister": "twisters", "airborne": "airborne", "unstable": "unstable"}
MEDIAN_COLUMNS = ("median_best_fitness", "median_rerun_distance", "median_first_walker_generation")
REPLICATE_COLUMNS = ("point", "replicate", "outcome", "best_fitness", "rerun_distance", "rerun_steps", "stop_reason",
                     "touchdowns_left", "touchdowns_right", "alternations", "first_walker_generation")


def _median(values: list[float]) -> float | None:
    return float(statistics.median(values)) if values else None


def point_rows(fields: list[str], points: list[dict], outcomes: list[ReplicateOutcome]) -> tuple[list[str], list[list]]:
    """The sweep table: one row per point (`points` as in the manifest), the swept fields then the counts and medians."""
    header = fields + ["replicates"] + list(COUNT_COLUMNS.values()) + list(MEDIAN_COLUMNS)
    rows = []
    for p in points:
        mine = [o for o in outcomes if o.point == p["name"]]
        counts = [sum(o.outcome == c for o in mine) for c in COUNT_COLUMNS]
        first = [o.first_walker_generation for o in mine if o.first_walker_generation is not None]
        rows.append([p["values"][k] for k in fields] + [len(mine)] + counts
                    + [_median([o.best_fitness for o in mine]), _median([o.rerun_distance for o in mine]), _median(first)])
    return header, rows


def replicate_rows(fields: list[str], points: list[dict], outcomes: list[ReplicateOutcome]) -> tuple[list[str], list[list]]:
    values = {p["name"]: p["values"] for p in points}
    header = ["point"] + fields + list(REPLICATE_COLUMNS[1:])
    rows = [[o.point] + [values[o.point][k] for k in fields] + [getattr(o, c) for c in REPLICATE_COLUMNS[1:]] for o in outcomes]
    return header, rows


def cell(value: Any, spec: str = ".3f") -> str:
    """A table cell for people: lists as [a, b], floats rounded, None as empty."""
    if value is None:
        return ""
    if isinstance(value, float):
        return f"{value:{spec}}" if math.isfinite(value) else "n/a"
    if isinstance(value, list):
        return "[" + ", ".join(cell(v, ".4g") for v in value) + "]"
    return str(value)


def _csv_cell(value: Any) -> Any:
    if value is None:
        return ""
    if isinstance(value, list):
        return json.dumps(value)
    return repr(value) if isinstance(value, float) else value


def load_outcomes(out: Path) -> tuple[dict, list[ReplicateOutcome], int]:
    """A sweep directory's manifest, the outcomes of its finished replicates, and how many are not finished."""
    out = Path(out)
    manifest = read_manifest(out)
    outcomes, missing = [], 0
    for p in manifest["points"]:
        for r in range(p["replicates"]):
            path = replicate_dir(out / p["name"], r) / RERUN_FILE
            if not path.is_file():
                missing += 1
                continue
            d = read_json(path, "re-run outcome")
            outcomes.append(ReplicateOutcome(p["name"], r, **{k: d[k] for k in REPLICATE_COLUMNS[2:]}))
    return manifest, outcomes, missing


def write_tables(out: Path, manifest: dict, outcomes: list[ReplicateOutcome]) -> list[Path]:
    """sweep.csv, sweep.md and sweep-replicates.csv in the sweep directory."""
    out = Path(out)
    fields, points = manifest["fields"], manifest["points"]
    header, rows = point_rows(fields, points, outcomes)
    rheader, rrows = replicate_rows(fields, points, outcomes)
    paths = [out / "sweep.csv", out / "sweep-replicates.csv", out / "sweep.md"]
    try:
        for path, (h, body) in zip(paths, ((header, rows), (rheader, rrows))):
            with path.open("w", newline="") as f:
                w = csv.writer(f)
                w.writerow(h)
                w.writerows([[_csv_cell(v) for v in row] for row in body])
        md = [f"# Sweep: {', '.join(fields)}", "",
              f"Each replicate's champion re-run for {manifest['rerun_steps']} steps and classed (bipedga.analysis.outcome). "
              "Medians over the point's replicates; median_first_walker_generation over those whose stored champion ever "
              "passed the stable-walker test.", "",
              "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        k = len(fields)
        md += ["| " + " | ".join(c.replace("|", "\\|") for c in [show_value(v) for v in row[:k]] + [cell(v) for v in row[k:]]) + " |"
               for row in rows]
        paths[2].write_text("\n".join(md) + "\n")
    except OSError as exc:
        raise BipedgaError(f"{out}: cannot write the sweep tables: {exc.strerror or exc}") from None
    return paths


RICH_HEADERS = {"median_best_fitness": "median best (ul)", "median_rerun_distance": "median re-run (ul)",
                "median_first_walker_generation": "median first walker gen."}


def rich_table(manifest: dict, outcomes: list[ReplicateOutcome], title: str):
    from rich.table import Table

    header, rows = point_rows(manifest["fields"], manifest["points"], outcomes)
    table = Table(title=title)
    k = len(manifest["fields"])
    for h in header:
        table.add_column(RICH_HEADERS.get(h, h), justify="right")
    for row in rows:
        table.add_row(*[show_value(v) for v in row[:k]], *(cell(v) for v in row[k:]))
    return table


def write_figure(out: Path, manifest: dict, outcomes: list[ReplicateOutcome]) -> Path:
    """sweep.png: the outcome classes per point (plots.sweep_figure)."""
    from bipedga.plots import save_figure, sweep_figure

    fields = manifest["fields"]
    if all("set" in p for p in manifest["points"]):  # a points: sweep: each bar names what its point changed
        labels = [[f"{k.rsplit('.', 1)[-1]}={show_value(p['values'][k])}" for k in p["set"]] or ["base"]
                  for p in manifest["points"]]
        fields = ["setting (all others the base's)"]
    else:
        labels = [[show_value(p["values"][k]) for k in fields] for p in manifest["points"]]
    counts = [{c: sum(o.point == p["name"] and o.outcome == c for o in outcomes) for c in analysis.OUTCOMES}
              for p in manifest["points"]]
    n = sum(p["replicates"] for p in manifest["points"])
    title = f"{len(outcomes)} of {n} replicates, champions re-run for {manifest['rerun_steps']} steps"
    return save_figure(sweep_figure(fields, labels, counts, title), Path(out) / "sweep.png")
