"""Reading run directories: each replicate's champion and evolution, and the champion's evaluation trajectory.

A champion file kept in results/ holds the genome, the spec, the fitness and the stop, not the
trajectory: that is derived data, which `evaluation_trajectory` re-makes by re-running the stored
evaluation (checked bit for bit against the stored fitness) and keeps in a cache outside the
repository, so report, compare, plot and page pay for a re-run once per machine.
"""

from __future__ import annotations

import hashlib
import os
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import numpy as np

from bipedga import _loop, store
from bipedga.analysis import GaitAnalysis, analyse
from bipedga.episode import STOP_REASONS
from bipedga.errors import BipedgaError
from bipedga.replay import check_reproduces, load_champion, replay
from bipedga.spec import Spec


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
