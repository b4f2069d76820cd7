"""The paper's results table for run directories: champions re-run and analysed, as a Rich table, Markdown and CSV."""

from __future__ import annotations

import csv
import math
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from rich.table import Table

from bipedga.analysis import MIN_FINAL_ALTERNATIONS, MIN_FINAL_SPEED
from bipedga.errors import BipedgaError
from bipedga.replay import fmt
from bipedga.rundir import ReplicateRun, load_run
from bipedga.spec import load_spec

PAPER_STEPS = 5000  # the paper re-ran its champions for this many steps
MISSING = "\u2014"

#: The paper's own results (Section 5; docs/paper-parameters.md), by controller, in the rows' order.
PAPER: dict[str, dict[str, str]] = {
    "decoupled": {
        "replicates": "6", "generations": "300", "stable walkers": "5 of 6",
        "best fitness at the last generation (ul)": "about 7-10", "re-run steps": "5000",
        "re-run distance, mean (ul)": "15.6", "re-run distance, best (ul)": "24.34",
        "stopped early in the re-run": "2 (twisted off course)",
        "heading: final |yaw| (rad)": "veered sideways; 2 of 5 walkers twisted and were stopped",
        "hip pitch phase difference (rad)": "anti-phase (pi), not measured",
    },
    "global_sensing": {
        "replicates": "6", "generations": "300", "stable walkers": "6 of 6",
        "best fitness at the last generation (ul)": "similar (about 7-10)", "re-run steps": "5000",
        "re-run distance, mean (ul)": "19.14", "re-run distance, best (ul)": "25.1",
        "stopped early in the re-run": "0", "heading: final |yaw| (rad)": "trajectories straight; none stopped",
        "hip pitch phase difference (rad)": "anti-phase (pi), not measured",
    },
}


@dataclass
class RunReport:
    """One run directory's replicates, each champion re-run for `steps` and analysed."""

    run_dir: Path
    name: str
    controller: str
    steps: int
    replicates: list[ReplicateRun]
    generations: int  # the run's spec.yaml's ga.generations: what a replicate without its evolution file ran

    @property
    def label(self) -> str:
        return f"{self.name} ({self.controller})"

    def rows(self) -> list[tuple[str, str]]:
        """(metric, value) in the table's order; the metric names are the keys of PAPER."""
        reps = self.replicates
        stable = [r for r in reps if r.analysis.stable]
        last = np.array([x for x in map(last_fitness, reps) if not math.isnan(x)])
        distance = np.array([r.distance for r in reps])
        stopped = [r.stop_reason for r in reps if r.stop_reason != "completed"]
        reasons = ", ".join(f"{n} {why}" for why, n in sorted({s: stopped.count(s) for s in stopped}.items()))
        # Gait measures describe the walkers: over the stable ones, or over all replicates if none is stable.
        measured = stable or reps
        basis = "stable walkers" if stable else "replicates, none stable"

        def gait(value: Callable[[ReplicateRun], float], spec: str = ".3f") -> str:
            return _mean_sd([value(r) for r in measured], spec, basis)

        gens = sorted({r.evolution.generations if r.evolution is not None else self.generations for r in reps})
        return [
            ("replicates", str(len(reps))),
            ("generations", "/".join(str(g) for g in gens)),
            ("stable walkers", f"{len(stable)} of {len(reps)}"),
            ("best fitness at the last generation (ul)",
             f"{last.mean():.2f} (range {last.min():.2f} to {last.max():.2f})" if last.size else MISSING),
            ("re-run steps", str(self.steps)),
            ("re-run distance, mean (ul)", f"{distance.mean():.2f}"),
            ("re-run distance, best (ul)", f"{distance.max():.2f}"),
            ("stopped early in the re-run", f"{len(stopped)}" + (f" ({reasons})" if stopped else "")),
            ("heading: final |yaw| (rad)", _mean_sd([abs(r.analysis.final_yaw) for r in reps])),
            ("heading: max |yaw| (rad)", _mean_sd([r.analysis.max_abs_yaw for r in reps])),
            ("heading: final lateral drift |y| (ul)", _mean_sd([abs(r.analysis.lateral_drift) for r in reps])),
            ("hip pitch phase difference (rad)", gait(lambda r: r.analysis.phase_difference)),
            ("step period (s)", gait(lambda r: r.analysis.step_period)),
            ("step length (ul)", gait(lambda r: r.analysis.step_length)),
            ("duty factor, left foot", gait(lambda r: r.analysis.duty_factor[0], ".2f")),
            ("duty factor, right foot", gait(lambda r: r.analysis.duty_factor[1], ".2f")),
            ("hip orbit spread (0 = closed orbit)", gait(lambda r: r.analysis.hip_orbit_spread)),
        ]


def last_fitness(r: ReplicateRun) -> float:
    """The champion's fitness at the replicate's last generation: from its evolution file, or, in a
    directory of champion files only, the champion file's (the last champion, as the GA keeps it)."""
    if r.evolution is None:
        return float(r.champion.fitness)
    return float(r.evolution.champion_fitness[-1]) if r.evolution.generations else math.nan


def _mean_sd(values: list[float], spec: str = ".3f", basis: str = "") -> str:
    """'mean +- sd' over the finite values, with how many there were out of how many ('n/a' if none)."""
    v = np.array([x for x in values if x is not None and math.isfinite(x)])
    if v.size == 0:
        return "n/a" + (f" (0 of {len(values)} {basis})" if basis else "")
    text = fmt(float(v.mean()), spec) + (f" \u00b1 {v.std():{spec}}" if v.size > 1 else "")
    return text + (f" ({v.size} of {len(values)} {basis})" if basis else "")


def build_report(run_dirs: list[Path], steps: int = PAPER_STEPS,
                 progress: Callable[[Path], None] | None = None) -> list[RunReport]:
    """Re-run every replicate's champion of every run directory for `steps` steps and analyse it."""
    if steps < 1:
        raise BipedgaError(f"--steps must be at least 1, got {steps}")
    reports = []
    for run_dir in run_dirs:
        reps = load_run(Path(run_dir), steps=steps, progress=progress, champions_only=True)
        spec = reps[0].spec
        run_spec = Path(run_dir) / "spec.yaml"
        generations = load_spec(run_spec).ga.generations if run_spec.is_file() else spec.ga.generations
        reports.append(RunReport(Path(run_dir), spec.name, spec.controller.value, steps, reps, generations))
    return reports


def _columns(reports: list[RunReport], paper: bool) -> tuple[list[str], list[list[str]]]:
    """Header and body of the summary table: a metric column, then each run (and the paper's numbers beside it)."""
    header = ["metric"]
    columns: list[list[str]] = []
    metrics = [m for m, _ in reports[0].rows()]
    for rep in reports:
        header.append(f"{rep.label}: {rep.run_dir}")
        columns.append([v for _, v in rep.rows()])
        if paper:
            numbers = PAPER.get(rep.controller, {})
            header.append(f"paper ({rep.controller})" if numbers else f"paper (no {rep.controller} runs)")
            columns.append([numbers.get(m, MISSING) for m in metrics])
    body = [[m] + [col[i] for col in columns] for i, m in enumerate(metrics)]
    return header, body


def replicate_rows(reports: list[RunReport]) -> tuple[list[str], list[list]]:
    """Per-replicate results of every run, for the long table and CSV."""
    first = reports[0].replicates[0].analysis.summary()
    header = ["run", "controller", "replicate", "best_fitness_last_generation_ul", "rerun_distance_ul"] + list(first)
    rows = []
    for rep in reports:
        for r in rep.replicates:
            last = last_fitness(r)
            rows.append([str(rep.run_dir), rep.controller, r.replicate, last, r.distance] + list(r.analysis.summary().values()))
    return header, rows


def rich_table(reports: list[RunReport], paper: bool = False) -> Table:
    header, body = _columns(reports, paper)
    table = Table(title=f"Results: champions re-run for {reports[0].steps} steps", show_lines=False)
    for i, h in enumerate(header):
        table.add_column(h, style="bold" if i == 0 else ("dim" if paper and i % 2 == 0 else None))
    for row in body:
        table.add_row(*row)
    return table


def _md_table(header: list[str], body: list[list]) -> str:
    def cell(v) -> str:
        text = fmt(v, ".4g") if isinstance(v, float) else str(v)
        return text.replace("|", "\\|")

    lines = ["| " + " | ".join(cell(h) for h in header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cell(v) for v in row) + " |" for row in body]
    return "\n".join(lines)


def markdown(reports: list[RunReport], paper: bool = False) -> str:
    header, body = _columns(reports, paper)
    rheader, rbody = replicate_rows(reports)
    keep = [rheader.index(k) for k in ("run", "replicate", "best_fitness_last_generation_ul", "rerun_distance_ul",
                                       "stop_reason", "stable", "final_yaw_rad", "max_abs_yaw_rad", "lateral_drift_ul",
                                       "phase_difference_rad", "step_period_s", "hip_orbit_spread")]
    return "\n\n".join([
        f"# Results: champions re-run for {reports[0].steps} steps",
        _md_table(header, body),
        (f"A stable walker completes the re-run without an early stop, makes at least {MIN_FINAL_ALTERNATIONS} "
         f"alternating steps in its last quarter and moves forward there at {MIN_FINAL_SPEED} ul/s or more "
         "(bipedga.analysis). Values are mean \u00b1 s.d. over replicates."),
        "## Replicates",
        _md_table([rheader[i] for i in keep], [[row[i] for i in keep] for row in rbody]),
    ]) + "\n"


def default_out(run_dirs: list[Path]) -> Path:
    """Where the report goes without --out: the run directory, or the common parent of several."""
    if len(run_dirs) == 1:
        return Path(run_dirs[0])
    common = Path(os.path.commonpath([str(Path(p).resolve()) for p in run_dirs]))
    return common if common != Path(common.anchor) else Path.cwd()


def write_report(reports: list[RunReport], out_dir: Path, paper: bool = False) -> list[Path]:
    """report.md, report.csv (the summary table) and report-replicates.csv in out_dir."""
    out_dir = Path(out_dir)
    md, summary_csv, reps_csv = out_dir / "report.md", out_dir / "report.csv", out_dir / "report-replicates.csv"
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        md.write_text(markdown(reports, paper))
        for path, (header, body) in ((summary_csv, _columns(reports, paper)), (reps_csv, replicate_rows(reports))):
            with path.open("w", newline="") as f:
                writer = csv.writer(f)
                writer.writerow(header)
                writer.writerows(body)
    except OSError as exc:
        raise BipedgaError(f"{out_dir}: cannot write the report: {exc.strerror or exc}") from None
    return [md, summary_csv, reps_csv]
