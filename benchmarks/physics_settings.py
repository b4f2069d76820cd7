"""Engine settings (spec.physics) side by side: bare physics per step and the equal-science checks (issue 14).

    .venv/bin/python benchmarks/physics_settings.py [--rounds 7] [--genomes 300] [--quick]

One run measures every setting on the same work, so the ratios compare like with like on a
shared machine:
1. Bare physics, us per step (drive + stepSimulation, no sensors or networks): open-loop hip
   sinusoids that walk the whole episode, and the motor commands logged from the evaluations
   of the benchmark's full-episode genomes, each replayed on the setting it was logged on.
   Settings alternate within every round; each figure is the median over rounds.
2. Open-loop gaits (studies/open_loop_sinusoids.py's grid) at tau_max 20, 30, 45: how many
   complete 2000 steps, the best distance, and the change of each gait's distance.
3. Random genomes (as generation 0 makes them), decoupled and global sensing, paper episodes:
   the stop reasons, and any episode unstable under a setting that was not under the previous one.
"""

from __future__ import annotations

import argparse
import itertools
import math
import time
from collections import Counter
from pathlib import Path

import numpy as np

from benchmarks import workload
from benchmarks.workload import bench_genomes
from bipedga import controller as ctl
from bipedga import episode
from bipedga.body import build_urdf, morphology_from_genes
from bipedga.sim import World
from bipedga.spec import Spec
from studies import open_loop_sinusoids as open_loop

HERE = Path(__file__).resolve().parent



#: The engine settings compared; "previous" is every run stored before issue 14.
SETTINGS: dict[str, dict] = {
    "previous": {"merge_fixed_links": False, "solver_iterations": 50, "cone_friction": True},
    "merged, 10 it": {"merge_fixed_links": True, "solver_iterations": 10, "cone_friction": True},
    "merged, 10 it, no cone": {"merge_fixed_links": True, "solver_iterations": 10, "cone_friction": False},
    "separate, 10 it": {"merge_fixed_links": False, "solver_iterations": 10, "cone_friction": True},
    "merged, 20 it": {"merge_fixed_links": True, "solver_iterations": 20, "cone_friction": True},
    "merged, 50 it": {"merge_fixed_links": True, "solver_iterations": 50, "cone_friction": True},
    # The solver stops early once converged (PyBullet's solverResidualThreshold; its default is 1e-7).
    "merged, 50 it, residual 1e-3": {"merge_fixed_links": True, "solver_iterations": 50, "solver_residual_threshold": 1e-3},
    "merged, 50 it, residual 1e-2": {"merge_fixed_links": True, "solver_iterations": 50, "solver_residual_threshold": 1e-2},
    "merged, 50 it, no cone": {"merge_fixed_links": True, "solver_iterations": 50, "cone_friction": False},
    "merged, MLCP PGS": {"merge_fixed_links": True, "solver_iterations": 50, "constraint_solver": "mlcp_pgs"},
    "merged, MLCP Dantzig": {"merge_fixed_links": True, "solver_iterations": 50, "constraint_solver": "mlcp_dantzig"},
}
#: Gaits of the open-loop grid (A, B, f, phase) that walk all 2000 steps at tau_max 45.
TIMING_GAITS = ((0.45, 0.2, 2.0, math.pi), (0.45, 0.1, 1.0, math.pi), (0.2, 0.05, 1.0, 0.0))


#: This thread's CPU time: on a machine shared with research runs, wall time also counts waiting for a core.
_clock = time.thread_time


def spec_for(name: str, **sections) -> Spec:
    return Spec().with_overrides(physics=SETTINGS[name], **sections)


def gait_us_per_step(world: World, spec: Spec, gait: tuple[float, float, float, float]) -> float:
    """The open-loop gait for a whole episode (no stop rules); time of drive + step only."""
    a, b, freq, phase = gait
    tau, kp, dt = spec.actuator.max_torque, spec.actuator.kp, spec.physics.time_step
    world.build(spec, build_urdf(spec.body, morphology_from_genes(np.zeros(3), spec.body), tau, spec.physics.merge_fixed_links))
    state = world.read(False)
    spent = 0.0
    for t in range(spec.episode.steps):
        w = 2 * math.pi * freq * t * dt
        target = np.array([b * math.sin(w + phase), a * math.sin(w), 0.0, -b * math.sin(w + phase), -a * math.sin(w), 0.0])
        command = (kp * (target - state.angles)).tolist()
        t0 = _clock()
        world.drive(command, tau)
        world.step()
        spent += _clock() - t0
        state = world.read(False)
    return spent / spec.episode.steps * 1e6


def logged_commands(spec: Spec, genomes: list[np.ndarray]) -> list[tuple[str, list[list[float]]]]:
    world = World()
    out = [(urdf, commands) for _, urdf, commands in workload.logged_commands(spec, genomes, world)]
    world.close()
    return out


def replay_us_per_step(world: World, spec: Spec, urdf: str, commands: list[list[float]]) -> float:
    world.build(spec, urdf)
    tau = spec.actuator.max_torque
    t0 = _clock()
    for v in commands:
        world.drive(v, tau)
        world.step()
    return (_clock() - t0) / len(commands) * 1e6


def timing(names: list[str], rounds: int, specs: dict[str, Spec] | None = None) -> dict[str, float]:
    """us per step of each setting (SETTINGS names, or the given specs), median of alternating rounds."""
    world = World()
    specs = specs or {n: spec_for(n) for n in names}
    genomes = bench_genomes(Spec())  # evolved genomes that run the whole episode
    logs = {n: logged_commands(specs[n], genomes) for n in names}
    per_round: dict[str, list[float]] = {n: [] for n in names}
    for r in range(rounds):
        order = names if r % 2 == 0 else names[::-1]  # alternate, so no setting always runs first
        for n in order:
            figures = [gait_us_per_step(world, specs[n], g) for g in TIMING_GAITS]
            figures += [replay_us_per_step(world, specs[n], u, c) for u, c in logs[n]]
            per_round[n].append(float(np.mean(figures)))
    world.close()
    return {n: float(np.median(v)) for n, v in per_round.items()}


def open_loop_grid(name: str, taus: list[float]) -> dict[float, list[tuple[float, bool]]]:
    world = World()
    out = {}
    for tau in taus:
        spec = spec_for(name, actuator={"max_torque": tau})
        gaits = itertools.product(open_loop.AMPLITUDES, open_loop.ROLLS, open_loop.FREQUENCIES, open_loop.PHASES)
        out[tau] = [(x, done) for x, _, done in (open_loop.run(world, spec, *g) for g in gaits)]
    world.close()
    return out


def random_outcomes(name: str, n: int) -> list[tuple[str, int, float, int]]:
    """(controller, seed, fitness, stop reason) of n random genomes each of decoupled and global sensing."""
    world = World()
    out = []
    for controller in ("decoupled", "global_sensing"):
        spec = spec_for(name, controller=controller)
        a = ctl.architecture(controller)
        for seed in range(n if controller == "decoupled" else n // 3):
            g = np.round(np.random.default_rng(1000 + seed).uniform(-1, 1, a.genome_length), 2)
            r = episode.evaluate(spec, g, world=world)
            out.append((controller, seed, r.fitness, r.stop_reason))
    world.close()
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--rounds", type=int, default=7)
    p.add_argument("--genomes", type=int, default=300, help="random decoupled genomes (a third as many global sensing)")
    p.add_argument("--wall", action="store_true", help="time by the wall clock instead of this thread's CPU time")
    p.add_argument("--quick", action="store_true", help="a smoke run: 1 round, 20 genomes, tau 45 only")
    p.add_argument("--settings", nargs="*", default=list(SETTINGS), choices=list(SETTINGS))
    args = p.parse_args()
    if args.wall:
        global _clock
        _clock = time.perf_counter
    rounds, n, taus = (1, 20, [45.0]) if args.quick else (args.rounds, args.genomes, [20.0, 30.0, 45.0])
    names = ["previous"] + [s for s in args.settings if s != "previous"]
    defaults = Spec().physics
    print(f"spec defaults: merge_fixed_links={defaults.merge_fixed_links}, solver_iterations={defaults.solver_iterations}, "
          f"cone_friction={defaults.cone_friction}")

    t0 = time.perf_counter()
    us = timing(names, rounds)
    print(f"\n1. Bare physics (drive + stepSimulation), CPU us per step, median of {rounds} alternating rounds "
          f"({len(TIMING_GAITS)} open-loop gaits + {len(bench_genomes(Spec()))} logged evaluation(s), 2000 steps each):")
    for name in names:
        print(f"   {name:24s} {us[name]:6.1f} us   vs previous {us[name] / us['previous']:.3f}")

    print("\n2. Open-loop hip sinusoids (studies/open_loop_sinusoids.py grid, 72 gaits):")
    grids = {name: open_loop_grid(name, taus) for name in names}
    for tau in taus:
        old = grids["previous"][tau]
        best_old = max((x for x, d in old if d), default=float("nan"))
        print(f"   tau_max {tau:4.1f}  previous: {sum(d for _, d in old):2d} complete, best {best_old:6.2f} ul")
        for name in names[1:]:
            new = grids[name][tau]
            best_new = max((x for x, d in new if d), default=float("nan"))
            both = [(xo, xn) for (xo, do), (xn, dn) in zip(old, new) if do and dn]
            rel = [abs(xn - xo) / abs(xo) for xo, xn in both if abs(xo) > 1.0]
            flips = sum(do != dn for (_, do), (_, dn) in zip(old, new))
            print(f"   {'':13s}{name:24s}: {sum(d for _, d in new):2d} complete ({flips} gaits changed class), best {best_new:6.2f} ul "
                  f"({(best_new - best_old) / best_old:+.1%}); gaits complete in both, |change| > 1 ul walkers: "
                  f"median {np.median(rel) if rel else float('nan'):.1%}, max {max(rel, default=float('nan')):.1%} of {len(rel)}")

    print(f"\n3. Random genomes ({n} decoupled, {n // 3} global sensing, 2000-step episodes), stop reasons:")
    outcomes = {name: random_outcomes(name, n) for name in names}
    for name in names:
        counts = Counter(episode.STOP_REASONS[int(o[3])] for o in outcomes[name])
        fit = np.array([o[2] for o in outcomes[name]])
        line = ", ".join(f"{k} {counts.get(k, 0)}" for k in episode.STOP_REASONS)
        extra = ""
        if name != "previous":
            old = outcomes["previous"]
            new_unstable = sum(o[3] == episode.UNSTABLE and p[3] != episode.UNSTABLE for o, p in zip(outcomes[name], old))
            same = sum(o[3] == p[3] for o, p in zip(outcomes[name], old))
            corr = np.corrcoef(fit, [p[2] for p in old])[0, 1]
            extra = f"; unstable here, not before: {new_unstable}; same stop reason {same}/{len(old)}; fitness r {corr:.3f}"
        print(f"   {name:24s} {line}; mean fitness {fit.mean():+.3f}{extra}")
    print(f"\n({time.perf_counter() - t0:.0f} s)")


if __name__ == "__main__":
    main()
