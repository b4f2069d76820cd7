"""The evolutionary run: replicates of the GA, evaluations through an executor, every generation stored.

`evolve` never prints: it reports each finished generation to a `progress` callback.
"""

from __future__ import annotations

import shutil
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from bipedga import controller as ctl
from bipedga import episode, ga, store
from bipedga.errors import BipedgaError
from bipedga.executor import Executor, run_together
from bipedga.spec import Spec, dump_spec, load_spec, spec_from_text


@dataclass
class GenerationStatus:
    """What `progress` receives after each generation."""

    replicate: int
    replicates: int
    generation: int
    generations: int
    best: float
    mean: float
    evaluations: int  # evaluated in this generation (kept genomes and exact copies are not evaluated again)
    seconds: float  # wall time of this generation


@dataclass
class ReplicateSummary:
    replicate: int
    generations: int
    best_fitness: float
    best_generation: int
    status: str


def replicate_dir(run_dir: Path, replicate: int) -> Path:
    return Path(run_dir) / f"replicate-{replicate:02d}"


def evaluate_population(spec: Spec, genomes: np.ndarray, executor: Executor) -> np.ndarray:
    """(n, 3) fitness, steps, stop reason for every genome, in order."""
    return submit_population(spec, genomes, executor, None)()[0]


#: What a submitted population gives back: its (n, 3) fitness, steps and stop reasons, the
#: recorded results {index: EpisodeResult}, and how many genomes were actually evaluated.
Evaluated = tuple[np.ndarray, dict[int, episode.EpisodeResult], int]


def _packed(result: episode.EpisodeResult) -> episode.EpisodeResult:
    return replace(result, trajectory=store.pack_trajectory(result.trajectory))


def _evaluate_chunk_packed(spec: Spec, genomes: np.ndarray, record_above: float) -> tuple[np.ndarray, dict]:
    """episode.evaluate_chunk_recording, run on a worker: its trajectories come back already compressed
    for the store (store.pack_trajectory), which keeps that work off the main process."""
    out, recorded = episode.evaluate_chunk_recording(spec, genomes, record_above)
    return out, {i: _packed(r) for i, r in recorded.items()}


def _record_packed(spec: Spec, genome: np.ndarray) -> episode.EpisodeResult:
    """episode.record_champion, run on a worker, its trajectory compressed there (see _evaluate_chunk_packed)."""
    return _packed(episode.record_champion(spec, genome))


def chunk_bounds(n: int, chunk_size: int, workers: int) -> tuple[list[int], list[int]]:
    """Where the hand-offs of `n` genomes start and end: chunk_size genomes each, except the last
    2 x workers genomes, sent one each. A generation ends with its last evaluation, so the tail is
    cut fine: a worker that frees up near the end takes one more genome, not a chunk, and the others
    wait at most one episode (the genomes are sent longest-guessed first). Results never depend on it."""
    tail = min(n, 2 * max(1, workers)) if chunk_size > 1 else 0
    starts = list(range(0, n - tail, chunk_size)) + list(range(n - tail, n))
    ends = [min(i + chunk_size, n - tail) for i in starts[: len(starts) - tail]] + [i + 1 for i in range(n - tail, n)]
    return starts, ends


def submit_population(spec: Spec, genomes: np.ndarray, executor: Executor, record_above: float | None,
                      expected_steps: np.ndarray | None = None,
                      known: dict[bytes, tuple[float, int, int]] | None = None) -> Callable[[], Evaluated]:
    """Start evaluating `genomes` on the executor; the returned function waits and gives their
    (n, 3) fitness, steps and stop reasons, the trajectory of every genome whose fitness exceeds
    `record_above`, recorded by the worker that evaluated it ({index in genomes: result}), and
    the number of genomes evaluated.

    A genome identical bit for bit to one in `known` (genome bytes -> its fitness, steps and stop
    reason) or to an earlier one in `genomes` is not evaluated again: evaluation is deterministic,
    so it gets its twin's results. (In a converged run about half the new genomes are copies of
    kept ones: one-point crossing of two identical parents gives them back.)

    With `expected_steps` (a guess of each genome's episode length) the longest are sent first,
    so that a generation does not end with one worker busy on a long episode and the others
    idle. The order sent changes nothing else: results come back in the order of `genomes`.
    """
    known = known or {}
    keys = [g.tobytes() for g in genomes]
    first: dict[bytes, int] = {}  # genome -> the index of its first occurrence, the one evaluated
    for i, k in enumerate(keys):
        if k not in known and k not in first:
            first[k] = i
    todo = np.fromiter(first.values(), dtype=np.int64, count=len(first))

    def fill(out: np.ndarray) -> np.ndarray:
        res = np.empty((len(genomes), 3))
        res[todo] = out
        for i, k in enumerate(keys):
            if first.get(k) != i:
                res[i] = known[k] if k in known else res[first[k]]
        return res

    if len(todo) == 0:
        return lambda: (fill(np.zeros((0, 3))), {}, 0)
    order = todo if expected_steps is None else todo[np.argsort(-np.asarray(expected_steps)[todo], kind="stable")]
    sent = genomes[order]
    starts, ends = chunk_bounds(len(sent), spec.run.chunk_size, spec.run.workers)
    if record_above is None:
        pending = executor.submit(episode.evaluate_chunk, [(spec, sent[i:j]) for i, j in zip(starts, ends)])
    else:
        pending = executor.submit(_evaluate_chunk_packed, [(spec, sent[i:j], record_above) for i, j in zip(starts, ends)])

    def collect() -> Evaluated:
        chunks = pending.result()
        if record_above is None:
            out, recorded = np.concatenate(chunks), {}
        else:
            out = np.concatenate([c[0] for c in chunks])
            recorded = {int(order[i + j]): r for i, (_, rec) in zip(starts, chunks) for j, r in rec.items()}
        by_index = np.empty((len(genomes), 3))
        by_index[order] = out
        return fill(by_index[todo]), recorded, len(todo)

    return collect


def new_genomes(previous: np.ndarray, genomes: np.ndarray) -> np.ndarray:
    """Indices of the genomes of a generation that an evolution simulated: not in the previous generation
    (its kept genomes keep their fitness), first copy only (a twin gets its twin's results); see
    submit_population. For what a stored run cost, and what the next one will (benchmarks/throughput.py)."""
    seen = {g.tobytes() for g in previous}
    out = []
    for i, g in enumerate(genomes):
        if g.tobytes() not in seen:
            seen.add(g.tobytes())
            out.append(i)
    return np.array(out, dtype=int)


def simulated_per_generation(evolution: store.Evolution) -> list[tuple[int, int]]:
    """(genomes evaluated, steps simulated) of every generation of a stored run, as evolve ran them
    (new_genomes; generation 0 is all evaluated): what each generation cost."""
    out, n = [], evolution.genomes.shape[1]
    for g in range(evolution.generations):
        new = np.arange(n) if g == 0 else new_genomes(evolution.genomes[g - 1], evolution.genomes[g])
        out.append((len(new), int(evolution.steps[g, new].sum())))
    return out


def champion_file(spec: Spec, replicate: int, generation: int, genome: np.ndarray,
                   result: episode.EpisodeResult) -> store.Champion:
    return store.Champion(dump_spec(spec), spec.controller.value, spec.run.seed, replicate, generation,
                          result.fitness, result.steps, result.stop_reason, genome, result.trajectory)


#: Run settings that say how and where evaluations run; results never depend on them, so a
#: resumed run may change them.
EXECUTION_FIELDS = frozenset({"run.workers", "run.executor", "run.scheduler", "run.chunk_size", "run.recycle_after"})
#: A resumed run may also go on for more generations or add replicates: generation g depends only
#: on generation g-1 and on (seed, replicate, g), so a run extended from 40 to 100 generations, or
#: from 3 to 6 replicates, is bit for bit the run asked for that size from the start.
EXTENSIBLE_FIELDS = frozenset({"ga.generations", "run.replicates"})


def generation_world(spec: Spec, generation: int) -> Spec:
    """The spec generation `generation` is evaluated under: the spec itself, or with
    episode.sensor_noise_redraw its generation's own noise stream (seed sensor_noise_seed + g,
    redraw off: the world a champion of that generation was scored in, which its file holds)."""
    ep = spec.episode
    if not ep.sensor_noise_redraw:
        return spec
    seed = (ep.sensor_noise_seed + generation) % 2**63
    return spec.with_overrides(episode={"sensor_noise_seed": seed, "sensor_noise_redraw": False})


def _flat(spec: Spec) -> dict[str, object]:
    out: dict[str, object] = {}
    for key, value in spec.model_dump(mode="json").items():
        if isinstance(value, dict):
            out.update({f"{key}.{k}": v for k, v in value.items()})
        else:
            out[key] = value
    return out


def spec_difference(old: Spec, new: Spec, ignore: frozenset[str] = EXECUTION_FIELDS) -> str | None:
    """The first setting that differs between two specs ('ga.population was 200, now 100'), or None."""
    a, b = _flat(old), _flat(new)
    for key in a:
        if key not in ignore and a[key] != b[key]:
            return f"{key} was {a[key]!r}, now {b[key]!r}"
    return None


def _check_stored_spec(path: Path, attrs: dict, spec: Spec) -> None:
    """Refuse to continue a replicate evolved under other settings, naming the first that changed."""
    stored_hash = str(attrs.get("spec_hash", ""))
    if stored_hash == spec.science_hash():
        return
    diff = None
    if "spec" in attrs:
        stored = spec_from_text(str(attrs["spec"]), source=str(path))
        diff = spec_difference(stored, spec, ignore=EXECUTION_FIELDS | EXTENSIBLE_FIELDS | {"name"})
        if diff is None:
            return
    raise BipedgaError(f"{path}: this replicate was evolved with a different spec ({diff or f'hash {stored_hash}, now {spec.science_hash()}'}); "
                       "resume with the run's own spec.yaml")


def _summary(rep_dir: Path, replicate: int, generations: int, best_fitness: float) -> ReplicateSummary:
    best_generation = store.read_champion(rep_dir / "best.h5", with_trajectory=False).generation
    return ReplicateSummary(replicate, generations, best_fitness, int(best_generation), "complete")


def evolution_attrs(spec: Spec, replicate: int) -> dict:
    """What a new evolution file records of its run: the spec, its science hash, seed, replicate, controller."""
    return {"spec": dump_spec(spec), "spec_hash": spec.science_hash(), "seed": spec.run.seed,
            "replicate": replicate, "controller": spec.controller.value}


def run_replicate(spec: Spec, replicate: int, rep_dir: Path, executor: Executor,
                  progress: Callable[[GenerationStatus], None] | None = None, resume: bool = False) -> ReplicateSummary:
    """Evolve one replicate to spec.ga.generations, continuing a stored one when `resume`.

    A resumed replicate ends bit for bit as an uninterrupted one would: generation g draws only
    from generation_rng(seed, replicate, g), and its input is generation g-1's genomes and
    fitness, which the file holds.
    """
    try:
        rep_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise BipedgaError(f"{rep_dir}: cannot create the replicate directory: {exc.strerror or exc}") from None
    path = rep_dir / "evolution.h5"
    length = ctl.architecture(spec.controller).genome_length
    gas = spec.ga
    mode = spec.record.champion_trajectories
    if resume and path.exists():
        writer = store.EvolutionWriter.reopen(path)
        try:
            _check_stored_spec(path, dict(writer.f.attrs), spec)
            if writer.generations_complete > gas.generations:
                raise BipedgaError(f"{path}: holds {writer.generations_complete} generations, more than the "
                                   f"{gas.generations} asked for; a run can be extended, not shortened")
            if str(writer.f.attrs.get("spec_hash", "")) != spec.science_hash():
                writer.set_spec(dump_spec(spec), spec.science_hash())
        except BaseException:
            writer.close()
            raise
    else:
        writer = store.EvolutionWriter.create(path, evolution_attrs(spec, replicate), gas.population, length)
    try:
        start_at = writer.generations_complete
        if start_at > 0:
            genomes, fitness, steps, reasons = writer.last_generation()
            champ_genome = genomes[ga.rank(fitness)[0]].copy()
        else:
            genomes = fitness = steps = reasons = champ_genome = None
        best_traj: dict | None = None  # the current champion's trajectory, once recorded
        redraw = spec.episode.sensor_noise_redraw

        def start(g: int, genomes: np.ndarray | None, fitness: np.ndarray | None, steps: np.ndarray | None,
                  reasons: np.ndarray | None):
            """Breed generation g from generation g-1 and send its new genomes to the workers, under
            the spec generation g is scored in (`generation_world`), which is returned with them."""
            rng = ga.generation_rng(spec.run.seed, replicate, g)
            world = generation_world(spec, g)
            if g == 0:
                first = ga.initial_population(rng, gas, length)
                return first, None, submit_population(world, first, executor, None), world
            # Only a new genome fitter than the current champion can replace it: the champion is
            # kept, first in the next generation, and ranking is stable, so a tie leaves it champion.
            # A new genome's episode is guessed to last as long as its longer-lived parent's; copies
            # of kept genomes are not evaluated again (`known`).
            best = float(fitness[ga.rank(fitness)[0]])
            off = ga.next_generation(rng, genomes, fitness, gas)
            guess = steps[off.parents].max(axis=1)
            if redraw:  # a new noise stream: the kept genomes' fitness came from another, so score all again
                guess = np.concatenate([steps[off.kept], guess])
                return off.genomes, None, submit_population(world, off.genomes, executor, None, guess), world
            known = {genomes[k].tobytes(): (fitness[k], steps[k], reasons[k]) for k in off.kept}
            return off.genomes, off.kept, submit_population(world, off.new, executor, best, guess, known), world

        nxt = start(start_at, genomes, fitness, steps, reasons) if start_at < gas.generations else None
        t0 = time.perf_counter()
        for g in range(start_at, gas.generations):
            new_genomes, kept, collect, world = nxt  # world: the spec generation g is scored under
            res, rec, n_eval = collect()
            if kept is None:
                fitness, steps, reasons = res[:, 0], res[:, 1].astype(np.int32), res[:, 2].astype(np.int8)
                found = {}
            else:
                found = {len(kept) + i: r for i, r in rec.items()}
                fitness = np.concatenate([fitness[kept], res[:, 0]])
                steps = np.concatenate([steps[kept], res[:, 1].astype(np.int32)])
                reasons = np.concatenate([reasons[kept], res[:, 2].astype(np.int8)])
            genomes = new_genomes
            champ = int(ga.rank(fitness)[0])
            changed = champ_genome is None or not np.array_equal(genomes[champ], champ_genome)
            # A resumed run has not recorded its current champion yet; "all" needs its trajectory,
            # but best.h5 already holds that champion, found in an earlier generation.
            need = changed or (mode == "all" and best_traj is None)
            recording = executor.submit(_record_packed, [(world, genomes[champ])]) if need and champ not in found else None
            # The next generation depends only on this one's genomes and fitness: its evaluations start
            # now, so the workers are busy while this generation's champion is recorded and it is written.
            nxt = start(g + 1, genomes, fitness, steps, reasons) if g + 1 < gas.generations else None
            if need:
                if recording is None:
                    result = found[champ]
                else:
                    result = episode.check_rerun(recording.result()[0], fitness[champ], steps[champ], reasons[champ])
                best_traj = result.trajectory
                if changed:
                    store.write_champion(rep_dir / "best.h5", champion_file(world, replicate, g, genomes[champ], result))
            traj = best_traj if mode == "all" or (mode == "changed" and changed) else None
            champ_genome = genomes[champ].copy()
            writer.append(g, genomes, fitness, steps, reasons, champ, traj)
            if progress is not None:
                now = time.perf_counter()
                progress(GenerationStatus(replicate, spec.run.replicates, g, gas.generations, float(fitness[champ]),
                                          float(np.mean(fitness)), n_eval, now - t0))
                t0 = now
        writer.set_status("complete")
    except KeyboardInterrupt:
        writer.abandon("interrupted")
        raise
    except BaseException:
        writer.abandon("failed")
        raise
    writer.close()
    return _summary(rep_dir, replicate, gas.generations, float(fitness[int(ga.rank(fitness)[0])]))


def prepare_run_dir(run_dir: Path, spec: Spec, overwrite: bool = False, resume: bool = False) -> None:
    """Create the run directory and its spec.yaml, refusing to clobber an existing run or to resume a changed one."""
    run_dir = Path(run_dir)
    if resume and overwrite:
        raise BipedgaError("--resume continues a run and --overwrite replaces it: choose one")
    if run_dir.exists() and not run_dir.is_dir():
        raise BipedgaError(f"{run_dir}: exists and is not a directory")
    if resume:
        if not (run_dir / "spec.yaml").is_file():
            raise BipedgaError(f"{run_dir}: no run to resume (spec.yaml missing)")
        stored = load_spec(run_dir / "spec.yaml")
        diff = spec_difference(stored, spec, ignore=EXECUTION_FIELDS | EXTENSIBLE_FIELDS)
        if diff:
            raise BipedgaError(f"{run_dir}: cannot resume with a changed spec ({diff}); "
                               "resume with the run's own spec.yaml (bipedga resume RUN_DIR), or start a new run")
        if spec.ga.generations < stored.ga.generations:
            raise BipedgaError(f"{run_dir}: ran for {stored.ga.generations} generations; a run can be extended "
                               f"(--generations above {stored.ga.generations}), not shortened")
        if spec.run.replicates < stored.run.replicates:
            raise BipedgaError(f"{run_dir}: has {stored.run.replicates} replicates; replicates can be added "
                               f"(--replicates above {stored.run.replicates}), not dropped")
        if (spec.ga.generations, spec.run.replicates) != (stored.ga.generations, stored.run.replicates):
            try:
                (run_dir / "spec.yaml").write_text(dump_spec(spec))
            except OSError as exc:
                raise BipedgaError(f"{run_dir}: cannot write spec.yaml: {exc.strerror or exc}") from None
        return
    try:
        if run_dir.exists() and any(run_dir.iterdir()):
            if not overwrite:
                raise BipedgaError(f"{run_dir}: run directory exists; pass --overwrite to replace it or --resume to continue it")
            if not (run_dir / "spec.yaml").is_file():
                raise BipedgaError(f"{run_dir}: not a bipedga run directory (no spec.yaml); --overwrite deletes only runs")
            for path in sorted(run_dir.glob("replicate-*/evolution.h5")):
                if store.in_use(path):
                    raise BipedgaError(f"{path}: in use by another process (is a bipedga evolve still running on it?); "
                                       "not overwriting")
            shutil.rmtree(run_dir)
        run_dir.mkdir(parents=True, exist_ok=True)
        (run_dir / "spec.yaml").write_text(dump_spec(spec))
    except OSError as exc:
        raise BipedgaError(f"{run_dir}: cannot write the run directory: {exc.strerror or exc}") from None


def evolve(spec: Spec, run_dir: Path, executor: Executor,
           progress: Callable[[GenerationStatus], None] | None = None, resume: bool = False,
           only: Sequence[int] | None = None, threads: int = 1) -> list[ReplicateSummary]:
    """Run every replicate into run_dir (prepared by `prepare_run_dir`) and write the best.h5 of those run.

    With `resume`, complete replicates are kept and the others continue from their last complete generation.
    `only` runs just those replicates (0-based, each below spec.run.replicates), bit for bit as the whole
    run would: replicate r draws only from (seed, r, generation), so replicates can be spread over
    machines or sessions (an array job) and their directories put side by side. For the same reason
    `threads` replicates may evolve at once on the one executor (executor.run_together, sized by
    executor.replicates_at_once): each keeps the workers busy while another waits for the last episode of
    its generation or breeds and writes the next, and `progress` is then called from their threads.
    """
    run_dir = Path(run_dir)
    chosen = range(spec.run.replicates) if only is None else sorted(set(only))
    for r in chosen:
        if not 0 <= r < spec.run.replicates:
            raise BipedgaError(f"replicate {r}: the spec has replicates 0-{spec.run.replicates - 1} (run.replicates {spec.run.replicates})")

    def job(r: int) -> Callable[[Executor], ReplicateSummary]:
        def run(shared: Executor) -> ReplicateSummary:
            done = completed_replicate(spec, run_dir, r) if resume else None
            return done or run_replicate(spec, r, replicate_dir(run_dir, r), shared, progress, resume=resume)
        return run

    summaries = run_together([job(r) for r in chosen], executor, threads)
    write_run_best(run_dir, summaries)
    return summaries


def completed_replicate(spec: Spec, run_dir: Path, replicate: int) -> ReplicateSummary | None:
    """The summary of a replicate already evolved to spec.ga.generations under this spec, else None."""
    rep = replicate_dir(run_dir, replicate)
    if not (rep / "evolution.h5").exists():
        return None
    done = store.read_evolution(rep / "evolution.h5")
    if done.attrs.get("status") != "complete" or done.generations < spec.ga.generations:
        return None
    _check_stored_spec(done.path, done.attrs, spec)
    return _summary(rep, replicate, done.generations, float(done.champion_fitness[-1]))


def write_run_best(run_dir: Path, summaries: list[ReplicateSummary]) -> None:
    """RUN_DIR/best.h5: the champion of the replicate with the highest best fitness (the first on ties)."""
    best = max(summaries, key=lambda s: s.best_fitness)
    store.copy_champion(replicate_dir(run_dir, best.replicate) / "best.h5", Path(run_dir) / "best.h5")
