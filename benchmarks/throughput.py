"""Throughput benchmark: everything bipedga adds, measured side by side against PyBullet's bare physics.

    python benchmarks/throughput.py [--json] [--quick]

All figures come from one run on this machine, so the ratios compare like with like even
on a busy machine; the absolute rates do not travel between machines.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from benchmarks.workload import bench_genomes, logged_commands
from bipedga import episode
from bipedga import reference as loop_oracle  # the Python reference of the compiled step loop, timed as "python_loop"
from bipedga.evolve import evaluate_population, evolve, prepare_run_dir
from bipedga.executor import DaskExecutor, LocalExecutor
from bipedga.sim import World
from bipedga.spec import Spec, parse_spec, spec_from_text


def physics_and_episode_steps_per_s(spec: Spec, genomes: list[np.ndarray], repeats: int) -> dict[str, float]:
    """The limit and the full evaluation, timed alternately on the same genomes.

    The limit: each genome's evaluation is recorded and its motor commands worked out
    (logged_commands); the body is then rebuilt and the log replayed open loop, one motor
    command and one stepSimulation per step, with no sensors, networks or stop checks. The
    simulation is deterministic, so the body goes through exactly the evaluation's states and
    contacts, and the difference to the full evaluation (world building included) is what
    bipedga adds.
    Returns the median steps/s of the limit ("physics"), of full evaluations with the compiled loop
    ("episode", what every episode runs) and with its Python oracle ("python_loop", bipedga/reference.py),
    of the replay with World.read after every step ("floor", the floor of any Python loop), and the
    setup (world building) time per evaluation ("setup", s).
    """
    world = World()
    tau = spec.actuator.max_torque
    logs = logged_commands(spec, genomes, world)
    # Per replay/evaluation rates; each figure is their median, which a moment of noise on a
    # shared machine (one slow segment of a tenth of a second) does not move.
    rates: dict[str, list[float]] = {key: [] for key in ("physics", "floor", "episode", "python_loop")}
    evaluators = {"episode": episode.evaluate, "python_loop": loop_oracle.evaluate}
    for _ in range(repeats):
        for genome, urdf, commands in logs:
            world.build(spec, urdf)
            x0 = world.read().position[0]
            t0 = time.perf_counter()
            for v in commands:
                world.drive(v, tau)
                world.step()
            rates["physics"].append(len(commands) / (time.perf_counter() - t0))
            replayed = world.read().position[0] - x0
            # The same replay with the state read after every step (World.read: joint states, base
            # pose, contacts), which any closed-loop controller needs: the floor of a Python loop.
            world.build(spec, urdf)
            t0 = time.perf_counter()
            for v in commands:
                world.drive(v, tau)
                world.step()
                world.read(False)
            rates["floor"].append(len(commands) / (time.perf_counter() - t0))
            # The replay's check reads the waist, so the evaluations score the waist too (the same
            # episode and cost whatever point the spec's fitness reads).
            waist = spec.with_overrides(episode={"fitness": "waist"})
            for key, evaluate in evaluators.items():
                t0 = time.perf_counter()
                r = evaluate(waist, genome, world=world)
                rates[key].append(r.steps / (time.perf_counter() - t0))
                if r.steps != len(commands) or replayed != r.fitness:
                    raise RuntimeError(f"the replay did not retrace the evaluation ({key}): {len(commands)} steps to "
                                       f"{replayed!r} ul, the evaluation {r.steps} steps to {r.fitness!r} ul")
    n_setup = 50
    t0 = time.perf_counter()
    for i in range(n_setup):
        world.build(spec, logs[i % len(logs)][1])
    setup = (time.perf_counter() - t0) / n_setup
    world.close()
    return {key: float(np.median(r)) for key, r in rates.items()} | {"setup": setup}


def evolve_evals_per_s(spec: Spec, executor) -> float:
    """A whole small evolution (GA, hand-offs, HDF5 writing) through one executor."""
    with tempfile.TemporaryDirectory() as tmp:
        run_dir = Path(tmp) / "run"
        prepare_run_dir(run_dir, spec)
        counted = []
        t0 = time.perf_counter()
        evolve(spec, run_dir, executor, progress=lambda s: counted.append(s.evaluations))
        return sum(counted) / (time.perf_counter() - t0)


def _rss_worker(spec: Spec, genome: np.ndarray, marks: list[int]) -> list[float]:
    """Peak RSS (MB) of a fresh worker process after each mark of evaluations."""
    out, done = [], 0
    for mark in marks:
        while done < mark:
            episode.evaluate(spec, genome)
            done += 1
        out.append(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0)
    return out


#: The paper's table: conditions x replicates, each a run of population x generations (issue 14).
PAPER_TABLE = {"conditions": 2, "replicates": 6, "population": 200, "generations": 300}


def physics_vs_previous_defaults(rounds: int) -> tuple[float, float]:
    """Bare physics, us per step, of today's engine defaults and of the previous ones (every run
    stored before issue 14), measured as benchmarks/physics_settings.py does: the same open-loop
    gaits and logged evaluations of the same genomes on both, the settings alternating within each
    round, this thread's CPU time, the median over rounds. Returns (new, previous)."""
    from benchmarks import physics_settings as settings  # imported here: it imports this module
    specs = {"previous": Spec().with_overrides(physics=settings.SETTINGS["previous"]), "defaults": Spec()}
    us = settings.timing(list(specs), rounds, specs)
    return us["defaults"], us["previous"]


def _new_genomes(previous: np.ndarray, genomes: np.ndarray) -> np.ndarray:
    """Indices of the genomes an evolution simulates: not in the previous generation, first copy only
    (evolve.submit_population evaluates nothing it already knows)."""
    seen = {g.tobytes() for g in previous}
    out = []
    for i, g in enumerate(genomes):
        if g.tobytes() not in seen:
            seen.add(g.tobytes())
            out.append(i)
    return np.array(out, dtype=int)


def paper_table_hours(spec: Spec, executor, genomes: list[np.ndarray], run_dir: Path | None) -> dict:
    """An estimate of the paper's table on this machine (PAPER_TABLE, 2 workers):

        hours = conditions x replicates x generations x population x share x mean steps / steps per s / 3600

    share: the fraction of a converged generation actually simulated (kept genomes and exact copies
    are not); mean steps: those genomes' episode lengths; steps per s: the 2-worker evaluation rate
    (world building, hand-offs and all) measured here on such genomes. GA and file writing are left
    out (under 1 % of a generation of long episodes), and generation 0, short episodes of random
    genomes, is counted as converged, so the estimate errs high.
    From `run_dir`'s last quarter of generations when given (a converged run); otherwise from a
    short run: one GA generation bred from the champion of full_episode_genomes.json and 199 of
    its mutants, which stands in for a converged population (the output says which).
    """
    ga = spec.ga.model_copy(update={"population": PAPER_TABLE["population"]})
    if run_dir is not None:
        from bipedga import store
        from bipedga.rundir import find_replicates

        shares, steps, sample = [], [], []
        for rep in find_replicates(run_dir):
            ev = store.read_evolution(rep / "evolution.h5")
            for g in range(max(1, ev.generations * 3 // 4), ev.generations):
                new = _new_genomes(ev.genomes[g - 1], ev.genomes[g])
                shares.append(len(new) / ev.genomes.shape[1])
                steps.extend(ev.steps[g, new].tolist())
            last = ev.generations - 1
            sample.extend(ev.genomes[last, _new_genomes(ev.genomes[last - 1], ev.genomes[last])])
        spec = spec_from_text(store.read_champion(find_replicates(run_dir)[0] / "best.h5", with_trajectory=False).spec_text)
        share, mean_steps = float(np.mean(shares)), float(np.mean(steps))
        timed = np.array(sample[:PAPER_TABLE["population"]])
        source = f"converged run {run_dir}: last quarter of its generations"
    else:
        from bipedga import ga as gam

        rng = np.random.default_rng(14)
        champion = genomes[0]
        start = np.concatenate([champion[None], gam.mutate(rng, np.tile(champion, (ga.population - 1, 1)), ga)])
        fitness = evaluate_population(spec, start, executor)[:, 0]
        off = gam.next_generation(rng, start, fitness, ga)
        new = _new_genomes(start, off.genomes)
        share, timed, mean_steps = len(new) / ga.population, off.genomes[new], None
        source = ("short run (no converged run given, --run DIR): one generation bred from a full-episode "
                  "champion and 199 of its mutants, standing in for a converged population")
    t0 = time.perf_counter()
    results = evaluate_population(spec, timed, executor)
    wall = time.perf_counter() - t0
    steps_per_s = float(results[:, 1].sum() / wall)
    if mean_steps is None:
        mean_steps = float(results[:, 1].mean())
    t = PAPER_TABLE
    hours = t["conditions"] * t["replicates"] * t["generations"] * t["population"] * share * mean_steps / steps_per_s / 3600
    return {"paper_table_hours": hours, "paper_table_share_simulated": share, "paper_table_mean_steps": mean_steps,
            "paper_table_steps_per_s_2_workers": steps_per_s, "paper_table_source": source}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    ap.add_argument("--quick", action="store_true", help="fewer repetitions (a smoke test of the benchmark)")
    ap.add_argument("--no-dask", action="store_true", help="skip the Dask measurement")
    ap.add_argument("--run", type=Path, help="a converged run directory (replicate-NN/evolution.h5) for paper_table_hours")
    args = ap.parse_args()
    q = args.quick

    spec = Spec()  # the paper's settings: decoupled controller, 2000 steps
    genomes = bench_genomes(spec)
    loops = physics_and_episode_steps_per_s(spec, genomes, 1 if q else 8)
    physics, ep_rate, setup, floor = loops["physics"], loops["episode"], loops["setup"], loops["floor"]
    step_time_2000 = 2000 / ep_rate

    # A fixed evolution at the paper's population: random genomes fall early, so this measures
    # the whole pipeline (GA, hand-offs, champion re-runs, HDF5) as the first generations of a run see it.
    evo = parse_spec({"name": "bench", "ga": {"population": 40 if q else 200, "generations": 2 if q else 4},
                      "run": {"seed": 7, "replicates": 1}, "record": {"champion_trajectories": "changed"}})
    # The three executors are timed in turn, five rounds (one with --quick), and each figure is
    # the median of its rounds: a run of a few seconds varies by several per cent on its own.
    # The Dask cluster lives only for its own timing: idle, its scheduler, nannies and workers
    # still wake several times a second, which took 5-10 % off the local pools measured beside it.
    executors = {1: LocalExecutor(1), 2: LocalExecutor(2)}
    specs = {1: evo.with_overrides(run={"workers": 1}), 2: evo.with_overrides(run={"workers": 2}),
             "dask": evo.with_overrides(run={"workers": 2, "executor": "dask"})}
    for key, ex in executors.items():  # start the workers outside the timing
        ex.map(episode.evaluate_chunk, [(evo, np.zeros((0, 60)))] * key)
    rounds: dict = {1: [], 2: []} | ({} if args.no_dask else {"dask": []})
    for _ in range(1 if q else 5):
        for key in list(rounds):
            if key == "dask":
                try:
                    ex = DaskExecutor(None, 2)
                except Exception as exc:  # the extra may be missing; say so rather than fail
                    print(f"dask: not measured ({exc})", file=sys.stderr)
                    del rounds["dask"]
                    break
                ex.map(episode.evaluate_chunk, [(evo, np.zeros((0, 60)))] * 2)
                rounds[key].append(evolve_evals_per_s(specs[key], ex))
                ex.close()
            else:
                rounds[key].append(evolve_evals_per_s(specs[key], executors[key]))
    table = paper_table_hours(spec, executors[2], genomes, args.run)
    for ex in executors.values():
        ex.close()
    physics_new, physics_old = physics_vs_previous_defaults(3 if q else 9)
    rates = {key: float(np.median(r)) for key, r in rounds.items()}
    dask_rate = rates.get("dask")

    # Memory after 200 and 2000 evaluations of short episodes: world building, not stepping,
    # is what could leak, and short episodes keep the measurement to seconds.
    marks = [200, 2000]
    mem_spec = spec.with_overrides(episode={"steps": 50 if q else 200})
    ex = LocalExecutor(1)
    rss = ex.map(_rss_worker, [(mem_spec, genomes[0], marks)])[0]
    ex.close()

    result = {
        "physics_steps_per_s": physics,
        "episode_steps_per_s": ep_rate,
        "evolve_evals_per_s_1_worker": rates[1],
        "evolve_evals_per_s_2_workers": rates[2],
        "evolve_evals_per_s_dask": dask_rate,
        "setup_s_per_eval": setup,
        "rss_mb_after_200": rss[0],
        "rss_mb_after_2000": rss[1],
        "episode_vs_physics": ep_rate / physics,
        "speedup_2_workers": rates[2] / rates[1],
        "dask_vs_local": (dask_rate / rates[2]) if dask_rate else None,
        "setup_fraction": setup / step_time_2000,
        "rss_growth_mb": rss[1] - rss[0],
        "read_floor_steps_per_s": floor,
        "read_floor_vs_physics": floor / physics,
        "python_loop_steps_per_s": loops["python_loop"],
        "python_loop_vs_physics": loops["python_loop"] / physics,
        "compiled_loop": True,  # every episode runs the compiled loop (kept for old readers of this output)
        "physics_us_per_step": physics_new,
        "physics_previous_defaults_us_per_step": physics_old,
        "physics_vs_previous_defaults": physics_new / physics_old,
        **table,
        "genomes": len(genomes),
        "cpus": os.cpu_count(),
        "quick": q,
    }
    if args.json:
        print(json.dumps(result))
        return
    rows = [("physics steps/s (stepSimulation, logged commands)", physics, ""),
            ("physics + state read per step (the floor)", floor, f"floor/physics {result['read_floor_vs_physics']:.3f}"),
            ("episode steps/s, Python oracle (tests/)", loops["python_loop"], f"python/physics {result['python_loop_vs_physics']:.3f}"),
            ("episode steps/s (full evaluation)", ep_rate,
             f"episode/physics {result['episode_vs_physics']:.3f} (target >= 0.90)"),
            ("evolve evals/s, 1 worker", rates[1], ""),
            ("evolve evals/s, 2 workers", rates[2], f"speed-up {result['speedup_2_workers']:.2f}x (target >= 1.85)"),
            ("evolve evals/s, Dask local cluster (2)", dask_rate or float("nan"),
             f"Dask/local {result['dask_vs_local']:.3f} (target >= 0.85)" if dask_rate else "not measured"),
            ("setup ms per evaluation", setup * 1e3, f"setup fraction {result['setup_fraction']:.3%} of a 2000-step evaluation (target <= 2%)"),
            (f"worker peak RSS MB after {marks[0]} evals", rss[0], ""),
            (f"worker peak RSS MB after {marks[1]} evals", rss[1], f"growth {result['rss_growth_mb']:.1f} MB (target < 50)"),
            ("bare physics us/step, new defaults (CPU)", physics_new,
             f"vs previous defaults {result['physics_vs_previous_defaults']:.3f} (target <= 0.6)"),
            ("paper table, hours on 2 workers", table["paper_table_hours"],
             f"share simulated {table['paper_table_share_simulated']:.2f}, mean {table['paper_table_mean_steps']:.0f} steps, "
             f"{table['paper_table_steps_per_s_2_workers']:.0f} steps/s (goal <= 1.5 h)")]
    for name, value, note in rows:
        print(f"{name:42s} {value:12.1f}   {note}")
    print(f"paper table from: {table['paper_table_source']}")


if __name__ == "__main__":
    main()
