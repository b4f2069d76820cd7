"""The HDF5 run store (the only module that imports h5py); its layout is documented in README.md.

Evolution files grow one generation at a time and are flushed after each, so a crash loses
at most the generation in progress; the attribute `generations_complete` says how many
generations are whole (a resumed run truncates anything past it). Champion files are
written to a temporary name and renamed, so a reader never sees half a champion.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from bipedga import __version__
from bipedga.body import JOINT_NAMES
from bipedga.errors import BipedgaError

FORMAT = "bipedga-run"
FORMAT_VERSION = 1
STOP_REASON_NAMES = ("completed", "fall", "twist", "airborne", "unstable")
_COMPRESS = {"compression": "gzip", "compression_opts": 4, "shuffle": True}


def _open(path: Path, mode: str = "r", kind: str = "run file") -> h5py.File:
    """Open a bipedga HDF5 file, or raise a one-line error naming the file and what is wrong."""
    path = Path(path)
    if mode == "r" and not path.exists():
        raise BipedgaError(f"{path}: no such file")
    if mode == "r" and path.is_dir():
        raise BipedgaError(f"{path}: is a directory, expected a {kind}")
    try:
        f = h5py.File(path, mode)
    except OSError as exc:
        text = str(exc).lower()
        if "truncated" in text or "eof" in text:
            raise BipedgaError(f"{path}: HDF5 file is truncated or damaged") from None
        if "signature" in text or "not an hdf5" in text or "unable to open" in text or "synchronously open" in text:
            raise BipedgaError(f"{path}: not a readable HDF5 file ({kind} expected)") from None
        raise BipedgaError(f"{path}: cannot open: {exc}") from None
    if mode == "r":
        fmt = f.attrs.get("format")
        if fmt != FORMAT:
            f.close()
            raise BipedgaError(f"{path}: HDF5 file was not written by bipedga (no '{FORMAT}' format attribute)")
        version = int(f.attrs.get("format_version", -1))
        if version != FORMAT_VERSION:
            f.close()
            raise BipedgaError(f"{path}: written in bipedga file format {version}; this bipedga reads format {FORMAT_VERSION}")
    return f


def _stamp(f: h5py.File, kind: str) -> None:
    f.attrs["format"] = FORMAT
    f.attrs["format_version"] = FORMAT_VERSION
    f.attrs["kind"] = kind
    f.attrs["bipedga_version"] = __version__


def _write_trajectory(group: h5py.Group, trajectory: dict[str, np.ndarray]) -> None:
    for name, values in trajectory.items():
        values = np.asarray(values)
        kw = _COMPRESS if values.size > 64 else {}
        group.create_dataset(name, data=values, **kw)
    group.attrs["joint_names"] = list(JOINT_NAMES)
    group.attrs["foot_names"] = ["left", "right"]


def _read_trajectory(group: h5py.Group) -> dict[str, np.ndarray]:
    return {name: group[name][()] for name in group.keys()}


@dataclass
class Champion:
    """One stored champion: the genome, where it came from, and (optionally) its trajectory."""

    spec_text: str
    controller: str
    seed: int
    replicate: int
    generation: int
    fitness: float
    steps: int
    stop_reason: int
    genome: np.ndarray
    trajectory: dict[str, np.ndarray] | None
    path: Path | None = None


def write_champion(path: Path, champ: Champion) -> None:
    """Write a champion file atomically (temporary file, then rename)."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    try:
        with h5py.File(tmp, "w") as f:
            _stamp(f, "champion")
            for key in ("spec_text", "controller", "seed", "replicate", "generation", "fitness", "steps", "stop_reason"):
                f.attrs["spec" if key == "spec_text" else key] = getattr(champ, key)
            f.attrs["stop_reason_name"] = STOP_REASON_NAMES[champ.stop_reason]
            f.create_dataset("genome", data=np.asarray(champ.genome, dtype=float))
            if champ.trajectory is not None:
                _write_trajectory(f.create_group("trajectory"), champ.trajectory)
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise BipedgaError(f"{path}: cannot write champion file: {exc.strerror or exc}") from None


def read_champion(path: Path, with_trajectory: bool = True) -> Champion:
    """Read a champion file (best.h5, or a replay's trajectory file)."""
    path = Path(path)
    with _open(path, kind="champion file") as f:
        if f.attrs.get("kind") != "champion":
            raise BipedgaError(f"{path}: is a bipedga {f.attrs.get('kind')} file, not a champion file")
        try:
            a = f.attrs
            traj = _read_trajectory(f["trajectory"]) if with_trajectory and "trajectory" in f else None
            return Champion(str(a["spec"]), str(a["controller"]), int(a["seed"]), int(a["replicate"]),
                            int(a["generation"]), float(a["fitness"]), int(a["steps"]), int(a["stop_reason"]),
                            f["genome"][()], traj, path)
        except (KeyError, OSError) as exc:
            raise BipedgaError(f"{path}: champion file is incomplete or damaged ({exc})") from None


@dataclass
class Evolution:
    """Everything an evolution file holds (trajectories loaded on demand by `read_trajectory`)."""

    path: Path
    attrs: dict
    fitness: np.ndarray  # (G, P)
    genomes: np.ndarray  # (G, P, L)
    steps: np.ndarray  # (G, P)
    stop_reason: np.ndarray  # (G, P)
    champion_fitness: np.ndarray  # (G,)
    champion_genome: np.ndarray  # (G, L)
    trajectory_generations: list[int]

    @property
    def generations(self) -> int:
        return len(self.champion_fitness)


class EvolutionWriter:
    """Appends generations to one replicate's evolution file."""

    def __init__(self, path: Path, f: h5py.File) -> None:
        self.path = path
        self.f = f

    @classmethod
    def create(cls, path: Path, attrs: dict, population: int, length: int) -> "EvolutionWriter":
        path = Path(path)
        try:
            f = h5py.File(path, "w")
        except OSError as exc:
            raise BipedgaError(f"{path}: cannot create evolution file: {exc}") from None
        _stamp(f, "evolution")
        for k, v in attrs.items():
            f.attrs[k] = v
        f.attrs["status"] = "running"
        f.attrs["generations_complete"] = 0
        g = f.create_group("generations")
        g.create_dataset("fitness", (0, population), maxshape=(None, population), dtype="f8", chunks=(1, population))
        g.create_dataset("genomes", (0, population, length), maxshape=(None, population, length), dtype="f8",
                         chunks=(1, population, length), **_COMPRESS)
        g.create_dataset("steps", (0, population), maxshape=(None, population), dtype="i4", chunks=(1, population))
        sr = g.create_dataset("stop_reason", (0, population), maxshape=(None, population), dtype="i1", chunks=(1, population))
        sr.attrs["names"] = list(STOP_REASON_NAMES)
        c = f.create_group("champions")
        c.create_dataset("fitness", (0,), maxshape=(None,), dtype="f8", chunks=(256,))
        c.create_dataset("genome", (0, length), maxshape=(None, length), dtype="f8", chunks=(16, length))
        c.create_group("trajectories")
        f.flush()
        return cls(path, f)

    @classmethod
    def reopen(cls, path: Path) -> "EvolutionWriter":
        """Open an existing file to continue it, dropping any partly written generation."""
        _open(path, kind="evolution file").close()
        f = h5py.File(path, "a")
        done = int(f.attrs["generations_complete"])
        for name in ("fitness", "genomes", "steps", "stop_reason"):
            f["generations"][name].resize(done, axis=0)
        for name in ("fitness", "genome"):
            f["champions"][name].resize(done, axis=0)
        for key in list(f["champions/trajectories"].keys()):
            if int(key) >= done:
                del f["champions/trajectories"][key]
        f.attrs["status"] = "running"
        f.flush()
        return cls(Path(path), f)

    @property
    def generations_complete(self) -> int:
        return int(self.f.attrs["generations_complete"])

    def last_generation(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        g = self.f["generations"]
        return g["genomes"][-1], g["fitness"][-1], g["steps"][-1], g["stop_reason"][-1]

    def append(self, generation: int, genomes: np.ndarray, fitness: np.ndarray, steps: np.ndarray,
               stop_reason: np.ndarray, champion: int, trajectory: dict[str, np.ndarray] | None) -> None:
        """Write one whole generation, then mark it complete and flush."""
        if generation != self.generations_complete:
            raise ValueError(f"generation {generation} written out of order (have {self.generations_complete})")
        g, c = self.f["generations"], self.f["champions"]
        for name, values in (("fitness", fitness), ("genomes", genomes), ("steps", steps), ("stop_reason", stop_reason)):
            g[name].resize(generation + 1, axis=0)
            g[name][generation] = values
        for name, values in (("fitness", fitness[champion]), ("genome", genomes[champion])):
            c[name].resize(generation + 1, axis=0)
            c[name][generation] = values
        if trajectory is not None:
            _write_trajectory(c["trajectories"].create_group(f"{generation:04d}"), trajectory)
        self.f.attrs["generations_complete"] = generation + 1
        self.f.flush()

    def set_status(self, status: str) -> None:
        self.f.attrs["status"] = status
        self.f.flush()

    def close(self) -> None:
        if self.f.id.valid:
            self.f.close()


def read_evolution(path: Path) -> Evolution:
    """Read one replicate's evolution file (only its complete generations)."""
    path = Path(path)
    with _open(path, kind="evolution file") as f:
        if f.attrs.get("kind") != "evolution":
            raise BipedgaError(f"{path}: is a bipedga {f.attrs.get('kind')} file, not an evolution file")
        try:
            n = int(f.attrs["generations_complete"])
            g, c = f["generations"], f["champions"]
            return Evolution(path, {k: (v.item() if hasattr(v, "item") else v) for k, v in f.attrs.items()},
                             g["fitness"][:n], g["genomes"][:n], g["steps"][:n], g["stop_reason"][:n],
                             c["fitness"][:n], c["genome"][:n], sorted(int(k) for k in c["trajectories"].keys() if int(k) < n))
        except (KeyError, OSError) as exc:
            raise BipedgaError(f"{path}: evolution file is incomplete or damaged ({exc})") from None


def read_trajectory(path: Path, generation: int) -> dict[str, np.ndarray]:
    """The stored trajectory of one generation's champion."""
    with _open(Path(path), kind="evolution file") as f:
        key = f"champions/trajectories/{generation:04d}"
        if key not in f:
            raise BipedgaError(f"{path}: no trajectory stored for generation {generation}")
        return _read_trajectory(f[key])
