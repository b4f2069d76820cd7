"""Trustworthy runs, with real processes and real files: SIGKILL and resume, Ctrl-C, dying workers,
recycled workers, a Dask cluster, and bad input of every kind (one line, non-zero exit, nothing damaged).

Every run here is the installed `bipedga` command in a subprocess; "identical" means every
dataset of every HDF5 file is bit for bit the same as in one uninterrupted run.
"""

from __future__ import annotations

import hashlib
import os
import re
import resource
import shutil
import signal
import subprocess
import threading
import time
from collections.abc import Callable
from pathlib import Path

import h5py
import numpy as np
import psutil
import pytest

from bipedga import episode, store
from bipedga.episode import STOP_REASONS
from bipedga.evolve import evaluate_population
from bipedga.executor import LocalExecutor, make_executor, run_together
from bipedga.handmade import standing
from bipedga.spec import parse_spec

TIMEOUT = 180

#: Small enough for seconds per run, long enough (16 generations) to be caught partway.
SPEC = """\
name: reliability
controller: decoupled
episode:
  steps: 200
ga:
  population: 8
  generations: 8
run:
  seed: 11
  replicates: 2
  workers: 1
  chunk_size: 2
"""


# -- helpers ------------------------------------------------------------------------


def _env() -> dict[str, str]:
    return dict(os.environ, COLUMNS="200", NO_COLOR="1")


def run_cli(exe: Path, *args: str, preexec_fn: Callable[[], None] | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([str(exe), *map(str, args)], check=False, capture_output=True, text=True, timeout=TIMEOUT,
                          env=_env(), preexec_fn=preexec_fn)


def start_cli(exe: Path, *args: str, sigint: bool = False, background: bool = False) -> subprocess.Popen:
    """`bipedga ...` in its own process group (so a signal to the group reaches it and its workers only).

    With `sigint`, SIGINT is restored to its default first: a shell that starts jobs in the
    background makes them ignore SIGINT, and an ignored signal stays ignored across exec.
    With `background`, SIGINT is ignored, as in such a job.
    """
    def child() -> None:
        os.setpgrp()
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))  # the segfaulted worker leaves no core file
        if sigint:
            signal.signal(signal.SIGINT, signal.SIG_DFL)
        if background:
            signal.signal(signal.SIGINT, signal.SIG_IGN)

    return subprocess.Popen([str(exe), *map(str, args)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=_env(), preexec_fn=child)  # noqa: PLW1509 (the test process starts no threads of its own)


def finish(proc: subprocess.Popen) -> subprocess.CompletedProcess:
    try:
        out, err = proc.communicate(timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        proc.send_signal(signal.SIGUSR1)  # the CLI prints every thread's stack (faulthandler)
        time.sleep(1)
        os.killpg(proc.pid, signal.SIGKILL)
        out, err = proc.communicate()
        pytest.fail(f"bipedga did not finish in {TIMEOUT} s; its threads then:\n{err}\nits output:\n{out}")
    return subprocess.CompletedProcess(proc.args, proc.returncode, out, err)


def error_lines(stderr: str) -> list[str]:
    """Non-blank stderr lines, less the banner pybullet's C module prints when a process imports it."""
    return [line for line in stderr.splitlines() if line.strip() and not line.startswith("pybullet build time:")]


def fails(res: subprocess.CompletedProcess, *words: object, code: int = 1) -> str:
    """Assert the command exited with `code` after printing one line, 'error: ...', holding every word, and no traceback."""
    lines = error_lines(res.stderr)
    assert res.returncode == code, (res.returncode, res.stderr)
    assert "Traceback" not in res.stderr and len(lines) == 1 and lines[0].startswith("error: "), res.stderr
    for w in words:
        assert str(w) in lines[0], (w, lines[0])
    return lines[0]


def generations_complete(path: Path) -> int:
    """Generations a running evolve has finished; 0 while the file is absent or mid-write (then retry)."""
    try:
        with h5py.File(path, "r", locking=False) as f:
            return int(f.attrs["generations_complete"])
    except (OSError, KeyError, RuntimeError):
        return 0


def wait_until(proc: subprocess.Popen, done: Callable[[], bool], what: str, timeout: float = 120) -> None:
    t0 = time.monotonic()
    while not done():
        if proc.poll() is not None:
            pytest.fail(f"bipedga exited (code {proc.returncode}) before {what}: {proc.stderr.read()}")
        if time.monotonic() - t0 > timeout:
            proc.kill()
            pytest.fail(f"timed out waiting for {what}")
        time.sleep(0.02)


def workers_of(main: int) -> list[psutil.Process]:
    """The pool's worker processes (not multiprocessing's resource tracker)."""
    try:
        children = psutil.Process(main).children()
    except psutil.NoSuchProcess:
        return []
    out = []
    for c in children:
        try:
            if "spawn_main" in " ".join(c.cmdline()):
                out.append(c)
        except psutil.Error:
            pass
    return out


def _datasets(f: h5py.File) -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    f.visititems(lambda name, obj: out.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset) else None)
    return out


def _attrs(f: h5py.File) -> dict:
    # The stored spec text records where evaluations ran (workers, executor), which may differ.
    return {k: v for k, v in f.attrs.items() if k != "spec"}


def assert_identical_runs(a: Path, b: Path) -> None:
    """Every HDF5 file of run a exists in run b with bit-identical datasets and equal attributes."""
    files = sorted(p.relative_to(a) for p in a.rglob("*.h5"))
    assert [p.relative_to(b) for p in sorted(b.rglob("*.h5"))] == files
    assert Path("best.h5") in files and Path("replicate-01/evolution.h5") in files
    for rel in files:
        with h5py.File(a / rel, "r") as fa, h5py.File(b / rel, "r") as fb:
            da, db = _datasets(fa), _datasets(fb)
            assert da.keys() == db.keys(), rel
            for name in da:
                assert da[name].dtype == db[name].dtype and np.array_equal(da[name], db[name]), f"{rel}:{name}"
            aa, ab = _attrs(fa), _attrs(fb)
            assert aa.keys() == ab.keys(), rel
            for k in aa:
                assert np.array_equal(aa[k], ab[k]), f"{rel} attribute {k}: {aa[k]!r} != {ab[k]!r}"
    for rel in (Path("replicate-00/evolution.h5"), Path("replicate-01/evolution.h5")):
        with h5py.File(b / rel, "r") as f:
            assert f.attrs["status"] == "complete"
            for name in ("generations/fitness", "generations/genomes", "champions/genome"):
                assert name in f, name
    with h5py.File(b / "best.h5", "r") as f:
        assert "genome" in f and "fitness" in f.attrs


def snapshot(root: Path) -> dict[str, tuple[str, int]]:
    return {str(p.relative_to(root)): (hashlib.sha256(p.read_bytes()).hexdigest(), p.stat().st_mtime_ns)
            for p in sorted(root.rglob("*")) if p.is_file()}


# -- fixtures -----------------------------------------------------------------------


@pytest.fixture(scope="module")
def spec_file(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("spec") / "reliability.yaml"
    path.write_text(SPEC)
    return path


@pytest.fixture(scope="module")
def reference(tmp_path_factory, bipedga_exe, spec_file) -> Path:
    """The uninterrupted run every other run must equal."""
    run_dir = tmp_path_factory.mktemp("reference") / "run"
    res = run_cli(bipedga_exe, "evolve", spec_file, "--out", run_dir)
    assert res.returncode == 0, res.stderr
    return run_dir


@pytest.fixture(scope="module")
def unreachable_scheduler(tmp_path_factory, bipedga_exe, spec_file):
    """A run pointed at a Dask scheduler nobody listens on, started early: it spends its
    10 s connection timeout asleep while the other tests run, and is checked last."""
    sock_port = 9  # the discard port: nothing listens on loopback
    out = tmp_path_factory.mktemp("dask-unreachable") / "run"
    proc = start_cli(bipedga_exe, "evolve", spec_file, "--out", out, "--scheduler", f"tcp://127.0.0.1:{sock_port}")
    return proc, out, f"tcp://127.0.0.1:{sock_port}"


# -- resume after SIGKILL -----------------------------------------------------------


def test_sigkill_at_any_moment_then_resume_gives_the_uninterrupted_run(tmp_path, bipedga_exe, spec_file, reference,
                                                                       unreachable_scheduler):
    run_dir = tmp_path / "run"
    rep0, rep1 = run_dir / "replicate-00" / "evolution.h5", run_dir / "replicate-01" / "evolution.h5"

    # Killed after 3 generations of replicate 0 (both replicates evolve at once, executor.replicates_at_once);
    # the workers must not outlive their main process.
    proc = start_cli(bipedga_exe, "evolve", spec_file, "--out", run_dir)
    wait_until(proc, lambda: generations_complete(rep0) >= 3, "3 generations of replicate 0")
    assert store.read_evolution(rep0).generations >= 3  # readable while the run holds it open
    workers = workers_of(proc.pid)
    proc.send_signal(signal.SIGKILL)
    assert finish(proc).returncode == -signal.SIGKILL
    _, alive = psutil.wait_procs(workers, timeout=15)
    assert not alive, f"workers outlived the killed main process: {alive}"
    assert 3 <= store.read_evolution(rep0).generations < 8

    # Resumed with `bipedga resume`, killed again once replicate 1 has gone 2 generations further.
    before = generations_complete(rep1)
    proc = start_cli(bipedga_exe, "resume", run_dir)
    wait_until(proc, lambda: generations_complete(rep1) >= before + 2, "2 more generations of replicate 1")
    proc.send_signal(signal.SIGKILL)
    assert finish(proc).returncode == -signal.SIGKILL
    assert before + 2 <= store.read_evolution(rep1).generations

    # Resumed with `evolve SPEC --resume`, on two workers this time: where evaluations run may change.
    res = run_cli(bipedga_exe, "evolve", spec_file, "--out", run_dir, "--resume", "--workers", "2")
    assert res.returncode == 0, res.stderr
    assert_identical_runs(reference, run_dir)


def test_a_finished_run_extended_to_more_generations_equals_the_longer_run(tmp_path, bipedga_exe, spec_file, reference):
    """resume --generations N continues a finished run; generation g depends only on g-1 and (seed, r, g)."""
    short = tmp_path / "spec5.yaml"
    short.write_text(SPEC.replace("generations: 8", "generations: 5"))
    run_dir = tmp_path / "run"
    assert run_cli(bipedga_exe, "evolve", short, "--out", run_dir).returncode == 0
    assert generations_complete(run_dir / "replicate-01" / "evolution.h5") == 5
    fails(run_cli(bipedga_exe, "resume", run_dir, "--generations", "4"), "extended", "not shortened")
    res = run_cli(bipedga_exe, "resume", run_dir, "--generations", "8")
    assert res.returncode == 0, res.stderr
    assert_identical_runs(reference, run_dir)
    assert "generations: 8" in (run_dir / "spec.yaml").read_text()


def test_replicates_added_to_a_finished_run_equal_the_larger_run(tmp_path, bipedga_exe, spec_file, reference):
    """resume --replicates N adds replicates; replicate r depends only on (seed, r)."""
    one = tmp_path / "spec1.yaml"
    one.write_text(SPEC.replace("replicates: 2", "replicates: 1"))
    run_dir = tmp_path / "run"
    assert run_cli(bipedga_exe, "evolve", one, "--out", run_dir).returncode == 0
    assert not (run_dir / "replicate-01").exists()
    res = run_cli(bipedga_exe, "resume", run_dir, "--replicates", "2")
    assert res.returncode == 0, res.stderr
    assert_identical_runs(reference, run_dir)
    fails(run_cli(bipedga_exe, "resume", run_dir, "--replicates", "1"), "not dropped")


def test_resume_refuses_a_changed_spec_and_names_the_setting(tmp_path, bipedga_exe, spec_file, reference):
    run_dir = tmp_path / "run"
    shutil.copytree(reference, run_dir)
    with h5py.File(run_dir / "replicate-01" / "evolution.h5", "a") as f:  # make replicate 1 unfinished
        f.attrs["status"] = "interrupted"
    before = snapshot(run_dir)
    changed = tmp_path / "changed.yaml"
    changed.write_text(SPEC.replace("ga:\n", "ga:\n  mutations_per_genome: 5.0\n"))
    res = run_cli(bipedga_exe, "evolve", changed, "--out", run_dir, "--resume")
    fails(res, run_dir, "ga.mutations_per_genome was 7.0, now 5.0")
    res = run_cli(bipedga_exe, "evolve", spec_file, "--out", run_dir, "--resume", "--seed", "12")
    fails(res, "run.seed was 11, now 12")
    assert snapshot(run_dir) == before


# -- Ctrl-C ---------------------------------------------------------------------------


def test_ctrl_c_stops_cleanly_and_the_run_resumes(tmp_path, bipedga_exe, spec_file, reference):
    run_dir = tmp_path / "run"
    rep0 = run_dir / "replicate-00" / "evolution.h5"
    proc = start_cli(bipedga_exe, "evolve", spec_file, "--out", run_dir, "--workers", "2", sigint=True)
    wait_until(proc, lambda: generations_complete(rep0) >= 2, "2 generations")
    os.killpg(proc.pid, signal.SIGINT)  # what a terminal's Ctrl-C does: the whole foreground group
    res = finish(proc)
    fails(res, "interrupted", f"bipedga resume {run_dir}", code=130)
    assert "KeyboardInterrupt" not in res.stderr
    evo = store.read_evolution(rep0)  # the file is valid
    assert evo.attrs["status"] == "interrupted" and evo.generations >= 2
    res = run_cli(bipedga_exe, "resume", run_dir)
    assert res.returncode == 0, res.stderr
    assert_identical_runs(reference, run_dir)


def test_sigterm_stops_a_background_run_cleanly_and_it_resumes(tmp_path, bipedga_exe):
    # Started as `bipedga evolve ... &` would be (SIGINT ignored, as start_cli leaves it), stopped
    # with `kill PID`: the run must end as after Ctrl-C, interrupted and resumable. Its own spec
    # runs 40 generations a replicate, so that the signal lands inside a run even on a fast machine.
    spec_file = tmp_path / "long.yaml"
    spec_file.write_text(SPEC.replace("generations: 8", "generations: 40"))
    reference = tmp_path / "reference"
    assert run_cli(bipedga_exe, "evolve", spec_file, "--out", reference).returncode == 0
    run_dir = tmp_path / "run"
    rep0 = run_dir / "replicate-00" / "evolution.h5"
    proc = start_cli(bipedga_exe, "evolve", spec_file, "--out", run_dir, "--workers", "2", background=True)
    wait_until(proc, lambda: generations_complete(rep0) >= 2, "2 generations")
    proc.send_signal(signal.SIGINT)  # ignored, as in a background job
    time.sleep(0.1)
    assert proc.poll() is None
    proc.send_signal(signal.SIGTERM)
    res = finish(proc)
    fails(res, "interrupted", f"bipedga resume {run_dir}", code=130)
    assert "KeyboardInterrupt" not in res.stderr and "leaked" not in res.stderr
    statuses = [store.read_evolution(p).attrs["status"] for p in sorted(run_dir.glob("replicate-*/evolution.h5"))]
    # Both replicates evolve at once (executor.replicates_at_once): each is closed as interrupted, none is left "running".
    assert statuses == ["interrupted", "interrupted"], statuses
    res = run_cli(bipedga_exe, "resume", run_dir)
    assert res.returncode == 0, res.stderr
    assert_identical_runs(reference, run_dir)


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_ctrl_c_or_sigterm_during_a_write_is_held_back_until_the_write_is_whole(signum):
    previous = signal.signal(signum, signal.default_int_handler)  # as in a terminal, or as the CLI sets SIGTERM
    done = []
    try:
        with pytest.raises(KeyboardInterrupt), store._uninterrupted():
            signal.raise_signal(signum)
            done.append("the whole generation")
        assert signal.getsignal(signum) is signal.default_int_handler
    finally:
        signal.signal(signum, previous)
    assert done == ["the whole generation"]


# -- worker faults ----------------------------------------------------------------------


def test_killed_and_crashed_workers_are_replaced_with_identical_results(tmp_path, bipedga_exe, spec_file, reference):
    run_dir = tmp_path / "run"
    rep0, rep1 = run_dir / "replicate-00" / "evolution.h5", run_dir / "replicate-01" / "evolution.h5"
    proc = start_cli(bipedga_exe, "evolve", spec_file, "--out", run_dir, "--workers", "2")
    victims, found = [], []

    def ready(path: Path, n: int) -> bool:
        """n generations in `path`, and the workers alive now (a pool being rebuilt has none for a moment)."""
        found[:] = [w for w in workers_of(proc.pid) if w.pid not in {v.pid for v in victims}]
        return generations_complete(path) >= n and bool(found)

    # Killed, then a segfault, each once the replicate has gone on since the last fault: both replicates
    # evolve at once (executor.replicates_at_once), so replicate 1 is under way before replicate 0 ends.
    for path, more, sig in ((rep0, 2, signal.SIGKILL), (rep1, 1, signal.SIGSEGV)):
        n = generations_complete(path) + more
        wait_until(proc, lambda p=path, n=n: ready(p, n), f"{n} generations")
        victim = found[0]
        victim.send_signal(sig)
        victims.append(victim)
    assert proc.poll() is None, "the run ended before its workers were killed"
    res = finish(proc)
    assert res.returncode == 0, res.stderr
    assert all(not v.is_running() for v in victims)
    assert_identical_runs(reference, run_dir)


def assert_one_failed_the_rest_stopped(written: list) -> None:
    """Replicates evolve at once, so which one meets the full disk first is a race: that one ends
    "failed", and the run stops the others, which end "interrupted" (or "complete" if they were done)."""
    statuses = [e.attrs["status"] for e in written]
    assert "failed" in statuses, statuses
    assert set(statuses) <= {"failed", "interrupted", "complete"}, statuses


def test_a_worker_that_keeps_dying_ends_the_run_with_its_generations_intact(tmp_path, bipedga_exe, spec_file, reference):
    run_dir = tmp_path / "run"
    rep0 = run_dir / "replicate-00" / "evolution.h5"
    proc = start_cli(bipedga_exe, "evolve", spec_file, "--out", run_dir)
    wait_until(proc, lambda: generations_complete(rep0) >= 2, "2 generations")
    while proc.poll() is None:  # every worker the pool starts is killed at once
        for w in workers_of(proc.pid):
            try:
                w.kill()
            except psutil.NoSuchProcess:
                pass
        time.sleep(0.01)
    fails(finish(proc), "worker processes died 4 times in a row", "finished generations are saved")
    # Both replicates evolve at once: the one waiting on the pool when it gives up ends "failed", one
    # between hand-offs is stopped at its next ("interrupted"); which is which is a race.
    assert_one_failed_the_rest_stopped([store.read_evolution(p) for p in sorted(run_dir.glob("replicate-*/evolution.h5"))])
    assert store.read_evolution(rep0).generations >= 2
    res = run_cli(bipedga_exe, "resume", run_dir)
    assert res.returncode == 0, res.stderr
    assert_identical_runs(reference, run_dir)


def test_a_genome_that_blows_up_scores_zero_as_unstable_in_a_worker(make_spec):
    from test_episode import LAUNCH, ZERO_G_VIOLENT  # the runaway found for test_episode's in-process check

    spec = make_spec(**ZERO_G_VIOLENT, run={"chunk_size": 1})
    genomes = np.array([LAUNCH, standing()])  # standing: completes in this world (all zeros blows up too)
    ex = LocalExecutor(1)
    try:
        res = evaluate_population(spec, genomes, ex)
    finally:
        ex.close()
    assert res[0, 0] == 0.0 and STOP_REASONS[int(res[0, 2])] == "unstable"
    assert STOP_REASONS[int(res[1, 2])] != "unstable"  # the other genome of the batch is unaffected
    assert np.array_equal(res, episode.evaluate_chunk(spec, genomes))


def _pid(_: int) -> int:
    return os.getpid()


def test_workers_are_recycled_after_their_share_of_tasks():
    ex = LocalExecutor(1, recycle_tasks=2)
    try:
        pids = [ex.map(_pid, [(0,), (1,)]) for _ in range(3)]
    finally:
        ex.close()
    assert all(len(set(p)) == 1 for p in pids) and len({p[0] for p in pids}) == 3 and ex.recycled == 2
    run = parse_spec({"run": {"workers": 2, "chunk_size": 10, "recycle_after": 95}}).run
    assert make_executor(run).recycle_tasks == 10  # evaluations per worker, in tasks of chunk_size


def test_one_worker_two_recycled_workers_and_dask_give_identical_runs(tmp_path, bipedga_exe, spec_file, reference):
    from dask.distributed import LocalCluster

    # Two workers, each replaced after 8 evaluations (4 tasks): new worker processes keep appearing.
    recycled = tmp_path / "recycled.yaml"
    recycled.write_text(SPEC.replace("  workers: 1\n", "  workers: 2\n  recycle_after: 8\n"))
    proc = start_cli(bipedga_exe, "evolve", recycled, "--out", tmp_path / "recycled")
    seen: set[int] = set()
    while proc.poll() is None:
        seen.update(w.pid for w in workers_of(proc.pid))
        time.sleep(0.02)
    res = finish(proc)
    assert res.returncode == 0, res.stderr
    assert len(seen) > 2, f"workers were not recycled: {seen}"
    assert_identical_runs(reference, tmp_path / "recycled")

    # An existing Dask cluster on loopback, as `dask scheduler` / `dask worker` would make on several machines;
    # one of its workers is killed partway (its nanny starts another, the scheduler reruns the lost tasks).
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None) as cluster:
        proc = start_cli(bipedga_exe, "evolve", spec_file, "--out", tmp_path / "dask", "--scheduler", cluster.scheduler_address)
        wait_until(proc, lambda: generations_complete(tmp_path / "dask" / "replicate-00" / "evolution.h5") >= 2, "2 generations")
        workers_of(os.getpid())[0].kill()
        res = finish(proc)
        assert res.returncode == 0, res.stderr
    assert f"Dask cluster at {cluster.scheduler_address}" in res.stdout
    assert_identical_runs(reference, tmp_path / "dask")

    # --executor dask without an address: bipedga starts its own local cluster.
    res = run_cli(bipedga_exe, "evolve", spec_file, "--out", tmp_path / "dask-local", "--executor", "dask", "--workers", "2")
    assert res.returncode == 0, res.stderr
    assert "local Dask cluster of 2 workers" in res.stdout
    assert_identical_runs(reference, tmp_path / "dask-local")


# -- bad input: specs -------------------------------------------------------------------


@pytest.mark.parametrize("content, words", [
    (None, ["spec file not found"]),
    (b"", ["spec file is empty"]),
    (b"  \n\n", ["spec file is empty"]),
    (bytes(range(256)) * 8, ["not a text file"]),
    (b"name: x\nga: {population: 8\n", ["not valid YAML", "line"]),
    (b"- a\n- b\n", ["must be a YAML mapping"]),
    (b"name: x\nga:\n  population: many\n", ["ga.population", "integer", "'many'"]),
    (b"name: x\nrun:\n  workers: [1, 2]\n", ["run.workers"]),
    (b"name: x\nepisode: 200\n", ["episode"]),
])
def test_bad_spec_file(tmp_path, bipedga_exe, content, words):
    spec = tmp_path / "bad.yaml"
    if content is not None:
        spec.write_bytes(content)
    out = tmp_path / "run"
    res = run_cli(bipedga_exe, "evolve", spec, "--out", out)
    fails(res, spec, *words)
    assert not out.exists()


def test_spec_given_as_a_directory(tmp_path, bipedga_exe):
    res = run_cli(bipedga_exe, "evolve", tmp_path, "--out", tmp_path / "run")
    fails(res, tmp_path, "directory")


# -- bad input: HDF5 files --------------------------------------------------------------


def _damage(path: Path, how: str) -> None:
    if how == "missing":
        path.unlink()
    elif how == "truncated":
        data = path.read_bytes()
        path.write_bytes(data[: len(data) // 2])
    elif how == "empty":
        path.write_bytes(b"")
    elif how == "not bipedga":
        path.unlink()
        with h5py.File(path, "w") as f:
            f["genome"] = np.zeros(60)
    elif how == "newer format":
        with h5py.File(path, "a") as f:
            f.attrs["format_version"] = store.FORMAT_VERSION + 1


HDF5_DAMAGE = {"missing": "no such file", "truncated": "truncated or damaged", "empty": "not a readable HDF5 file",
               "not bipedga": "not written by bipedga", "newer format": f"file format {store.FORMAT_VERSION + 1}"}


@pytest.mark.parametrize("how", list(HDF5_DAMAGE))
def test_bad_champion_file(tmp_path, bipedga_exe, reference, how):
    path = tmp_path / "best.h5"
    shutil.copyfile(reference / "best.h5", path)
    _damage(path, how)
    res = run_cli(bipedga_exe, "replay", path)
    fails(res, path, HDF5_DAMAGE[how])


@pytest.mark.parametrize("how", [h for h in HDF5_DAMAGE if h != "missing"])  # a missing one is a replicate not begun
def test_bad_evolution_file_on_resume(tmp_path, bipedga_exe, reference, how):
    run_dir = tmp_path / "run"
    shutil.copytree(reference, run_dir)
    path = run_dir / "replicate-01" / "evolution.h5"
    _damage(path, how)
    before = snapshot(run_dir)
    res = run_cli(bipedga_exe, "resume", run_dir)
    fails(res, path, HDF5_DAMAGE[how])
    assert snapshot(run_dir) == before


def test_evolution_file_marked_with_more_generations_than_it_holds(tmp_path, bipedga_exe, reference):
    run_dir = tmp_path / "run"
    shutil.copytree(reference, run_dir)
    path = run_dir / "replicate-00" / "evolution.h5"
    with h5py.File(path, "a") as f:
        f.attrs["status"] = "interrupted"
        f.attrs.modify("generations_complete", 20)
    res = run_cli(bipedga_exe, "resume", run_dir)
    fails(res, path, "damaged")


# -- bad input: run directories -----------------------------------------------------------


def test_existing_run_directory_is_left_alone(tmp_path, bipedga_exe, spec_file, reference):
    before = snapshot(reference)
    res = run_cli(bipedga_exe, "evolve", spec_file, "--out", reference)
    fails(res, reference, "run directory exists", "--overwrite", "--resume")
    assert snapshot(reference) == before


def test_a_running_run_is_neither_resumed_nor_overwritten(tmp_path, bipedga_exe):
    # Long enough to be still on replicate 0 while the two refusals are tried; killed at the end.
    spec_file = tmp_path / "long.yaml"
    spec_file.write_text(SPEC.replace("generations: 8", "generations: 5000"))
    run_dir = tmp_path / "run"
    rep0 = run_dir / "replicate-00" / "evolution.h5"
    proc = start_cli(bipedga_exe, "evolve", spec_file, "--out", run_dir)
    try:
        wait_until(proc, lambda: generations_complete(rep0) >= 1, "a generation")
        for args in (["resume", run_dir], ["evolve", spec_file, "--out", run_dir, "--overwrite"]):
            fails(run_cli(bipedga_exe, *args), rep0, "in use by another process")
        assert proc.poll() is None and rep0.exists()
    finally:
        proc.kill()
        finish(proc)


def test_overwrite_deletes_only_run_directories(tmp_path, bipedga_exe, spec_file):
    folder = tmp_path / "photos"
    folder.mkdir()
    (folder / "holiday.jpg").write_bytes(b"\xff\xd8 not really")
    res = run_cli(bipedga_exe, "evolve", spec_file, "--out", folder, "--overwrite")
    fails(res, folder, "not a bipedga run directory")
    assert (folder / "holiday.jpg").exists()


def test_resume_without_a_run(tmp_path, bipedga_exe, spec_file):
    res = run_cli(bipedga_exe, "resume", tmp_path / "nothing")
    fails(res, tmp_path / "nothing", "no run to resume")
    res = run_cli(bipedga_exe, "evolve", spec_file, "--out", tmp_path / "nothing", "--resume", "--overwrite")
    fails(res, "choose one")


@pytest.mark.parametrize("where", ["under a file", "a file", "in /proc"])
def test_unwritable_output_folder(tmp_path, bipedga_exe, spec_file, where):
    # Tests run as root, for whom permissions block nothing: these paths cannot be written by anyone.
    blocker = tmp_path / "a-file"
    blocker.write_text("a regular file")
    out = {"under a file": blocker / "run", "a file": blocker, "in /proc": Path("/proc/bipedga-run")}[where]
    res = run_cli(bipedga_exe, "evolve", spec_file, "--out", out)
    fails(res, out)
    assert blocker.read_text() == "a regular file"


# -- bad input: a full disk -----------------------------------------------------------------


@pytest.fixture()
def small_disk(tmp_path):
    """A 400 KiB tmpfs (root can mount here), unmounted afterwards."""
    mnt = tmp_path / "disk"
    mnt.mkdir()
    res = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=400k", "tmpfs", str(mnt)], check=False, capture_output=True,
                         text=True)
    if res.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here ({res.stderr.strip()}); the file-size-limit test covers the same path")
    yield mnt
    subprocess.run(["umount", "-l", str(mnt)], check=False)


def test_full_disk_fails_in_one_line_and_the_run_resumes_when_there_is_room(small_disk, bipedga_exe, spec_file, reference):
    run_dir = small_disk / "run"
    res = run_cli(bipedga_exe, "evolve", spec_file, "--out", run_dir)
    line = fails(res, "No space left on device", run_dir)
    assert re.search(r"\.h5: cannot write", line), line  # names the file it could not write
    written = [store.read_evolution(p) for p in sorted(run_dir.glob("replicate-*/evolution.h5"))]
    assert_one_failed_the_rest_stopped(written)
    assert sum(e.generations for e in written) >= 1
    subprocess.run(["mount", "-o", "remount,size=20m", str(small_disk)], check=True)
    res = run_cli(bipedga_exe, "resume", run_dir)
    assert res.returncode == 0, res.stderr
    assert_identical_runs(reference, run_dir)


def test_file_size_limit_fails_in_one_line_and_the_run_resumes(tmp_path, bipedga_exe, spec_file, reference):
    # RLIMIT_FSIZE (ulimit -f) makes writes past 150 KiB fail with EFBIG, like a full disk for one file
    # (the run's evolution files grow to about 200 KB).
    run_dir = tmp_path / "run"

    def limit() -> None:
        resource.setrlimit(resource.RLIMIT_FSIZE, (150 * 1024, 150 * 1024))

    res = run_cli(bipedga_exe, "evolve", spec_file, "--out", run_dir, preexec_fn=limit)
    line = fails(res, "File too large", run_dir)
    assert re.search(r"\.h5: cannot write", line), line
    written = [store.read_evolution(p) for p in sorted(run_dir.glob("replicate-*/evolution.h5"))]
    assert_one_failed_the_rest_stopped(written)
    res = run_cli(bipedga_exe, "resume", run_dir)
    assert res.returncode == 0, res.stderr
    assert_identical_runs(reference, run_dir)


def test_the_local_dask_cluster_runs_with_its_own_monitoring_slowed():
    """bipedga's local cluster starts with executor.QUIET_LOCAL_CLUSTER (idle, Dask's default monitoring
    took 0.27 of a core here): its workers hold those settings and run no statistical profiler."""
    import dask

    from bipedga.executor import QUIET_LOCAL_CLUSTER, DaskExecutor

    ex = DaskExecutor(None, 1)
    try:
        settings = ex._client.run(lambda: {k: dask.config.get(k) for k in QUIET_LOCAL_CLUSTER})
        profiled = ex._client.run(lambda dask_worker: "profile" in dask_worker.periodic_callbacks)
    finally:
        ex.close()
    assert list(settings.values()) == [QUIET_LOCAL_CLUSTER] and list(profiled.values()) == [False]


# -- bad input: Dask ----------------------------------------------------------------------------


def test_malformed_dask_address(tmp_path, bipedga_exe, spec_file):
    res = run_cli(bipedga_exe, "evolve", spec_file, "--out", tmp_path / "run", "--scheduler", "no-port-here")
    fails(res, "cannot reach the Dask scheduler at no-port-here")
    assert not (tmp_path / "run").exists()


def test_unreachable_dask_scheduler(unreachable_scheduler):
    proc, out, address = unreachable_scheduler
    fails(finish(proc), f"cannot reach the Dask scheduler at {address}")
    assert not out.exists()



def test_jobs_run_together_raise_the_first_failure_in_job_order_not_the_first_to_happen():
    """Two replicates in use by another process both fail: the error names replicate 0's, whichever thread
    failed first, and every job has stopped when it is raised."""
    second_failed, stopped = threading.Event(), []

    def first(shared):
        second_failed.wait(10)
        time.sleep(1.5)  # well after the second's failure has been seen (waits poll every 0.5 s)
        stopped.append(0)
        raise ValueError("replicate 0")

    def second(shared):
        second_failed.set()
        stopped.append(1)
        raise ValueError("replicate 1")

    executor = LocalExecutor(1)  # no job hands it work, so no worker process starts
    try:
        with pytest.raises(ValueError, match="replicate 0"):
            run_together([first, second], executor, threads=2)
    finally:
        executor.close()
    assert sorted(stopped) == [0, 1]


def test_a_job_stopped_by_another_failure_is_not_the_failure_raised():
    """Replicate 1 hits a full disk; replicate 0, stopped at its next hand-off, ends in KeyboardInterrupt: the
    disk is what is raised (else the run would say 'interrupted', exit 130)."""
    failed = threading.Event()

    def first(shared):
        failed.wait(10)
        while True:  # a replicate between two generations: its next hand-off raises once the run stops
            time.sleep(0.05)
            shared.submit(abs, [])  # an empty batch: no worker process starts

    def second(shared):
        failed.set()
        raise OSError("No space left on device")

    executor = LocalExecutor(1)
    try:
        with pytest.raises(OSError, match="No space left"):
            run_together([first, second], executor, threads=2)
    finally:
        executor.close()
