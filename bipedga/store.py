"""The HDF5 run store (the only module that imports h5py); its layout is documented in docs/format.md.

No file on disk is ever modified in place. HDF5 is not crash-safe when it updates a file
(its metadata is written in many pieces, and some of it before a flush), so a process
killed while it appends can leave a file whose earlier generations no longer read. An
evolution file is therefore kept in memory while its run writes it, and after each
generation its whole image is written to a temporary name and renamed over the file: on
disk it is always the state after some whole generation. Champion files are written the
same way. A writer holds a lock on its replicate directory so that a second run cannot
take it over.
"""

from __future__ import annotations

import fcntl
import io
import os
import re
import resource
import shutil
import signal
import threading
import zlib
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from bipedga import __version__
from bipedga import controller as ctl
from bipedga.body import JOINT_NAMES
from bipedga.errors import BipedgaError
from bipedga.spec import MAX_YAML_BYTES, spec_from_text

FORMAT = "bipedga-run"
FORMAT_VERSION = 1
STOP_REASON_NAMES = ("completed", "fall", "twist", "airborne", "unstable")
_COMPRESS = {"compression": "gzip", "compression_opts": 4, "shuffle": True}
_COMPRESS_ABOVE = 64  # elements: smaller trajectory arrays are stored as they are


#: What h5py raises when HDF5 fails underneath (a full disk shows up as either, depending on the call).
_H5_ERRORS = (OSError, RuntimeError)


def _reason(exc: BaseException) -> str:
    """The operating system's reason inside an h5py error ('No space left on device'), else its first line."""
    match = re.search(r"errno = (\d+)", str(exc))
    code = int(match.group(1)) if match else getattr(exc, "errno", None)
    if code:
        return os.strerror(code)
    return str(exc).splitlines()[0] if str(exc) else type(exc).__name__


def _locked(exc: BaseException) -> bool:
    return "unable to lock file" in str(exc)


#: The signals that stop a run cleanly (the CLI makes SIGTERM act as Ctrl-C).
_STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


@contextmanager
def _uninterrupted() -> Iterator[None]:
    """Hold back Ctrl-C and SIGTERM until the write inside is whole, then deliver them.

    A KeyboardInterrupt raised in the middle of h5py calls would leave a generation half
    written in memory. Only the main thread may set signal handlers.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught: list = []
    previous = {s: signal.signal(s, lambda signum, frame: caught.append((signum, frame))) for s in _STOP_SIGNALS}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
        for signum, frame in caught[:1]:
            handler = previous[signum]
            if callable(handler):
                handler(signum, frame)
            elif handler == signal.SIG_DFL:
                signal.raise_signal(signum)


def _open(path: Path, kind: str | None, in_memory: bool = False) -> h5py.File:
    """Open a bipedga file of `kind` ('champion', 'evolution'; None: either) to read, or raise a one-line error
    naming it and the problem. `in_memory`: load it into memory to be changed there (HDF5's core
    driver, which never writes back); the caller saves it with `_save`.

    A file that another process holds HDF5's lock on (an older bipedga writing it in place) is read
    without the lock: writers only ever replace a file whole. To be changed in memory, it is loaded
    without HDF5's lock too (the writers' guard is their directory's flock, _lock_directory), after
    a shared-lock probe that fails only under such an in-place writer: a reader holding the file
    open (a plot, `h5dump`, a notebook) must not make a resume say that an evolve runs on it.
    """
    path = Path(path)
    noun = f"{kind} file" if kind else "bipedga file"
    a_noun = f"{'an' if noun[0] in 'aeiou' else 'a'} {noun}"
    if not path.exists():
        raise BipedgaError(f"{path}: no such file")
    if path.is_dir():
        raise BipedgaError(f"{path}: is a directory, expected {a_noun}")
    try:
        try:
            f = h5py.File(path, "r")
        except OSError as exc:
            if not _locked(exc):
                raise
            if in_memory:
                raise BipedgaError(f"{path}: {_IN_USE}") from None
            f = h5py.File(path, "r", locking=False)
        if in_memory:
            f.close()
            f = h5py.File(path, "r+", driver="core", backing_store=False, locking=False)
    except OSError as exc:
        text = str(exc).lower()
        if "truncated" in text or "eof" in text:
            raise BipedgaError(f"{path}: HDF5 file is truncated or damaged") from None
        if "signature" in text or "not an hdf5" in text or "unable to open" in text or "synchronously open" in text:
            raise BipedgaError(f"{path}: not a readable HDF5 file ({noun} expected)") from None
        raise BipedgaError(f"{path}: cannot open: {_reason(exc)}") from None
    try:
        fmt = f.attrs.get("format")
        if fmt != FORMAT:
            raise BipedgaError(f"{path}: HDF5 file was not written by bipedga (no '{FORMAT}' format attribute)")
        version = int(f.attrs.get("format_version", -1))
        if version != FORMAT_VERSION:
            raise BipedgaError(f"{path}: written in bipedga file format {version}; this bipedga reads format {FORMAT_VERSION}")
        if kind is not None and f.attrs.get("kind") != kind:
            raise BipedgaError(f"{path}: is a bipedga {f.attrs.get('kind')} file, not {a_noun}")
        _check_links(path, f)
        _check_layout(path, f, str(f.attrs.get("kind")))
    except BaseException:
        f.close()
        raise
    return f


def _shown(name: bytes | str) -> str:
    """An object's name from a file, as an error shows it: escaped if it holds control characters, cut short."""
    text = name.decode("utf-8", "replace") if isinstance(name, bytes) else name
    text = text if text.isprintable() else repr(text)
    return text if len(text) <= 100 else text[:90] + "..."


#: What HDF5 links other than hard links are; bipedga writes none.
_LINK_KINDS = {h5py.h5l.TYPE_SOFT: "a soft link", h5py.h5l.TYPE_EXTERNAL: "an external link (to another file)"}
#: Files whose links were checked, by (device, inode, size, mtime): a run's file is read many times over, and a
#: file bipedga writes is replaced whole (a new inode) whenever it changes.
_LINKS_CHECKED: set[tuple[int, int, int, int]] = set()


def _check_links(path: Path, f: h5py.File) -> None:
    """Refuse a file holding any link but a hard one, before any object in it is opened.

    Following an external link makes HDF5 open the file it names (anywhere: another user's file, a FIFO that
    blocks, a network mount); a soft link can stand in for a dataset under another name. HDF5's link
    traversal (H5Lvisit) lists links without following them.
    """
    try:
        st = os.stat(path)
        key = (st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns)
    except OSError:
        key = None
    if key is not None and key in _LINKS_CHECKED:
        return
    found: list[tuple[bytes, int]] = []

    def visit(name: bytes, info: h5py.h5l.LinkInfo) -> int | None:
        if info.type != h5py.h5l.TYPE_HARD:
            found.append((name, info.type))
            return 1  # stops the traversal
        return None

    f.id.links.visit(visit, info=True)
    if found:
        name, kind = found[0]
        raise BipedgaError(f"{path}: /{_shown(name)} is {_LINK_KINDS.get(kind, f'a link of type {kind}')}; "
                           "a bipedga file holds only its own data, and no link in it is followed")
    if key is not None:
        if len(_LINKS_CHECKED) >= 1024:
            _LINKS_CHECKED.clear()
        _LINKS_CHECKED.add(key)


#: The HDF5 filters bipedga writes; for any other, HDF5 would look for a plugin library to load.
_FILTERS = {h5py.h5z.FILTER_DEFLATE: "gzip", h5py.h5z.FILTER_SHUFFLE: "shuffle"}


def _check_storage(path: Path, ds: h5py.Dataset) -> None:
    """Refuse a dataset whose data lives outside the file (external raw files, a virtual dataset's sources) or
    passes through a filter bipedga never writes, before it is read."""
    if not isinstance(ds, h5py.Dataset):
        raise BipedgaError(f"{path}: {_shown(ds.name)} is not a dataset; the file is damaged or was edited")
    if ds.is_virtual:
        raise BipedgaError(f"{path}: {_shown(ds.name)} is a virtual dataset (its data would be read from other files); "
                           "a bipedga file holds only its own data")
    if ds.external:
        raise BipedgaError(f"{path}: {_shown(ds.name)} keeps its data in an external file; a bipedga file holds only "
                           "its own data")
    plist = ds.id.get_create_plist()
    for i in range(plist.get_nfilters()):
        code = plist.get_filter(i)[0]
        if code not in _FILTERS:
            raise BipedgaError(f"{path}: {_shown(ds.name)} is encoded with HDF5 filter {code}, which bipedga never "
                               "writes (reading it would load a plugin library)")


#: Columns per step accepted in a stored trajectory (the widest field today is the 8 hidden
#: outputs; the bound leaves room for larger networks and still caps a row at 32 KiB).
_MAX_TRAJECTORY_COLUMNS = 4096


@dataclass(frozen=True)
class _Dims:
    """The sizes a file's stored spec allows its datasets."""

    genome_length: int
    population: int
    generations: int
    steps: int
    controller: str


def _stored_dims(path: Path, f: h5py.File, kind: str) -> _Dims:
    """The stored spec, parsed with the spec loader's rules, as the dataset sizes it allows."""
    if "spec" not in f.attrs:
        raise BipedgaError(f"{path}: {kind} file is incomplete or damaged (no stored spec)")
    attr = f.attrs.get_id("spec")
    if attr.shape not in ((), (1,)) or attr.dtype.itemsize > MAX_YAML_BYTES:
        raise BipedgaError(f"{path}: {kind} file is damaged: its stored spec claims shape {attr.shape} of {attr.dtype}")
    text = f.attrs["spec"]
    text = text.decode("utf-8", "replace") if isinstance(text, bytes) else str(text)
    dims = _DIMS_SEEN.get(text)
    if dims is None:
        spec = spec_from_text(text, source=f"{path} (stored spec)")
        dims = _Dims(ctl.architecture(spec.controller).genome_length, spec.ga.population, spec.ga.generations,
                     spec.episode.steps, spec.controller.value)
        if len(_DIMS_SEEN) >= 64:
            _DIMS_SEEN.clear()
        _DIMS_SEEN[text] = dims
    return dims


#: Stored spec texts already parsed (a run's files share one; parsing is pure Python, a few ms).
_DIMS_SEEN: dict[str, _Dims] = {}


def _expect(path: Path, ds: h5py.Dataset, *dims: tuple[int, int]) -> None:
    """Refuse a dataset whose shape (or element size) is not within `dims`, each (low, high) inclusive, or whose
    storage reaches outside the file (`_check_storage`), before it is read."""
    _check_storage(path, ds)
    shape = ds.shape or ()
    fits = len(shape) == len(dims) and all(lo <= n <= hi for n, (lo, hi) in zip(shape, dims))
    if not fits or ds.dtype.itemsize > 8:
        allowed = "(" + ", ".join(str(lo) if lo == hi else f"{lo}..{hi}" for lo, hi in dims) + ")"
        raise BipedgaError(f"{path}: {ds.name} claims shape {shape} of {ds.dtype}, but its stored spec allows "
                           f"{allowed} of at most 8-byte numbers; the file is damaged or was edited")


def _check_layout(path: Path, f: h5py.File, kind: str) -> None:
    """Refuse a file whose datasets claim sizes its stored spec does not allow (genome length, population,
    generations), before any data is read: a few edited bytes of metadata could otherwise ask for terabytes."""
    if kind not in ("champion", "evolution"):
        return
    try:
        d = _stored_dims(path, f, kind)
        # The controller attribute repeats the stored spec's, and is shown (titles): it may say nothing else.
        if "controller" in f.attrs and str(f.attrs["controller"]) != d.controller:
            raise BipedgaError(f"{path}: its controller attribute {_shown(str(f.attrs['controller']))} is not its stored "
                               f"spec's ({d.controller}); the file is damaged or was edited")
        L = d.genome_length
        if kind == "champion":
            _expect(path, f["genome"], (L, L))
            return
        G = d.generations
        done = int(f.attrs["generations_complete"])
        if not 0 <= done <= G:
            raise BipedgaError(f"{path}: evolution file claims {done} complete generations, but its stored spec "
                               f"has {G}; the file is damaged or was edited")
        g, c = f["generations"], f["champions"]
        fit = g["fitness"]
        _expect(path, fit, (0, G), (1, d.population))
        P = fit.shape[1]
        _expect(path, g["genomes"], (0, G), (P, P), (L, L))
        _expect(path, g["steps"], (0, G), (P, P))
        _expect(path, g["stop_reason"], (0, G), (P, P))
        _expect(path, c["fitness"], (0, G))
        _expect(path, c["genome"], (0, G), (L, L))
        if len(c["trajectories"]) > G:
            raise BipedgaError(f"{path}: evolution file stores {len(c['trajectories'])} champion trajectories for "
                               f"at most {G} generations; the file is damaged or was edited")
    except (KeyError, ValueError, TypeError) as exc:
        raise BipedgaError(f"{path}: {kind} file is incomplete or damaged ({exc})") from None


_IN_USE = "in use by another process (is a bipedga evolve still running on it?)"


def _flock_directory(directory: Path, operation: int) -> int | None:
    """flock(operation | LOCK_NB) on a directory: the fd holding the lock, or None if another process
    holds a conflicting one. A file system without flock grants it (unguarded rather than not at all).
    Raises OSError if the directory cannot be opened."""
    fd = os.open(directory, os.O_RDONLY | os.O_DIRECTORY)
    try:
        fcntl.flock(fd, operation | fcntl.LOCK_NB)
    except BlockingIOError:
        os.close(fd)
        return None
    except OSError:
        pass
    return fd


def _lock_directory(path: Path) -> int:
    """Take the lock on the directory of an evolution file that its writer holds, or raise; returns the lock's fd.

    flock, not HDF5's lock: the file itself is replaced at every generation. The lock ends with
    the process however it ends, and spawned workers do not inherit it.
    """
    try:
        fd = _flock_directory(path.parent, fcntl.LOCK_EX)
    except OSError as exc:
        raise BipedgaError(f"{path.parent}: cannot open the replicate directory: {exc.strerror or exc}") from None
    if fd is None:
        raise BipedgaError(f"{path}: {_IN_USE}")
    return fd


def in_use(path: Path) -> bool:
    """Whether a running evolve writes this evolution file (it holds its directory's lock, or, for
    an older bipedga, HDF5's lock on the file).

    Best effort: where file locking is off (some network file systems) it says False.
    """
    path = Path(path)
    try:
        fd = _flock_directory(path.parent, fcntl.LOCK_SH)
    except OSError:
        return False
    if fd is None:
        return True
    os.close(fd)
    try:
        h5py.File(path, "r").close()
    except OSError as exc:
        return _locked(exc)
    return False


def _stamp(f: h5py.File, kind: str) -> None:
    f.attrs["format"] = FORMAT
    f.attrs["format_version"] = FORMAT_VERSION
    f.attrs["kind"] = kind
    f.attrs["bipedga_version"] = __version__


@dataclass(frozen=True)
class PackedArray:
    """An array already filtered as one HDF5 chunk would be by _COMPRESS (shuffle, then gzip).

    Made by `pack_trajectory` where the trajectory was recorded (a worker), so that the main
    process writes the bytes as they are (a direct chunk write) instead of compressing each
    champion's trajectory itself, once for best.h5 and once for evolution.h5.
    """

    shape: tuple[int, ...]
    dtype: str
    data: bytes

    @property
    def nbytes(self) -> int:
        """The array's size before compression (what the space checks reserve, as for a plain array)."""
        return int(np.prod(self.shape)) * np.dtype(self.dtype).itemsize

    @staticmethod
    def of(values: np.ndarray) -> PackedArray:
        v = np.ascontiguousarray(values)
        # HDF5's shuffle filter: byte k of every element, for k = 0 .. itemsize-1, in turn.
        shuffled = v.reshape(-1).view(np.uint8).reshape(-1, v.dtype.itemsize).T.tobytes()
        return PackedArray(v.shape, v.dtype.str, zlib.compress(shuffled, _COMPRESS["compression_opts"]))


def pack_trajectory(trajectory: dict[str, np.ndarray]) -> dict[str, np.ndarray | PackedArray]:
    """The trajectory with every array that _write_trajectory would compress already compressed."""
    return {name: PackedArray.of(v) if np.asarray(v).size > _COMPRESS_ABOVE else v for name, v in trajectory.items()}


def _write_trajectory(group: h5py.Group, trajectory: dict[str, np.ndarray | PackedArray]) -> None:
    for name, values in trajectory.items():
        if isinstance(values, PackedArray):
            ds = group.create_dataset(name, shape=values.shape, dtype=np.dtype(values.dtype), chunks=values.shape, **_COMPRESS)
            ds.id.write_direct_chunk((0,) * len(values.shape), values.data)
            continue
        values = np.asarray(values)
        kw = _COMPRESS if values.size > _COMPRESS_ABOVE else {}
        group.create_dataset(name, data=values, **kw)
    group.attrs["joint_names"] = list(JOINT_NAMES)
    group.attrs["foot_names"] = ["left", "right"]


def _read_trajectory(path: Path, group: h5py.Group) -> dict[str, np.ndarray]:
    """A stored trajectory, each array's shape checked against the stored spec's steps before it is read."""
    steps = _stored_dims(path, group.file, str(group.file.attrs.get("kind"))).steps
    for name in group:
        ds = group[name]
        if not isinstance(ds, h5py.Dataset):
            raise BipedgaError(f"{path}: {group.name}/{name} is not a dataset; the file is damaged or was edited")
        columns = int(np.prod(ds.shape[1:])) if ds.ndim > 1 else 1
        if ds.ndim >= 1 and columns <= _MAX_TRAJECTORY_COLUMNS:
            _expect(path, ds, (0, steps), *((n, n) for n in ds.shape[1:]))
        else:
            _expect(path, ds, (0, steps), (1, _MAX_TRAJECTORY_COLUMNS))
    return {name: group[name][()] for name in group}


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
    trajectory: dict[str, np.ndarray] | None  # as read; one being written may hold PackedArrays
    path: Path | None = None


#: Room required beyond a generation's raw size before it is written (HDF5's own bookkeeping
#: for one generation is a few KiB).
_SPACE_MARGIN = 64 * 1024


def _check_space(path: Path, size: int, what: str) -> None:
    """Refuse to write a file of about `size` bytes that the disk, or the file-size limit (ulimit -f),
    cannot hold, before anything is changed.

    The new image is written beside the old file before it replaces it, so the disk must hold
    both for a moment. The file on disk is untouched either way (resume continues it).
    """
    need = size + _SPACE_MARGIN
    try:
        free = shutil.disk_usage(path.parent).free
    except OSError:
        return
    if free < need:
        raise BipedgaError(f"{path}: cannot write {what}: No space left on device "
                           f"({free // 1024} KiB free, about {need // 1024} KiB needed)")
    limit = resource.getrlimit(resource.RLIMIT_FSIZE)[0]
    if limit != resource.RLIM_INFINITY and need > limit:
        raise BipedgaError(f"{path}: cannot write {what}: File too large (the file-size limit, ulimit -f, is "
                           f"{limit // 1024} KiB; the file would need about {need // 1024} KiB)")


def _image(build: Callable[[h5py.File], None]) -> bytes:
    """The bytes of an HDF5 file built in memory by build(f).

    New files are written to disk by plain file I/O, not by HDF5: a full disk is then an
    ordinary OSError, never an HDF5 library left holding a half-flushed file.
    """
    buffer = io.BytesIO()
    with h5py.File(buffer, "w") as f:
        build(f)
    return buffer.getvalue()


def _write_atomically(path: Path, data: bytes, what: str) -> None:
    """Write data to a temporary name and rename it over path: a reader or a crash never sees half a file."""
    tmp = path.with_name(path.name + ".tmp")
    try:
        with _uninterrupted():
            with open(tmp, "wb") as fh:
                fh.write(data)
            os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise BipedgaError(f"{path}: cannot write {what}: {exc.strerror or exc}") from None


def write_champion(path: Path, champ: Champion) -> None:
    """Write a champion file atomically."""

    def build(f: h5py.File) -> None:
        _stamp(f, "champion")
        for key in ("spec_text", "controller", "seed", "replicate", "generation", "fitness", "steps", "stop_reason"):
            f.attrs["spec" if key == "spec_text" else key] = getattr(champ, key)
        f.attrs["stop_reason_name"] = STOP_REASON_NAMES[champ.stop_reason]
        f.create_dataset("genome", data=np.asarray(champ.genome, dtype=float))
        if champ.trajectory is not None:
            _write_trajectory(f.create_group("trajectory"), champ.trajectory)

    _write_atomically(Path(path), _image(build), "champion file")


def copy_champion(source: Path, path: Path) -> None:
    """Copy a champion file (a replicate's best.h5 to the run's) atomically."""
    read_champion(source, with_trajectory=False)  # refuse to spread a damaged file
    try:
        data = Path(source).read_bytes()
    except OSError as exc:
        raise BipedgaError(f"{source}: cannot read: {exc.strerror or exc}") from None
    _write_atomically(Path(path), data, "champion file")


def read_champion(path: Path, with_trajectory: bool = True) -> Champion:
    """Read a champion file (best.h5, or a replay's trajectory file)."""
    path = Path(path)
    with _open(path, "champion") as f:
        try:
            a = f.attrs
            traj = _read_trajectory(path, f["trajectory"]) if with_trajectory and "trajectory" in f else None
            return Champion(str(a["spec"]), str(a["controller"]), int(a["seed"]), int(a["replicate"]),
                            int(a["generation"]), float(a["fitness"]), int(a["steps"]), int(a["stop_reason"]),
                            f["genome"][()], traj, path)
        except (KeyError, *_H5_ERRORS) as exc:
            raise BipedgaError(f"{path}: champion file is incomplete or damaged ({exc})") from None


def write_cached_trajectory(path: Path, trajectory: dict[str, np.ndarray]) -> None:
    """Keep a derived trajectory in the cache (rundir.evaluation_trajectory); a cache that cannot be written is skipped."""
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)

        def build(f: h5py.File) -> None:
            _stamp(f, "trajectory-cache")
            _write_trajectory(f.create_group("trajectory"), trajectory)

        _write_atomically(path, _image(build), "cached trajectory")
    except (OSError, BipedgaError):
        pass


def read_cached_trajectory(path: Path) -> dict[str, np.ndarray] | None:
    """A cached trajectory, or None when there is none or it cannot be read (it is then made again)."""
    try:
        with h5py.File(path, "r") as f:
            return {name: f["trajectory"][name][()] for name in f["trajectory"]}
    except (OSError, KeyError, *_H5_ERRORS):
        return None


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
    """Appends generations to one replicate's evolution file.

    The file is changed in memory; `_save` writes its whole image to disk atomically after
    each generation (and each status change), so a process killed at any moment leaves the
    file as it was after some whole generation. Ctrl-C is held back while a write is in progress.
    """

    _GENERATION_DATA = ("fitness", "genomes", "steps", "stop_reason")
    _CHAMPION_DATA = ("fitness", "genome")

    def __init__(self, path: Path, f: h5py.File, lock: int) -> None:
        self.path = path
        self.f = f
        self._lock = lock

    @classmethod
    def create(cls, path: Path, attrs: dict, population: int, length: int) -> EvolutionWriter:
        """A new evolution file, written whole under a temporary name and renamed: it is either complete or absent."""
        path = Path(path)

        def build(f: h5py.File) -> None:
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
            sr = g.create_dataset("stop_reason", (0, population), maxshape=(None, population), dtype="i1",
                                  chunks=(1, population))
            sr.attrs["names"] = list(STOP_REASON_NAMES)
            c = f.create_group("champions")
            c.create_dataset("fitness", (0,), maxshape=(None,), dtype="f8", chunks=(256,))
            c.create_dataset("genome", (0, length), maxshape=(None, length), dtype="f8", chunks=(16, length))
            c.create_group("trajectories")

        lock = _lock_directory(path)
        try:
            _write_atomically(path, _image(build), "evolution file")
            return cls(path, _open(path, "evolution", in_memory=True), lock)
        except BaseException:
            os.close(lock)
            raise

    @classmethod
    def reopen(cls, path: Path) -> EvolutionWriter:
        """Open an existing file to continue it, dropping anything past its last complete generation
        (which only a file written in place, by an older bipedga or by hand, can hold)."""
        path = Path(path)
        lock = _lock_directory(path)
        f = None
        try:
            f = _open(path, "evolution", in_memory=True)
            with _uninterrupted():
                done = int(f.attrs["generations_complete"])
                datasets = ([f["generations"][n] for n in cls._GENERATION_DATA]
                            + [f["champions"][n] for n in cls._CHAMPION_DATA])
                for d in datasets:
                    if d.shape[0] < done:
                        raise BipedgaError(f"{path}: evolution file is damaged: {done} generations are marked complete "
                                           f"but {d.name} holds {d.shape[0]}")
                for d in datasets:
                    d.resize(done, axis=0)
                trajectories = f["champions/trajectories"]
                for key in list(trajectories.keys()):
                    if int(key) >= done:
                        del trajectories[key]
                f.attrs.modify("status", "running")
            writer = cls(path, f, lock)
            writer._save("the run status")
            return writer
        except BaseException as exc:
            _close_quietly(f)
            os.close(lock)
            if isinstance(exc, (KeyError, ValueError)):
                raise BipedgaError(f"{path}: evolution file is incomplete or damaged ({exc})") from None
            if isinstance(exc, _H5_ERRORS):
                raise BipedgaError(f"{path}: cannot continue the evolution file: {_reason(exc)}") from None
            raise

    def _save(self, what: str) -> None:
        """Write the file's whole image to disk atomically (a full disk is then a plain OSError)."""
        try:
            self.f.flush()
            image = self.f.id.get_file_image()
        except _H5_ERRORS as exc:
            raise BipedgaError(f"{self.path}: cannot write {what}: {_reason(exc)}") from None
        _write_atomically(self.path, image, what)

    @property
    def generations_complete(self) -> int:
        return int(self.f.attrs["generations_complete"])

    def last_generation(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        g = self.f["generations"]
        return g["genomes"][-1], g["fitness"][-1], g["steps"][-1], g["stop_reason"][-1]

    def append(self, generation: int, genomes: np.ndarray, fitness: np.ndarray, steps: np.ndarray,
               stop_reason: np.ndarray, champion: int, trajectory: dict[str, np.ndarray] | None) -> None:
        """Add one whole generation and write the file; on failure the file on disk is as before."""
        if generation != self.generations_complete:
            raise ValueError(f"generation {generation} written out of order (have {self.generations_complete})")
        what = f"generation {generation}"
        arrays = [genomes, fitness, steps, stop_reason, genomes[champion], *(trajectory or {}).values()]
        _check_space(self.path, self.f.id.get_filesize()
                     + sum(a.nbytes if isinstance(a, PackedArray) else np.asarray(a).nbytes for a in arrays), what)
        g, c = self.f["generations"], self.f["champions"]
        with _uninterrupted():
            try:
                for name, values in zip(self._GENERATION_DATA, (fitness, genomes, steps, stop_reason)):
                    g[name].resize(generation + 1, axis=0)
                    g[name][generation] = values
                for name, values in zip(self._CHAMPION_DATA, (fitness[champion], genomes[champion])):
                    c[name].resize(generation + 1, axis=0)
                    c[name][generation] = values
                if trajectory is not None:
                    _write_trajectory(c["trajectories"].create_group(f"{generation:04d}"), trajectory)
                self.f.attrs.modify("generations_complete", generation + 1)
            except _H5_ERRORS as exc:
                raise BipedgaError(f"{self.path}: cannot write {what}: {_reason(exc)}") from None
            self._save(what)

    def set_status(self, status: str) -> None:
        with _uninterrupted():
            self.f.attrs.modify("status", status)
            self._save("the run status")

    def set_spec(self, spec_text: str, spec_hash: str) -> None:
        """Record the spec a continued run goes on under (a run extended to more generations)."""
        with _uninterrupted():
            self.f.attrs["spec"] = spec_text
            self.f.attrs["spec_hash"] = spec_hash
            self._save("the run's spec")

    def abandon(self, status: str) -> None:
        """Record why the run stopped, if the file can still be written, and close it; never raises,
        because the error that stopped the run is the one to report."""
        try:
            self.set_status(status)
        except (BipedgaError, *_H5_ERRORS):
            pass
        self.close()

    def close(self) -> None:
        """Release the file (every change is already on disk) and the directory's lock."""
        _close_quietly(self.f)
        if self._lock >= 0:
            os.close(self._lock)
            self._lock = -1


def _close_quietly(f: h5py.File | None) -> None:
    if f is not None and f.id.valid:
        try:
            f.close()
        except _H5_ERRORS:
            pass


def read_evolution(path: Path) -> Evolution:
    """Read one replicate's evolution file (only its complete generations)."""
    path = Path(path)
    with _open(path, "evolution") as f:
        try:
            n = int(f.attrs["generations_complete"])
            g, c = f["generations"], f["champions"]
            if min(g["fitness"].shape[0], g["genomes"].shape[0], c["genome"].shape[0]) < n:
                raise BipedgaError(f"{path}: evolution file is damaged: {n} generations are marked complete but fewer are stored")
            return Evolution(path, {k: (v.item() if hasattr(v, "item") else v) for k, v in f.attrs.items()},
                             g["fitness"][:n], g["genomes"][:n], g["steps"][:n], g["stop_reason"][:n],
                             c["fitness"][:n], c["genome"][:n], sorted(int(k) for k in c["trajectories"] if int(k) < n))
        except (KeyError, ValueError, *_H5_ERRORS) as exc:
            raise BipedgaError(f"{path}: evolution file is incomplete or damaged ({exc})") from None


def read_trajectory(path: Path, generation: int) -> dict[str, np.ndarray]:
    """The stored trajectory of one generation's champion (from an evolution file)."""
    with _open(Path(path), None) as f:
        key = f"champions/trajectories/{generation:04d}"
        if key not in f:
            raise BipedgaError(f"{path}: no trajectory stored for generation {generation}")
        try:
            return _read_trajectory(Path(path), f[key])
        except _H5_ERRORS as exc:
            raise BipedgaError(f"{path}: trajectory of generation {generation} is damaged ({_reason(exc)})") from None
