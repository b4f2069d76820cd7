"""Statistics across conditions on their replicates' champions: Mann-Whitney U with an effect size.

Each run directory is one condition; each of its replicates contributes one champion
(best.h5), re-run for `steps` steps (5000, as the paper did) and analysed. For every pair of
conditions and every metric: the two-sided Mann-Whitney U test (scipy) and the rank-biserial
correlation r = 2U/(n_a n_b) - 1 (Cliff's delta): +1 when every replicate of A beats every
replicate of B, 0 for no difference, -1 the reverse.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import combinations
from pathlib import Path

import numpy as np
from scipy.stats import mannwhitneyu

from bipedga.replay import ReplicateRun, load_run

#: metric name -> (label with unit, how to read it from a replicate)
METRICS: dict[str, tuple[str, object]] = {
    "final_fitness": ("best fitness at the last generation (ul)", lambda r: r.champion.fitness),
    "distance": ("re-run distance (ul)", lambda r: r.distance),
    "heading_deviation": ("max |heading| during the re-run (rad)", lambda r: r.analysis.max_abs_yaw),
    "phase_difference": ("left/right hip pitch phase difference (rad)", lambda r: r.analysis.phase_difference),
}


@dataclass
class Condition:
    name: str
    run_dir: Path
    values: dict[str, np.ndarray]  # metric -> one value per replicate
    stable: int
    replicates: int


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


def condition_from_runs(name: str, run_dir: Path, runs: list[ReplicateRun]) -> Condition:
    values = {m: np.array([float(get(r)) for r in runs]) for m, (_, get) in METRICS.items()}
    return Condition(name, Path(run_dir), values, sum(r.analysis.stable for r in runs), len(runs))


def load_condition(run_dir: Path, steps: int = 5000, progress=None) -> Condition:
    runs = load_run(run_dir, steps=steps, progress=progress)
    name = runs[0].spec.name if runs else Path(run_dir).name
    return condition_from_runs(name, run_dir, runs)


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
