"""Statistics across conditions on their replicates' champions: Mann-Whitney U with an effect size.

Each run directory is one condition; each of its replicates contributes one champion
(best.h5), re-run for `steps` steps (5000, as the paper did) and analysed. For every pair of
conditions and every metric: the two-sided Mann-Whitney U test (scipy) and the rank-biserial
correlation r = 2U/(n_a n_b) - 1 (Cliff's delta): +1 when every replicate of A beats every
replicate of B, 0 for no difference, -1 the reverse.

With `walkers_only`, the metrics are taken over the replicates whose champion is a stable walker
in the re-run: the paper's gait comparisons (straightness, phase) are about its walkers, and a
fall's heading or phase measures the fall. The stable count still covers every replicate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import combinations
from pathlib import Path

import numpy as np
from scipy.stats import mannwhitneyu

from bipedga.rundir import ReplicateRun, load_run

#: metric name -> (label with unit, how to read it from a replicate)
METRICS: dict[str, tuple[str, object]] = {
    "final_fitness": ("best fitness at the last generation (ul)", lambda r: r.champion.fitness),
    "distance": ("re-run distance (ul)", lambda r: r.distance),
    "heading_deviation": ("max |heading| during the re-run (rad)", lambda r: r.analysis.max_abs_yaw),
    # the paper's "more or less straight" trajectories (its Figs 10, 15), as a number: how far the
    # waist ends up sideways per ul it went forward (0 for a straight path; undefined without progress)
    "drift_per_distance": ("|sideways drift| per ul forward", lambda r: abs(r.analysis.lateral_drift) / r.distance
                           if r.distance > 0 else math.nan),
    "phase_difference": ("left/right hip pitch phase difference (rad)", lambda r: r.analysis.phase_difference),
}


@dataclass
class Condition:
    name: str
    run_dir: Path
    values: dict[str, np.ndarray]  # metric -> one value per replicate
    stable: int
    replicates: int
    walkers_only: bool = False  # values cover only the stable walkers


@dataclass
class PairTest:
    metric: str
    a: str
    b: str
    median_a: float
    median_b: float
    u: float
    p: float
    effect: float  # rank-biserial correlation, A relative to B


def condition_from_runs(name: str, run_dir: Path, runs: list[ReplicateRun], walkers_only: bool = False) -> Condition:
    measured = [r for r in runs if r.analysis.stable] if walkers_only else runs
    values = {m: np.array([float(get(r)) for r in measured]) for m, (_, get) in METRICS.items()}
    return Condition(name, Path(run_dir), values, sum(r.analysis.stable for r in runs), len(runs), walkers_only)


def load_condition(run_dir: Path, steps: int = 5000, progress=None, walkers_only: bool = False) -> Condition:
    runs = load_run(run_dir, steps=steps, progress=progress, champions_only=True)
    name = runs[0].spec.name if runs else Path(run_dir).name
    return condition_from_runs(name, run_dir, runs, walkers_only)


def pair_test(metric: str, a: Condition, b: Condition) -> PairTest:
    x, y = a.values[metric], b.values[metric]
    x, y = x[np.isfinite(x)], y[np.isfinite(y)]
    if len(x) == 0 or len(y) == 0:
        return PairTest(metric, a.name, b.name, math.nan, math.nan, math.nan, math.nan, math.nan)
    res = mannwhitneyu(x, y, alternative="two-sided")
    u = float(res.statistic)
    return PairTest(metric, a.name, b.name, float(np.median(x)), float(np.median(y)), u, float(res.pvalue),
                    2.0 * u / (len(x) * len(y)) - 1.0)


def compare(conditions: list[Condition]) -> list[PairTest]:
    """Every metric for every pair of conditions, in the order given."""
    return [pair_test(m, a, b) for a, b in combinations(conditions, 2) for m in METRICS]


HEADER = ["metric", "A", "B", "median A", "median B", "U", "p", "effect r (A vs B)"]


def table_rows(tests: list[PairTest]) -> list[list[str]]:
    def f(x: float, spec: str = ".3f") -> str:
        return "n/a" if not math.isfinite(x) else format(x, spec)

    return [[t.metric, t.a, t.b, f(t.median_a), f(t.median_b), f(t.u, ".1f"), f(t.p, ".4f"), f(t.effect, "+.2f")]
            for t in tests]


def summary_rows(conditions: list[Condition]) -> list[list[str]]:
    """Per condition: replicates, stable walkers and each metric's median."""
    rows = []
    for c in conditions:
        med = [format(float(np.nanmedian(c.values[m])), ".3f") if np.isfinite(c.values[m]).any() else "n/a" for m in METRICS]
        rows.append([c.name, str(c.replicates), f"{c.stable} of {c.replicates}"] + med)
    return rows


def write_outputs(conditions: list[Condition], tests: list[PairTest], out_dir: Path) -> list[Path]:
    """compare.md (both tables) and compare.csv (the tests)."""
    import csv

    out_dir.mkdir(parents=True, exist_ok=True)
    sh = ["condition", "replicates", "stable walkers"] + [f"median {m}" for m in METRICS]

    def md(header: list[str], body: list[list[str]]) -> str:
        return "\n".join(["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
                         + ["| " + " | ".join(r) + " |" for r in body])

    over = ("the stable walkers among the replicates' champions (the medians and tests too)"
            if any(c.walkers_only for c in conditions) else "the replicates' champions")
    text = ("# Conditions compared\n\n" + md(sh, summary_rows(conditions)) +
            f"\n\nTwo-sided Mann-Whitney U on {over}; effect r = 2U/(n_A n_B) - 1 "
            "(+1: every A above every B).\n\n" + md(HEADER, table_rows(tests)) + "\n")
    md_path, csv_path = out_dir / "compare.md", out_dir / "compare.csv"
    md_path.write_text(text)
    with open(csv_path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["metric", "a", "b", "median_a", "median_b", "u", "p", "effect_r"])
        for t in tests:
            w.writerow([t.metric, t.a, t.b, t.median_a, t.median_b, t.u, t.p, t.effect])
    return [md_path, csv_path]
