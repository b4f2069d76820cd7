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
from pathlib import Path

import numpy as np

from benchmarks.workload import REPO, bench_genomes, logged_commands
from bipedga import episode, store
from bipedga import ga as gam
from bipedga import reference as loop_oracle  # the Python reference of the compiled step loop, timed as "python_loop"
from bipedga.evolve import evaluate_population, evolve, new_genomes, prepare_run_dir, replicate_dir
from bipedga.executor import DaskExecutor, LocalExecutor
from bipedga.sim import World
from bipedga.spec import Spec, dump_spec, parse_spec, spec_from_text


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


def converged_run(directory: Path, spec: Spec, champion: np.ndarray, executor) -> Path:
    """A run directory whose one stored generation stands in for a converged population: the champion and
    population - 1 of its mutants (the GA's own mutation), evaluated, with the champion's file. Timed
    evolutions resume it (`timed_generations`), so they run the real pipeline on the generations that
    take nearly all of a paper-scale run's time, not on the first, short-lived random generations."""
    rng = np.random.default_rng(14)
    n = spec.ga.population
    genomes = np.concatenate([champion[None], gam.mutate(rng, np.tile(champion, (n - 1, 1)), spec.ga)])
    res = evaluate_population(spec, genomes, executor)
    run_dir = directory / f"converged-{n}"
    first = spec.with_overrides(ga={"generations": 1})
    prepare_run_dir(run_dir, first)
    rep = replicate_dir(run_dir, 0)
    rep.mkdir()
    attrs = {"spec": dump_spec(first), "spec_hash": first.science_hash(), "seed": first.run.seed, "replicate": 0,
             "controller": first.controller.value}
    writer = store.EvolutionWriter.create(rep / "evolution.h5", attrs, n, genomes.shape[1])
    best = int(gam.rank(res[:, 0])[0])
    writer.append(0, genomes, res[:, 0], res[:, 1].astype(np.int32), res[:, 2].astype(np.int8), best, None)
    writer.set_status("complete")
    writer.close()
    result = episode.record_champion(first, genomes[best])
    store.write_champion(rep / "best.h5", store.Champion(dump_spec(first), first.controller.value, first.run.seed, 0, 0,
                                                         result.fitness, result.steps, result.stop_reason, genomes[best],
                                                         None))
    return run_dir


def timed_generations(spec: Spec, template: Path, executor, generations: int) -> dict[str, float]:
    """`generations` more generations of a copy of `template` (converged_run) through `executor`: evaluations
    per second, wall seconds per generation, and this (main) process's CPU seconds per generation (GA,
    hand-offs, result unpacking, HDF5 writing, champion files: the work no worker can share)."""
    with tempfile.TemporaryDirectory() as tmp:
        run_dir = Path(tmp) / "run"
        shutil.copytree(template, run_dir)
        counted = []
        wall, cpu = time.perf_counter(), time.process_time()
        evolve(spec.with_overrides(ga={"generations": 1 + generations}), run_dir, executor,
               progress=lambda s: counted.append(s.evaluations), resume=True)
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
        steps = _steps_per_generation(replicate_dir(run_dir, 0) / "evolution.h5", 1)
    return {"evals_per_s": sum(counted) / wall, "wall_s": wall / generations, "main_cpu_s": cpu / generations,
            "evaluations": sum(counted) / generations, "steps": float(np.mean(steps))}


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
        out[f"projected_speedup_{n}_workers"] = generation_s / (serial_s + max(parallel / n, longest_episode_s))
    n = workers[-1]
    bound = "the longest episode" if longest_episode_s >= parallel / n else "the evaluations shared out"
    total = serial_s + max(parallel / n, longest_episode_s)
    out["projection_limit"] = (f"at {n} workers a generation would take {total:.2f} s: {serial_s:.2f} s serial, "
                               f"{max(parallel / n, longest_episode_s):.2f} s set by {bound}")
    return out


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
    """Steps simulated in each generation of a stored run from `first` on (evolve.new_genomes: what it evaluated)."""
    ev = store.read_evolution(evolution_file)
    out = []
    for g in range(first, ev.generations):
        new = np.arange(ev.genomes.shape[1]) if g == 0 else new_genomes(ev.genomes[g - 1], ev.genomes[g])
        out.append(float(ev.steps[g, new].sum()))
    return out


#: The paper-size run whose cost the table is predicted from by default: the confirmatory study's arm 1
#: (the shipped decoupled spec, population 200, 300 generations), harvested with each generation's steps.
REFERENCE_RUN = REPO / "results" / "confirmatory" / "c1_decoupled"


def _reference_steps(run_dir: Path | None) -> tuple[list[list[float]], str]:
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


def paper_table_hours(generation_s_2_workers: float, steps_per_generation: float, serial_s: float,
                      run_dir: Path | None) -> dict:
    """An estimate of the paper's table on this machine (PAPER_TABLE, 2 workers):

        hours = conditions x replicates x mean over the run's replicates of sum over its generations of
                (serial s + that generation's simulated steps x wall s per step) / 3600

    The wall time per simulated step at 2 workers comes from a whole generation measured here
    (timed_generations on converged_run's stand-in: hand-offs, evaluations, HDF5, champion files), less
    its serial part; the steps each generation simulates come from a real converged run of the paper's
    size (`run_dir`, or by default the committed confirmatory arm 1), generation 0 included: the
    stand-in's mutants of one champion run far longer episodes than a converged population's offspring
    (3x as many steps per generation, measured), so it gives the cost of a step, not of a generation.
    Without either run, the stand-in's generation is taken as the generation, and the source says so.
    """
    reps, where = _reference_steps(run_dir)
    per_step = max(generation_s_2_workers - serial_s, 0.0) / steps_per_generation
    t = PAPER_TABLE
    if reps:
        replicate_s = float(np.mean([sum(serial_s + steps * per_step for steps in rep) for rep in reps]))
        source = f"converged run {where}: its generations' simulated steps at the measured cost per step"
        steps = float(np.mean([np.mean(rep) for rep in reps]))
    else:
        replicate_s = t["generations"] * generation_s_2_workers
        source = "stand-in converged population only (no converged run found): likely high"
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
    # - converged: generations bred from a stand-in converged population (converged_run), the kind that
    #   takes nearly all of a 300-generation run's time; its figures are the targets and the projection's;
    # - first generations: four from random genomes, whose episodes fall within tens of steps, so hand-offs,
    #   GA and HDF5 weigh most there (the figures kept from earlier benchmarks, *_first_generations).
    # The executors are timed in turn and each figure is the median of its rounds (a run of seconds
    # varies by several per cent on its own). The Dask cluster lives only for its own timing: idle, its
    # scheduler, nannies and workers still wake several times a second, which slows a local pool beside it.
    population = 40 if q else 200
    base = parse_spec({"name": "bench", "ga": {"population": population, "generations": 2 if q else 4},
                       "run": {"seed": 7, "replicates": 1}, "record": {"champion_trajectories": "changed"}})
    executors = {1: LocalExecutor(1), 2: LocalExecutor(2)}
    for key, ex in executors.items():  # start the workers outside the timing
        ex.map(episode.evaluate_chunk, [(base, np.zeros((0, 60)))] * key)
    keys = [1, 2] + ([] if args.no_dask else ["dask"])
    converged: dict = {k: [] for k in keys}
    first: dict = {k: [] for k in keys}
    generations = 1 if q else 2
    with tempfile.TemporaryDirectory() as tmp:
        template = converged_run(Path(tmp), base, genomes[0], executors[2])
        for r in range(1 if q else 5):
            for key in list(converged):
                if key == "dask":
                    try:
                        ex = DaskExecutor(None, 2)
                    except Exception as exc:  # the extra may be missing; say so rather than fail
                        print(f"dask: not measured ({exc})", file=sys.stderr)
                        del converged["dask"], first["dask"]
                        continue
                    ex.map(episode.evaluate_chunk, [(base, np.zeros((0, 60)))] * 2)
                else:
                    ex = executors[key]
                spec_k = base.with_overrides(run={"workers": 2 if key == "dask" else key,
                                                  "executor": "dask" if key == "dask" else "local"})
                if r < (1 if q else 3):
                    converged[key].append(timed_generations(spec_k, template, ex, generations))
                first[key].append(evolve_evals_per_s(spec_k, ex))
                if key == "dask":
                    ex.close()
        # The serial share at a larger population: one converged generation of 800 on one worker.
        larger = None
        if not q:
            big = base.with_overrides(ga={"population": 800})
            larger = timed_generations(big, converged_run(Path(tmp), big, genomes[0], executors[2]), executors[1], 1)
    for ex in executors.values():
        ex.close()
    physics_new, physics_old = physics_vs_previous_defaults(3 if q else 9)

    rate = {k: _median(v, "evals_per_s") for k, v in converged.items()}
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
        "speedup_2_workers": rate[2] / rate[1],
        "dask_vs_local": (rate["dask"] / rate[2]) if "dask" in rate else None,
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
