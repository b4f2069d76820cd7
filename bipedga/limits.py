"""Up-front resource check: what a run will hold, estimated from its spec alone, against the machine's memory and disk.

`evolve` and `resume` call `check_resources` before anything is written, so a run too big for
the machine is refused in one line instead of dying in numpy or on a full disk halfway; a sweep
can call it for every point before running the first. The estimates are arithmetic on the
spec's counts (no simulation, no files read). Memory is counted as held (raw arrays); disk as
a lower bound of what the run certainly writes, so that no run that would fit is refused:
compressed data at a better compression than bipedga's files show, and (with
`record.champion_trajectories: changed` only the trajectories that are stored whatever happens
are counted: one per replicate's evolution file; later ones are checked before each write by
the store).
"""

from __future__ import annotations

import math
import os
import shutil
from dataclasses import dataclass
from pathlib import Path

from bipedga import controller as ctl
from bipedga.episode import TRAJECTORY_FIELDS
from bipedga.errors import BipedgaError
from bipedga.executor import replicates_at_once
from bipedga.spec import Spec

#: Bytes stored per genome and generation besides its genes: fitness (f8), steps (i4), stop reason (i1).
_PER_GENOME = 8 + 4 + 1
#: Bytes a gene takes on disk at least: genomes are gzip-compressed, and 2-decimal genes shrink about
#: 7x (results/: 1.1 B a gene), so the disk check counts 1, not 8, and refuses no run that would fit.
_GENE_BYTES_ON_DISK = 1
#: Fraction of a trajectory's raw size it takes on disk at least (results/: about 0.9; half is safe).
_TRAJECTORY_ON_DISK = 0.5
#: Copies of a generation's genomes the main process holds at once (current, offspring, the
#: genomes sent to workers, the known-genome table).
_GENOME_COPIES = 4
#: Copies of a champion's trajectory the main process holds at once (as recorded, compressed, the current best's).
_TRAJECTORY_COPIES = 3
#: Each local worker holds the trajectory it records and its pickled copy on the way back.
_WORKER_TRAJECTORY_COPIES = 2


def human(nbytes: float) -> str:
    """A size for people: '512 B', '3.4 MiB', '6.2 TiB'."""
    units = ("B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB")
    k = min(int(math.log(max(nbytes, 1), 1024)), len(units) - 1)
    return f"{nbytes:.0f} B" if k == 0 else f"{nbytes / 1024**k:.1f} {units[k]}"


@dataclass(frozen=True)
class Term:
    """One part of an estimate: its size and the spec fields that make it that large."""

    what: str
    nbytes: int
    fields: tuple[str, ...]


@dataclass(frozen=True)
class Estimate:
    """What one run holds, in bytes."""

    trajectory: int  # one champion's recorded trajectory
    evolution_file: int  # one replicate's evolution.h5, at least
    disk: tuple[Term, ...]  # everything the run writes, at least (compressed data at a safe lower bound)
    memory: tuple[Term, ...]  # the peak held in memory by the main process and the local workers

    @property
    def disk_bytes(self) -> int:
        return sum(t.nbytes for t in self.disk)

    @property
    def memory_bytes(self) -> int:
        return sum(t.nbytes for t in self.memory)


def trajectory_bytes(spec: Spec, steps: int | None = None) -> int:
    """Bytes of one recorded trajectory of `steps` (default: the spec's) steps: every field of
    episode.TRAJECTORY_FIELDS and the hidden outputs, float64, one row a step."""
    per_step = sum(math.prod(shape) for shape in TRAJECTORY_FIELDS.values())
    per_step += ctl.architecture(spec.controller).hidden_size
    return 8 * per_step * (spec.episode.steps if steps is None else steps)


def estimate(spec: Spec) -> Estimate:
    """The sizes a run of `spec` reaches, with the fields behind each."""
    length = ctl.architecture(spec.controller).genome_length
    P, G, R = spec.ga.population, spec.ga.generations, spec.run.replicates
    traj = trajectory_bytes(spec)
    mode = spec.record.champion_trajectories
    generation = P * (_GENE_BYTES_ON_DISK * length + _PER_GENOME) + 8 * (length + 1)  # + the champion's fitness and genome
    stored_trajectories = {"all": G, "changed": 1, "none": 0}[mode]
    traj_disk = int(_TRAJECTORY_ON_DISK * traj)
    evolution = G * generation + stored_trajectories * traj_disk
    champion = traj_disk + 8 * length  # best.h5: the genome and its trajectory (recorded in every mode)
    traj_fields = ("episode.steps", "run.replicates") + (("record.champion_trajectories", "ga.generations") if mode == "all" else ())
    disk = (
        Term("generation data", R * G * generation, ("ga.population", "ga.generations", "run.replicates")),
        Term("trajectories", R * stored_trajectories * traj_disk, traj_fields),
        Term("champion files", (R + 1) * champion, ("episode.steps", "run.replicates")),
    )
    local = spec.run.executor == "local" or spec.run.scheduler is None
    workers = max(1, spec.run.workers) if local else 0  # a remote Dask cluster's workers are not this machine's
    # The main process holds every replicate evolving at once (executor.replicates_at_once); a worker one episode.
    at_once = min(R, replicates_at_once(spec.run))
    each = ("run.replicates", "run.workers") if at_once > 1 else ()
    memory = (
        Term("genomes and fitness", at_once * _GENOME_COPIES * P * (8 * length + _PER_GENOME + 3 * 8), ("ga.population",) + each),
        # ga.tournament draws an (n, size) int64 array of entrants and gathers their fitness (n <= P).
        Term("tournaments", at_once * 16 * P * spec.ga.tournament_size, ("ga.population", "ga.tournament_size") + each),
        Term("trajectories", (at_once * _TRAJECTORY_COPIES + _WORKER_TRAJECTORY_COPIES * workers) * traj,
             ("episode.steps",) + (each or (("run.workers",) if workers > 1 else ()))),
    )
    return Estimate(traj, evolution, disk, memory)


def _read_int(path: str) -> int | None:
    try:
        text = Path(path).read_text().strip()
    except OSError:
        return None
    return int(text) if text.isdigit() else None  # cgroup v2 writes 'max' for no limit


def available_memory() -> int | None:
    """Bytes of memory this process may still use: the cgroup's limit less its use where one is set
    (v2 memory.max, v1 memory.limit_in_bytes), and never more than the machine's available memory."""
    candidates = []
    for limit, used in (("/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory.current"),
                        ("/sys/fs/cgroup/memory/memory.limit_in_bytes", "/sys/fs/cgroup/memory/memory.usage_in_bytes")):
        cap = _read_int(limit)
        if cap is not None and cap < 2**60:  # v1 reports 'no limit' as a huge number
            candidates.append(max(0, cap - (_read_int(used) or 0)))
    try:
        import psutil

        candidates.append(int(psutil.virtual_memory().available))
    except Exception:  # psutil missing or unable to read: fall back to /proc/meminfo
        try:
            for line in Path("/proc/meminfo").read_text().splitlines():
                if line.startswith("MemAvailable:"):
                    candidates.append(int(line.split()[1]) * 1024)
        except (OSError, ValueError, IndexError):
            pass
    return min(candidates) if candidates else None


def free_disk(path: Path) -> int | None:
    """Free bytes on the file system that `path` (which need not exist yet) would be written to."""
    path = Path(path).absolute()
    for candidate in (path, *path.parents):
        if candidate.exists():
            try:
                return shutil.disk_usage(candidate).free
            except OSError:
                return None
    return None


def _size_under(path: Path) -> int:
    """Bytes already in a run directory (a resumed run has written them; an overwritten one frees them)."""
    total = 0
    if Path(path).is_dir():
        for root, _, files in os.walk(path):
            for name in files:
                try:
                    total += os.lstat(os.path.join(root, name)).st_size
                except OSError:
                    pass
    return total


def _largest(terms: tuple[Term, ...]) -> Term:
    return max(terms, key=lambda t: t.nbytes)


def _describe(spec: Spec, term: Term) -> str:
    values = spec.model_dump(mode="json")
    shown = []
    for field in term.fields:
        section, name = field.split(".")
        shown.append(f"{field} {values[section][name]}")
    return f"{term.what} {human(term.nbytes)}: " + ", ".join(shown)


def check_resources(spec: Spec, run_dir: Path) -> Estimate:
    """Refuse, in one line, a run that cannot fit in available memory or in the run directory's free disk space.

    Bytes already under `run_dir` count as available: a resumed run has written them, and an
    overwritten run's are deleted before the new one starts.
    """
    est = estimate(spec)
    memory = available_memory()
    if memory is not None and est.memory_bytes > memory:
        raise BipedgaError(f"{run_dir}: the run would need about {human(est.memory_bytes)} of memory "
                           f"({_describe(spec, _largest(est.memory))}), but {human(memory)} is available")
    free = free_disk(run_dir)
    if free is not None:
        need = est.disk_bytes - _size_under(run_dir)
        if need > free:
            raise BipedgaError(f"{run_dir}: the run would write at least {human(est.disk_bytes)} "
                               f"({_describe(spec, _largest(est.disk))}; one replicate's evolution file "
                               f"{human(est.evolution_file)}), but {human(free)} is free there")
    return est
