"""Probe (issue 14): PyBullet's other constraint solvers, cost against motion.

    .venv/bin/python benchmarks/solver_types.py [--rounds 2]

PyBullet 3.2.7 offers, besides its default sequential-impulse multibody solver (SI), two MLCP
solvers (PGS and Dantzig), the spec field physics.constraint_solver. This probe prints, for each,
(1) the bare physics per step of benchmarks/physics_settings.py's open-loop timing gaits (this
thread's CPU time, paired in rounds) as a ratio to SI, and (2) the existence walker's and
results/decoupled's walkers' 2000- and 5000-step re-runs, which under SI reproduce their stored
fitness bit for bit.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from benchmarks.physics_settings import TIMING_GAITS, gait_us_per_step
from bipedga import episode
from bipedga.sim import World
from bipedga.spec import Spec, spec_from_text
from bipedga.store import read_champion

ROOT = Path(__file__).resolve().parent.parent

SOLVERS = {"SI (default)": "si", "MLCP PGS": "mlcp_pgs", "MLCP Dantzig": "mlcp_dantzig"}  # physics.constraint_solver
CHAMPIONS = ["results/existence/walker.h5"] + [f"results/decoupled/replicate-0{r}/best.h5" for r in range(4)]


def with_solver(spec: Spec, solver: str) -> Spec:
    return spec.with_overrides(physics={"constraint_solver": solver})


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=2)
    args = ap.parse_args()
    world = World()
    times: dict[str, list[float]] = {name: [] for name in SOLVERS}
    for _ in range(args.rounds):
        for name, solver in SOLVERS.items():
            spec = with_solver(Spec(), solver)
            times[name].append(float(np.mean([gait_us_per_step(world, spec, g) for g in TIMING_GAITS])))
    base = np.median(times["SI (default)"])
    print("bare physics per step, open-loop timing gaits (ratio to SI):")
    for name, t in times.items():
        print(f"  {name:14s} {np.median(t):7.1f} us  {np.median(t) / base:.3f}")
    print("walkers re-run (fitness in 2000 steps; distance, steps and stop in 5000):")
    for name, solver in SOLVERS.items():
        for path in CHAMPIONS:
            champ = read_champion(ROOT / path, with_trajectory=False)
            s = with_solver(spec_from_text(champ.spec_text, source=path), solver)
            short, long = episode.evaluate(s, champ.genome, steps=2000), episode.evaluate(s, champ.genome, steps=5000)
            print(f"  {name:14s} {path:40s} stored {champ.fitness:6.2f}  2000: {short.fitness:6.2f} {short.stop_name:9s}"
                  f"  5000: {long.fitness:6.2f} {long.steps:4d} {long.stop_name}", flush=True)


if __name__ == "__main__":
    main()
