"""End to end through the installed `bipedga` command: run layout, worker-count independence, champions that
re-simulate to their stored fitness, elitism, refusals that leave data alone."""

from __future__ import annotations

import hashlib
import io
import os
import re
import shutil
import struct
import subprocess
import sys
import threading
from pathlib import Path

import h5py
import numpy as np
import pytest
import typer.main

import bipedga
from bipedga import episode, store
from bipedga.cli import app
from bipedga.evolve import chunk_bounds, evaluate_population, evolve, generation_world, prepare_run_dir, submit_population
from bipedga.executor import InlineExecutor, LocalExecutor
from bipedga.spec import load_spec, spec_from_text

TIMEOUT = 300


def run_cli(exe: Path, *args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    env = dict(os.environ, COLUMNS="100", NO_COLOR="1")
    return subprocess.run([str(exe), *args], check=False, capture_output=True, text=True, timeout=TIMEOUT, cwd=cwd, env=env)


def error_lines(res: subprocess.CompletedProcess) -> list[str]:
    """Non-blank stderr lines, less the banner pybullet's C module prints when it is imported (not bipedga's)."""
    return [line for line in res.stderr.splitlines() if line.strip() and not line.startswith("pybullet build time:")]


def snapshot(root: Path) -> dict[str, tuple[str, int]]:
    """Content hash and modification time of every file under root."""
    return {str(p.relative_to(root)): (hashlib.sha256(p.read_bytes()).hexdigest(), p.stat().st_mtime_ns)
            for p in sorted(root.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def runs(tmp_path_factory, bipedga_exe, repo):
    """experiments/smoke.yaml evolved twice, with one worker process and with two."""
    out = {}
    for workers in (1, 2):
        run_dir = tmp_path_factory.mktemp("runs") / f"smoke-w{workers}"
        res = run_cli(bipedga_exe, "evolve", str(repo / "experiments" / "smoke.yaml"), "--out", str(run_dir),
                      "--workers", str(workers))
        assert res.returncode == 0, res.stdout + res.stderr
        out[workers] = run_dir
    return out


@pytest.fixture(scope="module")
def smoke(repo):
    return load_spec(repo / "experiments" / "smoke.yaml")


def _evolutions(run_dir: Path, spec) -> list[store.Evolution]:
    return [store.read_evolution(run_dir / f"replicate-{r:02d}" / "evolution.h5") for r in range(spec.run.replicates)]


# -- layout -------------------------------------------------------------------------


def test_run_layout(runs, smoke):
    run_dir = runs[1]
    G, P = smoke.ga.generations, smoke.ga.population
    L = 60
    assert (run_dir / "spec.yaml").is_file() and (run_dir / "best.h5").is_file()
    assert sorted(p.name for p in run_dir.iterdir()) == ["best.h5", "replicate-00", "replicate-01", "spec.yaml"]
    stored = load_spec(run_dir / "spec.yaml")
    assert stored.science_hash() == smoke.science_hash() and stored.run.workers == 1
    for r in range(smoke.run.replicates):
        rep = run_dir / f"replicate-{r:02d}"
        assert (rep / "best.h5").is_file()
        with h5py.File(rep / "evolution.h5", "r") as f:
            assert f.attrs["format"] == store.FORMAT and f.attrs["kind"] == "evolution"
            assert f.attrs["status"] == "complete" and f.attrs["generations_complete"] == G
            assert int(f.attrs["replicate"]) == r and int(f.attrs["seed"]) == smoke.run.seed
            assert spec_from_text(str(f.attrs["spec"])).science_hash() == smoke.science_hash()
            g = f["generations"]
            assert g["fitness"].shape == (G, P) and g["fitness"].dtype == np.float64
            assert g["genomes"].shape == (G, P, L)
            assert g["steps"].shape == (G, P) and g["stop_reason"].shape == (G, P)
            assert list(g["stop_reason"].attrs["names"]) == list(episode.STOP_REASONS)
            c = f["champions"]
            assert c["fitness"].shape == (G,) and c["genome"].shape == (G, L)
            keys = sorted(c["trajectories"].keys())
            assert keys and keys[0] == "0000" and all(len(k) == 4 and k.isdigit() for k in keys)
            for k in keys:
                t = c[f"trajectories/{k}"]
                assert set(episode.TRAJECTORY_FIELDS) | {"hidden"} == set(t.keys())
                n = t["time"].shape[0]
                assert 0 < n <= smoke.episode.steps
                for name, shape in episode.TRAJECTORY_FIELDS.items():
                    assert t[name].shape == (n,) + shape, name


@pytest.mark.skipif(shutil.which("h5dump") is None, reason="h5dump not installed (Debian package hdf5-tools)")
def test_run_files_are_readable_with_h5dump(runs):
    for path in sorted(runs[1].rglob("*.h5")):
        res = subprocess.run(["h5dump", "-H", str(path)], check=False, capture_output=True, text=True, timeout=60)
        assert res.returncode == 0, f"{path}: {res.stderr}"
        assert 'ATTRIBUTE "format"' in res.stdout


def test_trajectories_stored_when_the_champion_changed(runs, smoke):
    assert smoke.record.champion_trajectories == "changed"
    for ev in _evolutions(runs[1], smoke):
        changed = [0] + [g for g in range(1, ev.generations)
                         if not np.array_equal(ev.champion_genome[g], ev.champion_genome[g - 1])]
        assert ev.trajectory_generations == changed


# -- the results --------------------------------------------------------------------


def test_one_and_two_workers_give_identical_runs(runs, smoke):
    for a, b in zip(_evolutions(runs[1], smoke), _evolutions(runs[2], smoke)):
        assert np.array_equal(a.fitness, b.fitness)
        assert np.array_equal(a.genomes, b.genomes)
        assert np.array_equal(a.steps, b.steps) and np.array_equal(a.stop_reason, b.stop_reason)
        assert np.array_equal(a.champion_fitness, b.champion_fitness)
        assert np.array_equal(a.champion_genome, b.champion_genome)
        assert a.trajectory_generations == b.trajectory_generations
        for g in a.trajectory_generations:
            ta, tb = store.read_trajectory(a.path, g), store.read_trajectory(b.path, g)
            assert all(np.array_equal(ta[k], tb[k]) for k in ta)
    ca, cb = store.read_champion(runs[1] / "best.h5"), store.read_champion(runs[2] / "best.h5")
    assert ca.fitness == cb.fitness and np.array_equal(ca.genome, cb.genome)


def test_replicates_evolved_at_once_equal_one_after_another(runs, smoke, tmp_path):
    """The command line evolves several replicates at once on the shared workers (executor.replicates_at_once);
    evolving them one after another gives the same files, bit for bit."""
    run_dir = tmp_path / "one-after-another"
    prepare_run_dir(run_dir, smoke)
    pool = LocalExecutor(2)
    try:
        evolve(smoke, run_dir, pool, threads=1)
    finally:
        pool.close()
    for a, b in zip(_evolutions(run_dir, smoke), _evolutions(runs[2], smoke)):
        assert np.array_equal(a.fitness, b.fitness) and np.array_equal(a.genomes, b.genomes)
        assert np.array_equal(a.steps, b.steps) and np.array_equal(a.champion_genome, b.champion_genome)
        for g in a.trajectory_generations:
            ta, tb = store.read_trajectory(a.path, g), store.read_trajectory(b.path, g)
            assert all(np.array_equal(ta[k], tb[k]) for k in ta)
    assert a.trajectory_generations == b.trajectory_generations


def test_replicates_evolve_at_once_on_a_pool_one_at_a_time_inline(tmp_path, smoke):
    """Which replicates run at once, seen from their progress reports: on a pool both are under way
    together; inline (one physics client in this process) the second starts after the first ends."""
    for executor, interleaved in ((LocalExecutor(1), True), (InlineExecutor(), False)):
        run_dir = tmp_path / type(executor).__name__
        prepare_run_dir(run_dir, smoke)
        order = []
        try:
            evolve(smoke, run_dir, executor, progress=lambda s, order=order: order.append(s.replicate), threads=2)
        finally:
            executor.close()
        firsts = [order.index(r) for r in (0, 1)]
        lasts = [len(order) - 1 - order[::-1].index(r) for r in (0, 1)]
        assert sorted(order) == [0] * smoke.ga.generations + [1] * smoke.ga.generations
        assert (max(firsts) < min(lasts)) == interleaved, order


def test_replicates_differ(runs, smoke):
    a, b = _evolutions(runs[1], smoke)
    assert not np.array_equal(a.genomes[0], b.genomes[0])


def test_stored_champions_resimulate_to_their_fitness(runs, smoke):
    run_dir = runs[1]
    for ev in _evolutions(run_dir, smoke):
        spec = spec_from_text(str(ev.attrs["spec"]))
        for g in range(ev.generations):
            champ = int(np.flatnonzero(ev.fitness[g] == ev.champion_fitness[g])[0])
            assert np.array_equal(ev.genomes[g, champ], ev.champion_genome[g])
            r = episode.evaluate(spec, ev.champion_genome[g], record=g in ev.trajectory_generations)
            assert r.fitness == ev.champion_fitness[g], f"replicate {ev.attrs['replicate']} generation {g}"
            assert (r.steps, r.stop_reason) == (ev.steps[g, champ], ev.stop_reason[g, champ])
            if r.trajectory is not None:
                stored = store.read_trajectory(ev.path, g)
                assert all(np.array_equal(stored[k], r.trajectory[k]) for k in stored)
        rep_best = store.read_champion(ev.path.parent / "best.h5")
        assert rep_best.fitness == ev.champion_fitness.max()
        assert episode.evaluate(spec_from_text(rep_best.spec_text), rep_best.genome).fitness == rep_best.fitness
    best = store.read_champion(run_dir / "best.h5")
    assert best.fitness == max(ev.champion_fitness.max() for ev in _evolutions(run_dir, smoke))
    r = episode.evaluate(spec_from_text(best.spec_text), best.genome, record=True)
    assert r.fitness == best.fitness and (r.steps, r.stop_reason) == (best.steps, best.stop_reason)
    assert all(np.array_equal(best.trajectory[k], r.trajectory[k]) for k in best.trajectory)


def test_every_stored_genome_resimulates_to_its_fitness(runs, smoke):
    ev = _evolutions(runs[2], smoke)[1]
    spec = spec_from_text(str(ev.attrs["spec"]))
    res = episode.evaluate_chunk(spec, ev.genomes.reshape(-1, ev.genomes.shape[-1]))
    assert np.array_equal(res[:, 0], ev.fitness.reshape(-1))
    assert np.array_equal(res[:, 1], ev.steps.reshape(-1)) and np.array_equal(res[:, 2], ev.stop_reason.reshape(-1))


def test_elitism(runs, smoke):
    keep = smoke.ga.n_keep
    for ev in _evolutions(runs[1], smoke):
        assert np.all(np.diff(ev.champion_fitness) >= 0)
        np.testing.assert_array_equal(ev.champion_fitness, ev.fitness.max(axis=1))
        for g in range(1, ev.generations):
            order = np.argsort(-ev.fitness[g - 1], kind="stable")[:keep]
            # The kept genomes come first, with the fitness they were given before.
            assert np.array_equal(ev.genomes[g, :keep], ev.genomes[g - 1, order])
            assert np.array_equal(ev.fitness[g, :keep], ev.fitness[g - 1, order])
        assert np.all(np.abs(ev.genomes) <= 1) and np.array_equal(ev.genomes, np.round(ev.genomes, smoke.ga.decimals))


def die_once_then_evaluate(marker: str, spec, genomes):
    """Kills its worker process the first time it runs (as a crash inside the physics engine would)."""
    if not os.path.exists(marker):
        Path(marker).write_text("died")
        os._exit(1)
    return episode.evaluate_chunk(spec, genomes)


def test_batches_in_flight_survive_a_worker_death_in_an_earlier_one(tmp_path, make_spec, random_genome):
    """Two batches submitted before either is collected: the first kills its worker, which breaks
    the pool under the second too; both still return exactly the results of a plain evaluation."""
    spec = make_spec(episode={"steps": 60})
    genomes = np.array([random_genome(seed=s) for s in range(6)])
    marker = str(tmp_path / "died")
    ex = LocalExecutor(2)
    try:
        first = ex.submit(die_once_then_evaluate, [(marker, spec, genomes[:2]), (marker, spec, genomes[2:4])])
        second = ex.submit(episode.evaluate_chunk, [(spec, genomes[4:5]), (spec, genomes[5:])])
        out_first, out_second = first.result(), second.result()
    finally:
        ex.close()
    assert ex.restarts == 1 and os.path.exists(marker)
    assert np.array_equal(np.concatenate(out_first), episode.evaluate_chunk(spec, genomes[:4]))
    assert np.array_equal(np.concatenate(out_second), episode.evaluate_chunk(spec, genomes[4:]))


def die_sending_result(marker: str, spec, genomes):
    """Dies the first time it runs after writing the start of a result to the pool's result pipe,
    as a worker killed while sending one does: the pool's own manager thread then waits for the
    rest of the message forever, because the other workers hold the pipe open."""
    if not os.path.exists(marker):
        Path(marker).write_text("died")
        frame = sys._getframe()
        while "result_queue" not in frame.f_locals:  # concurrent.futures.process._process_worker
            frame = frame.f_back
        os.write(frame.f_locals["result_queue"]._writer.fileno(), struct.pack("!i", 1000) + b"half a result")
        os._exit(1)
    return episode.evaluate_chunk(spec, genomes)


@pytest.mark.parametrize("die", [die_once_then_evaluate, die_sending_result], ids=["killed", "killed_while_sending"])
def test_worker_death_is_survived_with_identical_results(tmp_path, make_spec, random_genome, die):
    spec = make_spec(episode={"steps": 60})
    genomes = np.array([random_genome(seed=s) for s in range(4)])
    marker = str(tmp_path / "died")
    ex = LocalExecutor(2)
    try:
        out = ex.map(die, [(marker, spec, genomes[:2]), (marker, spec, genomes[2:])])
    finally:
        ex.close()
    assert ex.restarts == 1 and os.path.exists(marker)
    assert np.array_equal(np.concatenate(out), episode.evaluate_chunk(spec, genomes))
    # No pool thread is left blocked (on half a result): the interpreter joins them at exit.
    from concurrent.futures.process import _ExecutorManagerThread

    for t in threading.enumerate():
        if isinstance(t, _ExecutorManagerThread):
            t.join(timeout=10)
            assert not t.is_alive(), "a pool's manager thread is still blocked: the process would hang at exit"


def test_a_future_a_broken_pool_never_resolves_is_redone(make_spec, random_genome):
    """CPython 3.11's pool can break while work is submitted and leave that work's future pending
    forever; a batch waiting on it is redone on a new pool instead of hanging. The race is too rare
    to provoke, so its outcome is set up: a batch on a real pool with one future that nothing will
    ever resolve, on a pool marked broken as terminate_broken marks it."""
    from concurrent.futures import Future

    spec = make_spec(episode={"steps": 60})
    genomes = np.array([random_genome(seed=s) for s in range(4)])
    ex = LocalExecutor(2)
    try:
        batch = ex.submit(episode.evaluate_chunk, [(spec, genomes[:2]), (spec, genomes[2:])])
        batch.futures[1] = Future()  # never resolved
        batch.pool._broken = "a child process terminated abruptly"
        out = batch.result()
    finally:
        ex.close()
    assert ex.restarts == 1
    assert np.array_equal(np.concatenate(out), episode.evaluate_chunk(spec, genomes))


def test_longest_first_sending_changes_no_result(make_spec, random_genome):
    spec = make_spec(episode={"steps": 120}, run={"chunk_size": 2})
    genomes = np.array([random_genome(seed=s) for s in range(7)])
    plain = episode.evaluate_chunk(spec, genomes)
    threshold = float(np.median(plain[:, 0]))
    guess = np.array([5, 120, 7, 120, 1, 60, 30])  # sent as 1, 3, 5, 6, 2, 0, 4
    res, recorded, n = submit_population(spec, genomes, InlineExecutor(), threshold, guess)()
    assert np.array_equal(res, plain) and n == 7
    assert sorted(recorded) == list(np.flatnonzero(plain[:, 0] > threshold))
    assert all(r.fitness == plain[i, 0] for i, r in recorded.items())
    # Recorded trajectories come back compressed for the store, the same arrays once written.
    for i, r in recorded.items():
        assert any(isinstance(v, store.PackedArray) for v in r.trajectory.values())
        with h5py.File(io.BytesIO(), "w") as f:
            store._write_trajectory(f.create_group("t"), r.trajectory)
            again = episode.evaluate(spec, genomes[i], record=True).trajectory
            assert all(np.array_equal(f["t"][k][()], again[k]) for k in again)


def test_copies_of_evaluated_genomes_are_not_evaluated_again(make_spec, random_genome):
    """A genome identical to a kept one, or to an earlier new one, takes its twin's results."""
    spec = make_spec(episode={"steps": 120}, run={"chunk_size": 2})
    a, b, c, d = (random_genome(seed=s) for s in range(4))
    kept_result = episode.evaluate(spec, a)
    known = {a.tobytes(): (kept_result.fitness, kept_result.steps, kept_result.stop_reason)}
    genomes = np.array([b, a, c, b, a, d, c])  # 3 new distinct genomes, 4 copies
    ex = _CountingExecutor()
    threshold = -1e9  # every evaluated genome is recorded, copies are not
    res, recorded, n = submit_population(spec, genomes, ex, threshold, np.arange(7.0), known)()
    assert np.array_equal(res, episode.evaluate_chunk(spec, genomes))
    assert n == 3 and ex.calls.count("_evaluate_chunk_packed") == len(chunk_bounds(3, 2, spec.run.workers)[0])
    assert sorted(recorded) == [0, 2, 5]  # first occurrences only


def test_hand_offs_cover_every_genome_once_and_end_one_genome_each():
    """chunk_size genomes per hand-off, the last 2 x workers one each (a generation ends evenly)."""
    for n in range(0, 60):
        for size in (1, 2, 3, 7):
            for workers in (0, 1, 2, 8):
                starts, ends = chunk_bounds(n, size, workers)
                assert [i for a, b in zip(starts, ends) for i in range(a, b)] == list(range(n))
                assert all(1 <= b - a <= size for a, b in zip(starts, ends))
                tail = min(n, 2 * max(1, workers)) if size > 1 else 0
                assert all(b - a == 1 for a, b in list(zip(starts, ends))[len(starts) - tail:])
    assert list(zip(*chunk_bounds(9, 2, 2))) == [(0, 2), (2, 4), (4, 5), (5, 6), (6, 7), (7, 8), (8, 9)]


def test_inline_executor_gives_the_same_population_results(make_spec, random_genome):
    spec = make_spec(episode={"steps": 60}, run={"chunk_size": 3})
    genomes = np.array([random_genome(seed=s) for s in range(7)])
    inline = evaluate_population(spec, genomes, InlineExecutor())
    assert inline.shape == (7, 3)
    assert np.array_equal(inline, episode.evaluate_chunk(spec, genomes))


class _CountingExecutor(InlineExecutor):
    def __init__(self) -> None:
        self.calls: list[str] = []

    def map(self, fn, tasks):
        self.calls += [fn.__name__] * len(tasks)
        return super().map(fn, tasks)


def test_new_champions_are_recorded_where_they_were_evaluated(tmp_path, make_spec):
    """After generation 0 a new champion's trajectory comes back with its evaluation, not from a
    serial re-run that would leave the other workers idle; the stored result is the same."""
    spec = make_spec(ga={"population": 12, "generations": 5}, episode={"steps": 150}, run={"replicates": 1})
    ex = _CountingExecutor()
    prepare_run_dir(tmp_path / "run", spec)
    evolve(spec, tmp_path / "run", ex)
    ev = store.read_evolution(tmp_path / "run" / "replicate-00" / "evolution.h5")
    assert len(ev.trajectory_generations) >= 2  # the champion changed after generation 0
    assert ex.calls.count("_record_packed") == 1  # generation 0's only
    for g in ev.trajectory_generations:
        again = episode.record_champion(spec, ev.champion_genome[g])
        stored = store.read_trajectory(ev.path, g)
        assert all(np.array_equal(stored[k], again.trajectory[k]) for k in stored)


def test_noise_redraw_scores_each_generation_kept_genomes_too_in_its_own_stream(tmp_path, make_spec):
    """episode.sensor_noise_redraw: generation g's every genome, kept ones included, is scored in stream
    seed + g; the champion file holds that stream, so it replays its fitness; resuming changes nothing."""
    spec = make_spec(episode={"steps": 150, "sensor_noise": 0.05, "sensor_noise_seed": 4, "sensor_noise_redraw": True},
                     ga={"population": 8, "generations": 4})
    prepare_run_dir(tmp_path / "run", spec)
    evolve(spec, tmp_path / "run", InlineExecutor())
    ev = store.read_evolution(tmp_path / "run" / "replicate-00" / "evolution.h5")
    rescored_differently = 0
    for g in range(4):
        world = generation_world(spec, g)
        assert (world.episode.sensor_noise_seed, world.episode.sensor_noise_redraw) == (4 + g, False)
        again = evaluate_population(world, ev.genomes[g], InlineExecutor())
        assert np.array_equal(again[:, 0], ev.fitness[g])
        if g:  # a genome kept from generation g-1 was scored again, in the new stream
            old = {ev.genomes[g - 1][i].tobytes(): ev.fitness[g - 1][i] for i in range(8)}
            rescored_differently += sum(old[k.tobytes()] != f for k, f in zip(ev.genomes[g], ev.fitness[g]) if k.tobytes() in old)
    assert rescored_differently > 0
    champ = store.read_champion(tmp_path / "run" / "best.h5", with_trajectory=False)
    world = spec_from_text(champ.spec_text)
    assert world.episode.sensor_noise_seed == 4 + champ.generation and not world.episode.sensor_noise_redraw
    assert episode.evaluate(world, champ.genome).fitness == champ.fitness
    # Two generations, then resumed to four: the same run.
    short = spec.with_overrides(ga={"generations": 2})
    prepare_run_dir(tmp_path / "short", short)
    evolve(short, tmp_path / "short", InlineExecutor())
    prepare_run_dir(tmp_path / "short", spec, resume=True)
    evolve(spec, tmp_path / "short", InlineExecutor(), resume=True)
    resumed = store.read_evolution(tmp_path / "short" / "replicate-00" / "evolution.h5")
    assert np.array_equal(resumed.fitness, ev.fitness) and np.array_equal(resumed.genomes, ev.genomes)


# -- refusals -----------------------------------------------------------------------


def test_existing_run_is_refused_without_overwrite(runs, bipedga_exe, repo):
    run_dir = runs[1]
    before = snapshot(run_dir)
    res = run_cli(bipedga_exe, "evolve", str(repo / "experiments" / "smoke.yaml"), "--out", str(run_dir), "--workers", "1")
    assert res.returncode != 0
    lines = error_lines(res)
    assert len(lines) == 1, res.stderr
    assert str(run_dir) in lines[0] and "--overwrite" in lines[0] and "Traceback" not in res.stderr
    assert snapshot(run_dir) == before


def test_overwrite_replaces_a_run_with_the_same_results(runs, bipedga_exe, repo, tmp_path, smoke):
    copy = tmp_path / "again"
    shutil.copytree(runs[1], copy)
    (copy / "stray.txt").write_text("left over")
    res = run_cli(bipedga_exe, "evolve", str(repo / "experiments" / "smoke.yaml"), "--out", str(copy), "--workers", "1",
                  "--overwrite")
    assert res.returncode == 0, res.stderr
    assert not (copy / "stray.txt").exists()
    for a, b in zip(_evolutions(runs[1], smoke), _evolutions(copy, smoke)):
        assert np.array_equal(a.fitness, b.fitness) and np.array_equal(a.champion_genome, b.champion_genome)


@pytest.mark.parametrize("text, field", [
    ("name: bad\nga:\n  populaton: 8\n", "ga.populaton"),
    ("name: bad\nepisode:\n  steps: -5\n", "episode.steps"),
    ("name: bad\ncontroller: centralised\n", "controller"),
])
def test_bad_spec_fails_in_one_line_and_creates_nothing(bipedga_exe, tmp_path, text, field):
    spec = tmp_path / "bad.yaml"
    spec.write_text(text)
    out = tmp_path / "run"
    res = run_cli(bipedga_exe, "evolve", str(spec), "--out", str(out), cwd=tmp_path)
    assert res.returncode != 0
    lines = error_lines(res)
    assert len(lines) == 1 and field in lines[0] and str(spec) in lines[0], res.stderr
    assert not out.exists() and not (tmp_path / "runs").exists()


def test_missing_spec_file(bipedga_exe, tmp_path):
    res = run_cli(bipedga_exe, "evolve", str(tmp_path / "nope.yaml"), "--out", str(tmp_path / "run"))
    assert res.returncode != 0 and len(error_lines(res)) == 1 and "not found" in res.stderr
    assert not (tmp_path / "run").exists()


def test_validate(bipedga_exe, repo):
    res = run_cli(bipedga_exe, "validate", str(repo / "experiments" / "smoke.yaml"))
    assert res.returncode == 0, res.stderr
    assert "genome length 60" in res.stdout and "population: 8" in res.stdout


# -- version and help ---------------------------------------------------------------


def test_version(bipedga_exe):
    res = run_cli(bipedga_exe, "--version")
    assert res.returncode == 0 and res.stdout.strip() == f"bipedga {bipedga.__version__}"


def test_help_on_every_command(bipedga_exe):
    commands = sorted(typer.main.get_command(app).commands)
    assert {"evolve", "validate", "resume"} <= set(commands)
    res = run_cli(bipedga_exe, "--help")
    assert res.returncode == 0
    for name in commands:
        assert name in res.stdout
    for name in commands:
        res = run_cli(bipedga_exe, name, "--help")
        assert res.returncode == 0, f"{name} --help: {res.stderr}"
        assert "Usage" in res.stdout and name in res.stdout and "Traceback" not in res.stderr


def test_one_replicate_alone_is_that_replicate_of_the_whole_run(runs, smoke, bipedga_exe, repo, tmp_path):
    """--replicate 1 evolves replicate 1 bit for bit as the two-replicate run did, and nothing else."""
    alone = tmp_path / "alone"
    res = run_cli(bipedga_exe, "evolve", str(repo / "experiments" / "smoke.yaml"), "--out", str(alone), "--replicate", "1")
    assert res.returncode == 0, res.stdout + res.stderr
    assert not (alone / "replicate-00").exists()
    whole = store.read_evolution(runs[1] / "replicate-01" / "evolution.h5")
    one = store.read_evolution(alone / "replicate-01" / "evolution.h5")
    assert np.array_equal(whole.genomes, one.genomes) and np.array_equal(whole.fitness, one.fitness)
    assert store.read_champion(alone / "best.h5").fitness == store.read_champion(runs[1] / "replicate-01" / "best.h5").fitness


def test_a_replicate_outside_the_spec_is_refused_in_one_line(bipedga_exe, repo, tmp_path):
    res = run_cli(bipedga_exe, "evolve", str(repo / "experiments" / "smoke.yaml"), "--out", str(tmp_path / "r"), "--replicate", "2")
    assert res.returncode == 1 and not (tmp_path / "r").exists()
    assert error_lines(res) == ["error: --replicate 2: the spec has replicates 0-1 (run.replicates 2)"]


def test_status_says_how_far_each_replicate_has_got_and_what_to_run_next(runs, bipedga_exe, tmp_path):
    res = run_cli(bipedga_exe, "status", str(runs[1]))
    assert res.returncode == 0, res.stderr
    assert res.stdout.count("complete") >= 2 and "6 of 6 generations (100 %); 2 of 2 replicates complete" in res.stdout
    assert "continue with" not in res.stdout
    run = tmp_path / "run"
    shutil.copytree(runs[1], run)
    shutil.rmtree(run / "replicate-01")
    evo = run / "replicate-00" / "evolution.h5"
    with h5py.File(evo, "r+") as f:  # as a killed evolve leaves it: "running", with no process holding its lock
        f.attrs["status"] = "running"
    before = snapshot(run)
    res = run_cli(bipedga_exe, "status", str(run))
    assert res.returncode == 0, res.stderr
    assert "stopped" in res.stdout and "not started" in res.stdout and "0 / 3" in res.stdout
    assert "3 of 6 generations (50 %); 0 of 2 replicates complete" in res.stdout
    assert f"continue with: bipedga resume {run}" in res.stdout.replace("\n", "")
    fd = store._lock_directory(evo)  # the lock a running evolve holds: now it is "running", and nothing to run
    try:
        res = run_cli(bipedga_exe, "status", str(run))
    finally:
        os.close(fd)
    assert "running" in res.stdout and "an evolve is writing this run now" in res.stdout and "continue with" not in res.stdout
    assert snapshot(run) == before  # status only reads


def test_status_of_a_folder_of_runs_shows_each_and_continues_only_the_unfinished(runs, bipedga_exe, tmp_path):
    folder = tmp_path / "runs"
    shutil.copytree(runs[1], folder / "done")
    shutil.copytree(runs[1], folder / "half")
    shutil.rmtree(folder / "half" / "replicate-01")
    (folder / "notes").mkdir()  # no run: not shown
    res = run_cli(bipedga_exe, "status", str(folder))
    assert res.returncode == 0, res.stderr
    words = " ".join(res.stdout.split())  # Rich wraps a long title or line at 80 columns
    assert "2 runs" in words and "9 of 12 generations (75 %); 3 of 4 replicates complete" in words
    assert re.search(r"│ done\s*│\s*1 │ complete\s*│", res.stdout) and re.search(r"│ half\s*│\s*1 │ not started\s*│", res.stdout)
    out = res.stdout.replace("\n", "")
    assert f"continue with: bipedga resume {folder / 'half'}" in out and "resume " + str(folder / "done") not in out


def test_status_of_a_directory_that_is_no_run_fails_in_one_line(bipedga_exe, tmp_path):
    res = run_cli(bipedga_exe, "status", str(tmp_path))
    assert res.returncode == 1
    assert error_lines(res) == [f"error: {tmp_path}: not a run directory (no spec.yaml, as `bipedga evolve` writes), "
                                "and no run or sweep directory in it"]
    res = run_cli(bipedga_exe, "status", str(tmp_path / "missing"))
    assert res.returncode == 1
    assert error_lines(res) == [f"error: {tmp_path / 'missing'}: not a run directory (no spec.yaml, as `bipedga evolve` writes)"]
