"""Throughput benchmark: everything bipedga adds, measured side by side against PyBullet's bare physics.

    python benchmarks/throughput.py [--json] [--quick]

All figures come from one run on this machine, so the ratios compare like with like even
on a busy machine; the absolute rates do not travel between machines.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import resource
import shutil
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from benchmarks.workload import REPO, bench_genomes, converged_generation, logged_commands
from bipedga import episode, store
from bipedga import reference as loop_oracle  # the Python reference of the compiled step loop, timed as "python_loop"
from bipedga.evolve import champion_file, evolution_attrs, evolve, prepare_run_dir, replicate_dir, simulated_per_generation
from bipedga.executor import REPLICATES_PER_WORKER, DaskExecutor, LocalExecutor, replicates_at_once
from bipedga.sim import World
from bipedga.spec import Spec, parse_spec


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
    of the replay with World.read after every step ("floor", the floor of any Python loop), the
    setup (world building) time per evaluation ("setup", s), and each loop's rate over the physics
    rate as the median of its pairs (same genome, same round: "episode_vs_physics" and so on).
    """
    world = World()
    tau = spec.actuator.max_torque
    logs = logged_commands(spec, genomes, world)
    # Per replay/evaluation rates; each figure is their median, which a moment of noise on a
    # shared machine (one slow segment of a tenth of a second) does not move.
    rates: dict[str, list[float]] = {key: [] for key in ("physics", "floor", "episode", "python_loop")}
    # Each loop's rate over the physics rate of the same genome in the same round: the ratios are
    # medians of these pairs, so genomes of different cost per step never mix inside one ratio.
    pairs: dict[str, list[float]] = {key: [] for key in ("floor", "episode", "python_loop")}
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
            pairs["floor"].append(rates["floor"][-1] / rates["physics"][-1])
            # The replay's check reads the waist, so the evaluations score the waist too (the same
            # episode and cost whatever point the spec's fitness reads).
            waist = spec.with_overrides(episode={"fitness": "waist"})
            for key, evaluate in evaluators.items():
                t0 = time.perf_counter()
                r = evaluate(waist, genome, world=world)
                rates[key].append(r.steps / (time.perf_counter() - t0))
                pairs[key].append(rates[key][-1] / rates["physics"][-1])
                if r.steps != len(commands) or replayed != r.fitness:
                    raise RuntimeError(f"the replay did not retrace the evaluation ({key}): {len(commands)} steps to "
                                       f"{replayed!r} ul, the evaluation {r.steps} steps to {r.fitness!r} ul")
    n_setup = 50
    t0 = time.perf_counter()
    for i in range(n_setup):
        world.build(spec, logs[i % len(logs)][1])
    setup = (time.perf_counter() - t0) / n_setup
    world.close()
    return ({key: float(np.median(r)) for key, r in rates.items()} | {"setup": setup}
            | {f"{key}_vs_physics": float(np.median(r)) for key, r in pairs.items()})


def evolve_evals_per_s(spec: Spec, executor) -> float:
    """A whole small evolution from random genomes (GA, hand-offs, HDF5 writing) through one executor."""
    with tempfile.TemporaryDirectory() as tmp:
        run_dir = Path(tmp) / "run"
        prepare_run_dir(run_dir, spec)
        counted = []
        t0 = time.perf_counter()
        evolve(spec, run_dir, executor, progress=lambda s: counted.append(s.evaluations))
        return sum(counted) / (time.perf_counter() - t0)


def converged_run(directory: Path, spec: Spec) -> tuple[Path, Spec]:
    """A run directory whose spec.run.replicates replicates each hold one generation: a real converged one
    (workload.converged_generation, the spec's population best of it), with its stored fitness and its
    champion's file. Timed evolutions resume it (`timed_generations`), so they run the real pipeline on the
    kind of generation that takes nearly all of a paper-size run's time, not on the first, short-lived
    random generations; each replicate breeds its own next generation from it (replicate r draws from
    (seed, r, generation)). `spec` gives the population, name, run and record settings; the science is
    the stored generation's. Returns the directory and the spec to resume it with."""
    run_spec, genomes, fitness, steps, reasons = converged_generation(spec.ga.population)
    n = spec.ga.population
    run_dir = directory / f"converged-{n}-{spec.run.replicates}"
    first = run_spec.with_overrides(name=spec.name, run=spec.run.model_dump(), record=spec.record.model_dump(),
                                    ga={"generations": 1})
    prepare_run_dir(run_dir, first)
    champion = champion_file(first, 0, 0, genomes[0], episode.evaluate(first, genomes[0]))
    for r in range(spec.run.replicates):
        rep = replicate_dir(run_dir, r)
        rep.mkdir()
        writer = store.EvolutionWriter.create(rep / "evolution.h5", evolution_attrs(first, r), n, genomes.shape[1])
        writer.append(0, genomes, fitness, steps.astype(np.int32), reasons.astype(np.int8), 0, None)
        writer.set_status("complete")
        writer.close()
        store.write_champion(rep / "best.h5", replace(champion, replicate=r))
    return run_dir, first


def timed_generations(spec: Spec, template: Path, executor, generations: int) -> dict[str, float]:
    """`generations` more generations of every replicate of a copy of `template` (converged_run) through
    `executor`, evolved as `bipedga evolve` does (executor.replicates_at_once at a time): evaluations per
    second, and per replicate-generation the wall seconds, this (main) process's CPU seconds (GA, hand-offs,
    result unpacking, HDF5 writing, champion files: the work no worker can share), evaluations and steps."""
    with tempfile.TemporaryDirectory() as tmp:
        run_dir = Path(tmp) / "run"
        shutil.copytree(template, run_dir)
        counted = []
        wall, cpu = time.perf_counter(), time.process_time()
        evolve(spec.with_overrides(ga={"generations": 1 + generations}), run_dir, executor,
               progress=lambda s: counted.append(s.evaluations), resume=True, threads=replicates_at_once(spec.run))
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
        steps = [s for r in range(spec.run.replicates) for s in _steps_per_generation(replicate_dir(run_dir, r) / "evolution.h5", 1)]
    n = generations * spec.run.replicates
    return {"evals_per_s": sum(counted) / wall, "wall_s": wall / n, "main_cpu_s": cpu / n,
            "evaluations": sum(counted) / n, "steps": float(np.mean(steps))}


def projected_speedups(generation_s: float, serial_s: float, longest_episode_s: float,
                       workers: tuple[int, ...] = (8, 32, 128)) -> dict[str, object]:
    """Amdahl's law for one generation, with the bound no number of workers removes:

        T(n) = serial + max((T(1) - serial) / n, longest episode)

    serial: the main process's work per generation (measured as its CPU time, so an upper bound: some of
    it overlaps the next generation's evaluations); the longest episode: a generation ends when its last
    evaluation does, and an evaluation is not split (chunk_size 1 assumed; each hand-off's cost is left
    out, which dask_vs_local measures at 2 workers). Returns the speed-ups over 1 worker and which bound
    limits the largest cluster."""
    parallel = max(generation_s - serial_s, 0.0)
    out: dict[str, object] = {}
    for n in workers:
        waited = max(parallel / n, longest_episode_s)
        out[f"projected_speedup_{n}_workers"] = generation_s / (serial_s + waited)
    bound = "the longest episode" if waited == longest_episode_s else "the evaluations shared out"
    out["projection_limit"] = (f"at {n} workers a generation would take {serial_s + waited:.2f} s: {serial_s:.2f} s serial, "
                               f"{waited:.2f} s set by {bound}")
    return out


def _steps_per_s_from(spec: Spec, genomes: list[np.ndarray], start_at: float, seconds: float) -> float:
    """Episode steps per second of this process over `seconds` from wall time `start_at` (a worker task)."""
    while time.time() < start_at:
        time.sleep(0.005)
    t0, n = time.perf_counter(), 0
    while time.perf_counter() - t0 < seconds:
        for g in genomes:
            n += episode.evaluate(spec, g).steps
    return n / (time.perf_counter() - t0)


def parallel_capacity(spec: Spec, genomes: list[np.ndarray], executors: dict, rounds: int, seconds: float) -> float:
    """What this machine gives two CPU-bound processes at once: the episode loop in two worker processes
    started together, over the same loop in one alone just before, median over rounds. The ceiling of any
    2-worker speed-up here (2.0 on two whole cores; a VM's vCPUs can give less, and it drifts)."""
    out = []
    for _ in range(rounds):
        alone = executors[1].map(_steps_per_s_from, [(spec, genomes, time.time() + 0.2, seconds)])[0]
        start = time.time() + 0.2
        pair = executors[2].map(_steps_per_s_from, [(spec, genomes, start, seconds)] * 2)
        out.append(sum(pair) / alone)
    return float(np.median(out))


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


def _steps_per_generation(evolution_file: Path, first: int = 0) -> list[float]:
    """Steps simulated in each generation of a stored run from `first` on (evolve.simulated_per_generation)."""
    return [float(steps) for _, steps in simulated_per_generation(store.read_evolution(evolution_file))[first:]]


#: The paper-size run whose cost the table is predicted from by default: the confirmatory study's arm 1
#: (the shipped decoupled spec, population 200, 300 generations), harvested with each generation's steps.
REFERENCE_RUN = REPO / "results" / "confirmatory" / "c1_decoupled"


def reference_steps(run_dir: Path | None) -> tuple[list[list[float]], str]:
    """Steps simulated per generation, per replicate, of a converged run: `run_dir`'s evolution files, else
    the committed fitness.csv tables of REFERENCE_RUN (([], why) when neither has them)."""
    from bipedga.rundir import find_replicates

    if run_dir is not None:
        reps = [_steps_per_generation(rep / "evolution.h5") for rep in find_replicates(run_dir)]
        return reps, f"run {run_dir} ({len(reps)} replicates)"
    reps = []
    for table in sorted(REFERENCE_RUN.glob("replicate-*/fitness.csv")):
        with open(table, newline="") as fh:
            rows = list(csv.DictReader(fh))
        if rows and "steps_simulated" in rows[0]:
            reps.append([float(r["steps_simulated"]) for r in rows])
    return reps, f"{REFERENCE_RUN.relative_to(REPO)} ({len(reps)} replicates, fitness.csv)"


def run_seconds(steps_per_generation: list[float], serial_s: float, s_per_step: float) -> float:
    """The cost model: a run's wall seconds as the sum over its generations of (serial + steps x s per step)."""
    return sum(serial_s + steps * s_per_step for steps in steps_per_generation)


def paper_table_hours(generation_s_2_workers: float, steps_per_generation: float, serial_s: float,
                      run_dir: Path | None) -> dict:
    """An estimate of the paper's table on this machine (PAPER_TABLE, 2 workers):

        hours = conditions x replicates x mean over the run's replicates of sum over its generations of
                (serial s + that generation's simulated steps x wall s per step) / 3600

    The wall time per simulated step at 2 workers comes from whole generations measured here
    (timed_generations, resumed from the stored real converged generation: hand-offs, evaluations, HDF5,
    champion files), less their serial part; the steps each generation simulates come from a converged
    run of the paper's size (`run_dir`, or by default the committed confirmatory arm 1, whose fitness.csv
    tables record them), generation 0 and the short-lived early generations included.
    Without either run, the measured generation is taken as every generation, and the source says so.
    """
    reps, where = reference_steps(run_dir)
    per_step = max(generation_s_2_workers - serial_s, 0.0) / steps_per_generation
    t = PAPER_TABLE
    if reps:
        replicate_s = float(np.mean([run_seconds(rep, serial_s, per_step) for rep in reps]))
        source = f"converged run {where}: its generations' simulated steps at the measured cost per step"
        steps = float(np.mean([np.mean(rep) for rep in reps]))
    else:
        replicate_s = t["generations"] * generation_s_2_workers
        source = "the measured converged generation as every generation (no converged run found): high"
        steps = steps_per_generation
    hours = t["conditions"] * t["replicates"] * replicate_s / 3600
    return {"paper_table_hours": hours, "paper_table_replicate_minutes": replicate_s / 60,
            "paper_table_steps_per_generation": steps, "paper_table_s_per_million_steps": per_step * 1e6,
            "paper_table_source": source}


def _median(rows: list[dict[str, float]], key: str) -> float:
    return float(np.median([r[key] for r in rows]))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    ap.add_argument("--quick", action="store_true", help="fewer repetitions (a smoke test of the benchmark)")
    ap.add_argument("--no-dask", action="store_true", help="skip the Dask measurement")
    ap.add_argument("--run", type=Path, help="a converged run directory (replicate-NN/evolution.h5) for paper_table_hours")
    args = ap.parse_args()
    q = args.quick

    spec = Spec()  # the paper's settings: decoupled controller, 2000 steps
    genomes = bench_genomes(spec, 2 if q else 4)
    loops = physics_and_episode_steps_per_s(spec, genomes, 1 if q else 4)
    physics, ep_rate, setup, floor = loops["physics"], loops["episode"], loops["setup"], loops["floor"]
    step_time_2000 = 2000 / ep_rate

    # Two evolutions through each executor, at the paper's population:
    # - converged: three generations resumed from a real converged one (converged_run), the kind that
    #   takes nearly all of a 300-generation run's time; its figures are the targets and the projection's;
    # - first generations: four from random genomes, whose episodes fall within tens of steps, so hand-offs,
    #   GA and HDF5 weigh most there (the figures kept from earlier benchmarks, *_first_generations).
    # The executors are timed in turn and each figure is the median of its rounds (a run of seconds
    # varies by several per cent on its own). The Dask cluster lives only for its own timing: idle, its
    # scheduler, nannies and workers still wake several times a second, which slows a local pool beside it.
    # As many replicates as `bipedga evolve` runs at once on 2 workers (executor.replicates_at_once), each resumed
    # from the converged generation: while one waits for the last episode of its generation or breeds and
    # writes the next, the others keep the workers busy, as in a paper-size run of 6 or 12 replicates.
    population = 40 if q else 200
    bench = parse_spec({"name": "bench", "ga": {"population": population, "generations": 2 if q else 4},
                        "run": {"seed": 7, "replicates": 2 * REPLICATES_PER_WORKER},
                        "record": {"champion_trajectories": "changed"}})
    executors = {1: LocalExecutor(1), 2: LocalExecutor(2)}
    for key, ex in executors.items():  # start the workers outside the timing
        ex.map(episode.evaluate_chunk, [(bench, np.zeros((0, 60)))] * key)
    keys = [1, 2] + ([] if args.no_dask else ["dask"])
    converged: dict = {k: [] for k in keys}
    first: dict = {k: [] for k in keys}
    generations = 1  # the same one generation each time: pairs a few seconds apart, many of them (below)
    with tempfile.TemporaryDirectory() as tmp:
        template, base = converged_run(Path(tmp), bench)
        # This host's speed drifts by 10-20 % over tens of seconds (two episode loops side by side once ran
        # faster each than one alone a minute later), so the converged figures are nine rounds of one
        # generation per executor, back to back, and their ratios medians of those adjacent pairs.
        for r in range(1 if q else 9):
            for key in list(converged):
                if key == "dask":
                    try:
                        ex = DaskExecutor(None, 2)
                    except Exception as exc:  # the extra may be missing; say so rather than fail
                        print(f"dask: not measured ({exc})", file=sys.stderr)
                        del converged["dask"], first["dask"]
                        continue
                    ex.map(episode.evaluate_chunk, [(bench, np.zeros((0, 60)))] * 2)
                else:
                    ex = executors[key]
                spec_k = base.with_overrides(run={"workers": 2 if key == "dask" else key,
                                                  "executor": "dask" if key == "dask" else "local"})
                converged[key].append(timed_generations(spec_k, template, ex, generations))
                if r < (1 if q else 5):  # one replicate, as the earlier benchmarks timed them
                    first[key].append(evolve_evals_per_s(spec_k.with_overrides(ga={"generations": bench.ga.generations},
                                                                               run={"replicates": 1}), ex))
                if key == "dask":
                    ex.close()
        # The serial share at a larger population: one converged generation of 800 on one worker.
        larger = None
        if not q:
            big_template, big = converged_run(Path(tmp), bench.with_overrides(ga={"population": 800}, run={"replicates": 1}))
            larger = timed_generations(big, big_template, executors[1], 1)
    capacity = parallel_capacity(spec, genomes, executors, 1 if q else 5, 1.0 if q else 4.0)
    for ex in executors.values():
        ex.close()
    physics_new, physics_old = physics_vs_previous_defaults(3 if q else 9)

    rate = {k: _median(v, "evals_per_s") for k, v in converged.items()}
    # The ratios pair the executors within each round (the same generations, minutes apart at most), so a
    # machine that slows for a while moves both sides of a ratio; each is the median of its rounds' pairs.
    paired = {k: float(np.median([a["wall_s"] / b["wall_s"] for a, b in zip(converged[k[0]], converged[k[1]])]))
              for k in [(1, 2)] + ([(2, "dask")] if "dask" in converged else [])}
    rate_first = {k: float(np.median(v)) for k, v in first.items()}
    generation_s_1 = _median(converged[1], "wall_s")
    serial_s = _median(converged[1], "main_cpu_s")
    longest_episode_s = setup + 2000 / ep_rate
    table = paper_table_hours(_median(converged[2], "wall_s"), _median(converged[2], "steps"), serial_s, args.run)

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
        "evolve_evals_per_s_1_worker": rate[1],
        "evolve_evals_per_s_2_workers": rate[2],
        "evolve_evals_per_s_dask": rate.get("dask"),
        "setup_s_per_eval": setup,
        "rss_mb_after_200": rss[0],
        "rss_mb_after_2000": rss[1],
        "episode_vs_physics": loops["episode_vs_physics"],
        "speedup_2_workers": paired[(1, 2)],
        "parallel_capacity_2_processes": capacity,
        "speedup_2_workers_vs_capacity": paired[(1, 2)] / capacity,
        "dask_vs_local": paired.get((2, "dask")),
        "evolve_evals_per_s_1_worker_first_generations": rate_first[1],
        "evolve_evals_per_s_2_workers_first_generations": rate_first[2],
        "evolve_evals_per_s_dask_first_generations": rate_first.get("dask"),
        "speedup_2_workers_first_generations": rate_first[2] / rate_first[1],
        "dask_vs_local_first_generations": (rate_first["dask"] / rate_first[2]) if "dask" in rate_first else None,
        "generation_s_1_worker": generation_s_1,
        "serial_s_per_generation": serial_s,
        "serial_share": serial_s / generation_s_1,
        "serial_share_population_800": (larger["main_cpu_s"] / larger["wall_s"]) if larger else None,
        "evaluations_per_generation": _median(converged[1], "evaluations"),
        "converged_replicates": bench.run.replicates,  # evolved at once, each from the converged generation
        "longest_episode_s": longest_episode_s,
        **projected_speedups(generation_s_1, serial_s, longest_episode_s),
        "setup_fraction": setup / step_time_2000,
        "rss_growth_mb": rss[1] - rss[0],
        "read_floor_steps_per_s": floor,
        "read_floor_vs_physics": loops["floor_vs_physics"],
        "python_loop_steps_per_s": loops["python_loop"],
        "python_loop_vs_physics": loops["python_loop_vs_physics"],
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
    dask = result["dask_vs_local"]
    rows = [("physics steps/s (stepSimulation, logged commands)", physics, ""),
            ("physics + state read per step (the floor)", floor, f"floor/physics {result['read_floor_vs_physics']:.3f}"),
            ("episode steps/s, Python oracle (tests/)", loops["python_loop"], f"python/physics {result['python_loop_vs_physics']:.3f}"),
            ("episode steps/s (full evaluation)", ep_rate,
             f"episode/physics {result['episode_vs_physics']:.3f} (target >= 0.90)"),
            ("evolve evals/s, 1 worker (converged)", rate[1], ""),
            ("evolve evals/s, 2 workers (converged)", rate[2], f"speed-up {result['speedup_2_workers']:.2f}x (target >= 1.85)"),
            ("two processes at once / one (this machine)", capacity,
             f"2-worker speed-up / that capacity {result['speedup_2_workers_vs_capacity']:.3f}"),
            ("evolve evals/s, Dask local cluster (2)", rate.get("dask", float("nan")),
             f"Dask/local {dask:.3f} (target >= 0.85)" if dask else "not measured"),
            ("evolve evals/s, 2 workers (first generations)", rate_first[2],
             f"speed-up {result['speedup_2_workers_first_generations']:.2f}x"
             + (f", Dask/local {result['dask_vs_local_first_generations']:.3f}" if dask else "")),
            ("serial s per converged generation", serial_s,
             f"share {result['serial_share']:.2%} of {generation_s_1:.1f} s on 1 worker"
             + (f"; at population 800 {result['serial_share_population_800']:.2%}" if larger else "")),
            ("projected speed-up, 8 / 32 / 128 workers", result["projected_speedup_8_workers"],
             f"{result['projected_speedup_32_workers']:.1f}x / {result['projected_speedup_128_workers']:.1f}x; "
             f"limit {result['projection_limit']}"),
            ("setup ms per evaluation", setup * 1e3, f"setup fraction {result['setup_fraction']:.3%} of a 2000-step evaluation (target <= 2%)"),
            (f"worker peak RSS MB after {marks[0]} evals", rss[0], ""),
            (f"worker peak RSS MB after {marks[1]} evals", rss[1], f"growth {result['rss_growth_mb']:.1f} MB (target < 50)"),
            ("bare physics us/step, new defaults (CPU)", physics_new,
             f"vs previous defaults {result['physics_vs_previous_defaults']:.3f} (target <= 0.6)"),
            ("paper table, hours on 2 workers", table["paper_table_hours"],
             f"{table['paper_table_replicate_minutes']:.1f} min per replicate")]
    for name, value, note in rows:
        print(f"{name:46s} {value:12.1f}   {note}")
    print(f"paper table from: {table['paper_table_source']}")


if __name__ == "__main__":
    main()
