"""Robustness tests the paper's Discussion asks for: pushes, sensor noise and slopes, survival per level.

Each trial re-runs a champion for `steps` steps (5000 by default, the paper's re-run length)
with one disturbance; a trial is survived when the run completes without an early stop, and
is still walking when it also passes the stable-walker test of bipedga.analysis (alternating
steps and forward speed in its final part): a biped that stops and stands survives, but does
not walk.
Lateral (y) and frontal (x) pushes are single-step forces on the waist giving the stated
impulse, at a time drawn uniformly over the run after the first second (so at random gait
phases); sensor noise is Gaussian on the scaled joint-angle sensors, fresh every step; a
slope tilts gravity (positive: uphill). Every random draw comes from (seed, test, level,
trial), so the whole table is reproducible from the seed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bipedga.analysis import analyse
from bipedga.episode import COMPLETED, Disturbance, evaluate
from bipedga.executor import Executor
from bipedga.spec import Spec

#: Default levels: impulses in um*ul/s, noise std in sensor units, slopes in rad.
DEFAULT_LEVELS: dict[str, tuple[float, ...]] = {
    "lateral_push": (0.0, 1.0, 2.0, 4.0, 8.0),
    "frontal_push": (0.0, 1.0, 2.0, 4.0, 8.0),
    "sensor_noise": (0.0, 0.02, 0.05, 0.1, 0.2),
    "slope": (-0.06, -0.03, 0.0, 0.03, 0.06),
}
UNITS = {"lateral_push": "impulse (um ul/s)", "frontal_push": "impulse (um ul/s)",
         "sensor_noise": "noise std (sensor units)", "slope": "slope (rad, + uphill)"}
TESTS = tuple(DEFAULT_LEVELS)


@dataclass(frozen=True)
class Trial:
    test: str
    level: float
    trial: int
    disturbance: Disturbance


def make_trials(spec: Spec, steps: int, trials: int, seed: int,
                levels: dict[str, tuple[float, ...]] | None = None) -> list[Trial]:
    """Every trial of every test and level, with its disturbance drawn from (seed, test, level, trial)."""
    levels = levels or DEFAULT_LEVELS
    dt = spec.physics.time_step
    first = min(int(round(1.0 / dt)), max(steps - 1, 0))
    out = []
    for ti, test in enumerate(levels):
        # A slope has nothing random in it: one trial per level says all.
        n = 1 if test == "slope" else trials
        for li, level in enumerate(levels[test]):
            for k in range(n):
                rng = np.random.default_rng(np.random.SeedSequence([seed, ti, li, k]))
                d = Disturbance(seed=int(rng.integers(2**31)))
                if test.endswith("push") and level > 0:
                    step = int(rng.integers(first, max(steps, first + 1)))
                    sign = 1.0 if rng.random() < 0.5 else -1.0
                    force = sign * level / dt
                    d = Disturbance(pushes={step: (0.0, force, 0.0) if test == "lateral_push" else (force, 0.0, 0.0)},
                                    seed=d.seed)
                elif test == "sensor_noise":
                    d = Disturbance(sensor_noise=level, seed=d.seed)
                elif test == "slope":
                    d = Disturbance(slope=level, seed=d.seed)
                out.append(Trial(test, float(level), k, d))
    return out


def run_trials(spec: Spec, genome: np.ndarray, steps: int, trials: list[Trial]) -> np.ndarray:
    """(n, 4): survived (0/1), distance, steps run, still walking (0/1); a picklable unit of work for executors."""
    out = np.zeros((len(trials), 4))
    for i, t in enumerate(trials):
        r = evaluate(spec, genome, record=True, steps=steps, disturbance=t.disturbance)
        completed = r.stop_reason == COMPLETED
        out[i] = (completed, r.fitness, r.steps, completed and analyse(r.trajectory, r.stop_name).stable)
    return out


@dataclass
class RobustnessRow:
    test: str
    level: float
    trials: int
    survived: int
    mean_distance: float
    walking: int  # of the survivors, those still stable walkers at the end

    @property
    def fraction(self) -> float:
        return self.survived / self.trials if self.trials else float("nan")


def robustness(spec: Spec, genome: np.ndarray, executor: Executor, steps: int = 5000, trials: int = 10,
               seed: int = 0, levels: dict[str, tuple[float, ...]] | None = None) -> list[RobustnessRow]:
    """Survival fraction and mean distance for each test and level."""
    all_trials = make_trials(spec, steps, trials, seed, levels)
    chunk = max(1, len(all_trials) // 16)
    tasks = [(spec, genome, steps, all_trials[i : i + chunk]) for i in range(0, len(all_trials), chunk)]
    results = np.concatenate(executor.map(run_trials, tasks))
    rows: dict[tuple[str, float], list[np.ndarray]] = {}
    for t, r in zip(all_trials, results):
        rows.setdefault((t.test, t.level), []).append(r)
    out = []
    for (test, level), rs in rows.items():
        rs = np.array(rs)
        out.append(RobustnessRow(test, level, len(rs), int(rs[:, 0].sum()), float(rs[:, 1].mean()), int(rs[:, 3].sum())))
    return out
