"""Reading run directories: each replicate's champion and evolution, the champion's evaluation trajectory, and
how far each replicate has got (`run_state`, for `bipedga status`).

A champion file kept in results/ holds the genome, the spec, the fitness and the stop, not the
trajectory: that is derived data, which `evaluation_trajectory` re-makes by re-running the stored
evaluation (checked bit for bit against the stored fitness) and keeps in a cache outside the
repository, so report, compare, plot and page pay for a re-run once per machine.
"""

from __future__ import annotations

import hashlib
import os
import time
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import numpy as np

from bipedga import _loop, store
from bipedga.analysis import GaitAnalysis, analyse
from bipedga.episode import STOP_REASONS
from bipedga.errors import BipedgaError
from bipedga.evolve import replicate_dir
from bipedga.replay import check_reproduces, load_champion, replay
from bipedga.spec import Spec, load_spec


def cache_dir() -> Path:
    """Where derived trajectories are kept: $BIPEDGA_CACHE, else $XDG_CACHE_HOME/bipedga, else ~/.cache/bipedga."""
    if os.environ.get("BIPEDGA_CACHE"):
        return Path(os.environ["BIPEDGA_CACHE"])
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "bipedga"


def _engine_fingerprint() -> bytes:
    # A cached trajectory is only as good as the code that made it: the compiled loop's bytes and
    # the package versions enter the key, so a rebuilt loop or another PyBullet re-runs the champion.
    try:
        versions = f"{version('bipedga')} {version('pybullet')}"
    except PackageNotFoundError:
        versions = "unknown"
    return versions.encode() + hashlib.sha256(Path(_loop.__file__).read_bytes()).digest()


_FINGERPRINT: bytes | None = None


def _cache_path(champ: store.Champion, spec: Spec) -> Path:
    global _FINGERPRINT
    if _FINGERPRINT is None:
        _FINGERPRINT = _engine_fingerprint()
    h = hashlib.sha256(_FINGERPRINT)
    for part in (champ.spec_text.encode(), np.asarray(champ.genome, dtype=float).tobytes(),
                 str(spec.episode.steps).encode(), repr(champ.fitness).encode()):
        h.update(hashlib.sha256(part).digest())
    return cache_dir() / "trajectories" / f"{h.hexdigest()[:32]}.h5"


def evaluation_trajectory(champ: store.Champion, spec: Spec) -> dict[str, np.ndarray]:
    """The trajectory of the champion's stored evaluation: from the cache, else re-run (and checked) and cached.

    A cache that cannot be read or written is only a cache: the re-run's result is returned all the same.
    """
    path = _cache_path(champ, spec)
    cached = store.read_cached_trajectory(path)
    if cached is not None:
        return cached
    traj = check_reproduces(champ, spec).trajectory
    store.write_cached_trajectory(path, traj)
    return traj


@dataclass
class ReplicateRun:
    """One replicate of a run directory: its evolution, its champion (best.h5) and the trajectory analysed."""

    replicate: int
    directory: Path
    spec: Spec  # the spec the trajectory ran under
    evolution: store.Evolution | None  # None in a directory of champion files only (as results/ ships runs)
    champion: store.Champion
    trajectory: dict[str, np.ndarray]
    distance: float  # fitness of that trajectory, ul
    steps: int
    stop_reason: str
    analysis: GaitAnalysis
    rerun: bool  # True: re-simulated for the requested steps; False: the trajectory stored in best.h5


def find_replicates(run_dir: Path, champions_only: bool = False) -> list[Path]:
    """The replicate-NN directories of a run that hold an evolution.h5, in order; BipedgaError if there are none.

    With `champions_only`, a directory none of whose replicates holds an evolution.h5 may instead hold
    only their champion files (replicate-NN/best.h5): the form in which finished runs are kept
    (results/), their evolution files being large and regenerable from the spec and seed.
    """
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise BipedgaError(f"{run_dir}: no such run directory")
    found = sorted(p for p in run_dir.glob("replicate-[0-9]*") if (p / "evolution.h5").is_file())
    if not found and champions_only:
        found = sorted(p for p in run_dir.glob("replicate-[0-9]*") if (p / "best.h5").is_file())
    if not found:
        also = " or replicate-NN/best.h5" if champions_only else ""
        raise BipedgaError(f"{run_dir}: no runs found (expected {run_dir}/replicate-NN/evolution.h5{also}, as `bipedga evolve` writes)")
    return found


def load_run(run_dir: Path, steps: int | None = None, progress=None, champions_only: bool = False) -> list[ReplicateRun]:
    """Every replicate of a run directory; with `steps`, each champion is replayed (and checked) for that many steps.

    `progress(replicate_dir)` is called before each replicate is loaded or replayed. With
    `champions_only`, a directory of champion files alone is accepted (`find_replicates`; each
    replicate's `evolution` is then None).
    """
    out = []
    for rep_dir in find_replicates(run_dir, champions_only):
        if progress is not None:
            progress(rep_dir)
        evolution = store.read_evolution(rep_dir / "evolution.h5") if (rep_dir / "evolution.h5").is_file() else None
        best = rep_dir / "best.h5"
        if not best.is_file():
            raise BipedgaError(f"{best}: missing (the replicate has no champion file yet)")
        if steps is not None:
            rep = replay(best, steps=steps)
            champ, spec, result = rep.champion, rep.spec, rep.result
            traj, distance, n, stop, analysis = result.trajectory, result.fitness, result.steps, result.stop_name, rep.analysis
        else:
            champ, spec = load_champion(best)
            traj = champ.trajectory or evaluation_trajectory(champ, spec)
            distance, n, stop = champ.fitness, champ.steps, STOP_REASONS[champ.stop_reason]
            analysis = analyse(traj, stop)
        replicate = int(evolution.attrs.get("replicate", len(out))) if evolution is not None else int(champ.replicate)
        out.append(ReplicateRun(replicate, rep_dir, spec, evolution, champ,
                                traj, distance, n, stop, analysis, steps is not None))
    return out


def best_replicate(runs: list[ReplicateRun]) -> ReplicateRun:
    """The replicate whose champion had the highest evaluated fitness (first on ties), as `evolve` picks it."""
    return max(runs, key=lambda r: r.champion.fitness)


@dataclass
class ReplicateState:
    """How far one replicate of a run directory has got, read from its evolution file alone (nothing is re-run)."""

    replicate: int
    status: str  # STATES
    generations: int  # complete generations
    planned: int  # the spec's ga.generations
    best_fitness: float | None  # the champion's evaluated fitness so far (ul)
    age: float | None  # seconds since the evolution file was last written


#: What `run_state` calls a replicate; "stopped" is a file left "running" by an evolve that no longer
#: holds its lock (killed, or its machine went down): like "interrupted", it resumes.
STATES = ("complete", "running", "stopped", "interrupted", "failed", "not started")


def run_state(run_dir: Path) -> tuple[Spec, list[ReplicateState]]:
    """The stored spec of a run directory and the state of each of its planned replicates.

    Safe beside a running evolve: an evolution file is renamed over whole at each generation, and
    its writer's lock is only tested (store.in_use), never taken.
    """
    run_dir = Path(run_dir)
    if not (run_dir / "spec.yaml").is_file():
        raise BipedgaError(f"{run_dir}: not a run directory (no spec.yaml, as `bipedga evolve` writes)")
    spec = load_spec(run_dir / "spec.yaml", origin="stored")
    states = []
    for r in range(spec.run.replicates):
        path = replicate_dir(run_dir, r) / "evolution.h5"
        if not path.is_file():
            states.append(ReplicateState(r, "not started", 0, spec.ga.generations, None, None))
            continue
        age = time.time() - path.stat().st_mtime
        ev = store.read_evolution(path)
        status = str(ev.attrs.get("status", "running"))
        if status == "running" and not store.in_use(path):
            status = "stopped"
        best = float(ev.champion_fitness[-1]) if ev.generations else None
        states.append(ReplicateState(r, status, ev.generations, spec.ga.generations, best, age))
    return spec, states
