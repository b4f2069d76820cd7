"""The HDF5 store: champion and evolution files round-trip, are plain HDF5 to h5dump, and damaged files fail in one line."""

from __future__ import annotations

import shutil
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest

from bipedga import episode, store
from bipedga.errors import BipedgaError
from bipedga.spec import dump_spec, spec_from_text

H5DUMP = shutil.which("h5dump") or (shutil.which("h5dump", path="/usr/bin"))


@pytest.fixture(scope="module")
def recorded(make_spec, random_genome):
    spec = make_spec(episode={"steps": 60})
    g = random_genome(seed=21)
    return spec, g, episode.evaluate(spec, g, record=True)


@pytest.fixture()
def champion_file(tmp_path, recorded):
    spec, g, r = recorded
    champ = store.Champion(dump_spec(spec), spec.controller.value, 7, 1, 12, r.fitness, r.steps, r.stop_reason, g, r.trajectory)
    path = tmp_path / "best.h5"
    store.write_champion(path, champ)
    return path, champ


def _write_evolution(path, generations=3, population=6, length=60, trajectories=(0, 2), seed=0):
    rng = np.random.default_rng(seed)
    data = []
    w = store.EvolutionWriter.create(path, {"spec": "name: x\n", "seed": 5, "replicate": 2, "controller": "decoupled"},
                                     population, length)
    for g in range(generations):
        genomes = np.round(rng.uniform(-1, 1, (population, length)), 2)
        fitness = rng.normal(size=population)
        steps = rng.integers(1, 200, population).astype(np.int32)
        reasons = rng.integers(0, 5, population).astype(np.int8)
        champ = int(np.argmax(fitness))
        traj = {"time": np.arange(5) * 0.008, "joint_angle": rng.normal(size=(5, 6))} if g in trajectories else None
        w.append(g, genomes, fitness, steps, reasons, champ, traj)
        data.append((genomes, fitness, steps, reasons, champ, traj))
    return w, data


# -- round trips --------------------------------------------------------------------


def test_champion_round_trip(champion_file):
    path, champ = champion_file
    back = store.read_champion(path)
    for key in ("spec_text", "controller", "seed", "replicate", "generation", "fitness", "steps", "stop_reason"):
        assert getattr(back, key) == getattr(champ, key), key
    assert back.genome.dtype == np.float64 and np.array_equal(back.genome, champ.genome)
    assert back.trajectory.keys() == champ.trajectory.keys()
    for k, v in champ.trajectory.items():
        assert np.array_equal(back.trajectory[k], v), k
        assert back.trajectory[k].shape == v.shape
    assert spec_from_text(back.spec_text) == spec_from_text(champ.spec_text)
    assert store.read_champion(path, with_trajectory=False).trajectory is None
    assert not path.with_name(path.name + ".tmp").exists()
    with h5py.File(path) as f:
        assert f.attrs["stop_reason_name"] == episode.STOP_REASONS[champ.stop_reason]
        assert list(f["trajectory"].attrs["joint_names"]) == list(episode.JOINT_NAMES)


def test_champion_without_trajectory(tmp_path, champion_file):
    _, champ = champion_file
    champ.trajectory = None
    store.write_champion(tmp_path / "c.h5", champ)
    back = store.read_champion(tmp_path / "c.h5")
    assert back.trajectory is None and np.array_equal(back.genome, champ.genome)


def test_champion_overwrite_is_atomic_replace(tmp_path, champion_file):
    path, champ = champion_file
    champ.fitness = 123.5
    store.write_champion(path, champ)
    assert store.read_champion(path).fitness == 123.5


def test_evolution_round_trip(tmp_path):
    path = tmp_path / "evolution.h5"
    w, data = _write_evolution(path)
    assert w.generations_complete == 3
    w.set_status("complete")
    w.close()
    ev = store.read_evolution(path)
    assert ev.generations == 3
    assert ev.genomes.shape == (3, 6, 60) and ev.fitness.shape == (3, 6)
    for g, (genomes, fitness, steps, reasons, champ, _) in enumerate(data):
        assert np.array_equal(ev.genomes[g], genomes)
        assert np.array_equal(ev.fitness[g], fitness)
        assert np.array_equal(ev.steps[g], steps)
        assert np.array_equal(ev.stop_reason[g], reasons)
        assert ev.champion_fitness[g] == fitness[champ]
        assert np.array_equal(ev.champion_genome[g], genomes[champ])
    assert ev.attrs["status"] == "complete" and ev.attrs["seed"] == 5 and ev.attrs["replicate"] == 2
    assert ev.trajectory_generations == [0, 2]
    for g in (0, 2):
        t = store.read_trajectory(path, g)
        assert t.keys() == data[g][5].keys()
        assert all(np.array_equal(t[k], data[g][5][k]) for k in t)
    with pytest.raises(BipedgaError, match="no trajectory stored for generation 1"):
        store.read_trajectory(path, 1)


def test_generations_must_be_appended_in_order(tmp_path):
    w, _ = _write_evolution(tmp_path / "e.h5", generations=1)
    with pytest.raises(ValueError, match="out of order"):
        w.append(5, np.zeros((6, 60)), np.zeros(6), np.zeros(6), np.zeros(6), 0, None)
    w.close()


def test_reopen_drops_a_partly_written_generation(tmp_path):
    path = tmp_path / "e.h5"
    w, data = _write_evolution(path, generations=2, trajectories=(0, 1))
    w.close()
    # A file written in place (an older bipedga, or by hand) and stopped in the middle of
    # generation 2: its rows are there, it is not marked complete.
    with h5py.File(path, "a") as f:
        g, c = f["generations"], f["champions"]
        for name in ("fitness", "genomes", "steps", "stop_reason"):
            g[name].resize(3, axis=0)
        c["fitness"].resize(3, axis=0)
        c["trajectories"].create_group("0002")
    assert store.read_evolution(path).generations == 2  # readers see only whole generations
    w = store.EvolutionWriter.reopen(path)
    assert w.generations_complete == 2
    assert w.f["generations/fitness"].shape == (2, 6) and w.f["champions/fitness"].shape == (2,)
    assert sorted(w.f["champions/trajectories"].keys()) == ["0000", "0001"]
    genomes, fitness, _, _ = w.last_generation()
    assert np.array_equal(genomes, data[1][0]) and np.array_equal(fitness, data[1][1])
    w.append(2, data[0][0], data[0][1], data[0][2], data[0][3], 0, None)
    w.close()
    assert store.read_evolution(path).generations == 3


def test_the_file_on_disk_is_replaced_whole_never_changed_in_place(tmp_path):
    # HDF5 is not crash-safe when it changes a file; a new generation must reach the disk as a new file.
    path = tmp_path / "e.h5"
    w, data = _write_evolution(path, generations=2)
    before = path.read_bytes()
    with open(path, "rb") as old, h5py.File(path, "r") as reader:
        inode = path.stat().st_ino
        w.append(2, data[0][0], data[0][1], data[0][2], data[0][3], 0, {"time": np.arange(5) * 0.008})
        w.set_status("complete")
        assert path.stat().st_ino != inode
        assert old.read() == before  # the file a reader had open is untouched
        assert reader.attrs["generations_complete"] == 2 and reader["generations/fitness"].shape == (2, 6)
    back = store.read_evolution(path)
    assert back.generations == 3 and back.attrs["status"] == "complete" and back.trajectory_generations == [0, 2]
    w.close()
    assert not path.with_name(path.name + ".tmp").exists()


def test_a_writer_holds_its_replicate_directory(tmp_path):
    path = tmp_path / "e.h5"
    w, _ = _write_evolution(path, generations=1)
    assert store.in_use(path)
    with pytest.raises(BipedgaError, match="in use by another process"):
        store.EvolutionWriter.reopen(path)
    assert store.read_evolution(path).generations == 1  # reading is always allowed
    w.close()
    assert not store.in_use(path)
    store.EvolutionWriter.reopen(path).close()


def test_a_reader_holding_the_file_open_does_not_stop_a_resume(tmp_path):
    # A plot, h5dump or notebook holding an interrupted run's file open used to make reopen
    # (HDF5's exclusive lock for r+) say "in use by another process (is a bipedga evolve ...)".
    path = tmp_path / "e.h5"
    w, data = _write_evolution(path, generations=2)
    w.close()
    with h5py.File(path, "r") as reader:
        assert not store.in_use(path)
        w = store.EvolutionWriter.reopen(path)
        w.append(2, data[0][0], data[0][1], data[0][2], data[0][3], 0, None)
        assert reader.attrs["generations_complete"] == 2  # the reader's file is the old one, untouched
        w.close()
    assert store.read_evolution(path).generations == 3


def test_a_writer_holding_hdf5s_lock_in_place_is_still_refused(tmp_path):
    # An older bipedga (or a script) writing the file in place holds HDF5's exclusive lock, not the directory's.
    path = tmp_path / "e.h5"
    _write_evolution(path, generations=1)[0].close()
    holder = subprocess.Popen([sys.executable, "-c", "import sys, h5py; f = h5py.File(sys.argv[1], 'r+'); "
                               "print('ready', flush=True); sys.stdin.read()", str(path)],
                              stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline() == "ready\n"
        assert store.in_use(path)
        with pytest.raises(BipedgaError, match="in use by another process"):
            store.EvolutionWriter.reopen(path)
    finally:
        holder.communicate("")
    store.EvolutionWriter.reopen(path).close()


_APPEND_FOREVER = """
import sys
import numpy as np
from pathlib import Path
from bipedga import store
path = Path(sys.argv[1])
w = (store.EvolutionWriter.reopen(path) if path.exists() else
     store.EvolutionWriter.create(path, {"spec": "name: x\\nga: {generations: 5000}\\n", "seed": 5, "replicate": 0,
                                        "controller": "decoupled"}, 20, 60))
print("ready", flush=True)
while True:
    g = w.generations_complete
    rng = np.random.default_rng(g)  # generation g's content depends on g alone
    traj = {"time": np.arange(400) * 0.008, "joint_angle": rng.normal(size=(400, 6))}
    w.append(g, rng.normal(size=(20, 60)), rng.normal(size=20), np.full(20, 7, np.int32), np.zeros(20, np.int8), 0, traj)
"""


def test_killed_at_random_moments_the_file_keeps_every_complete_generation(tmp_path):
    # The writer is SIGKILLed again and again in the middle of its appends; each time the file
    # must read, continue, and hold exactly the generations it says are complete.
    script = tmp_path / "append_forever.py"
    script.write_text(_APPEND_FOREVER)
    path = tmp_path / "e.h5"
    rng = np.random.default_rng(3)
    seen = 0
    for _ in range(12):
        proc = subprocess.Popen([sys.executable, str(script), str(path)], stdout=subprocess.PIPE, text=True)
        assert proc.stdout.readline().strip() == "ready"
        time.sleep(rng.uniform(0.05, 0.4))
        proc.kill()
        proc.wait()
        back = store.read_evolution(path)
        assert back.generations >= seen
        seen = back.generations
        for g in range(back.generations):
            r = np.random.default_rng(g)
            r.normal(size=(400, 6))  # the trajectory's, drawn first
            assert np.array_equal(back.genomes[g], r.normal(size=(20, 60))) and np.array_equal(back.fitness[g], r.normal(size=20))
        if back.trajectory_generations:
            last = back.trajectory_generations[-1]
            assert store.read_trajectory(path, last)["joint_angle"].shape == (400, 6)
    assert 12 < seen < 5000  # the kills did land among the appends
    store.EvolutionWriter.reopen(path).close()


# -- h5dump --------------------------------------------------------------------------


@pytest.mark.skipif(H5DUMP is None, reason="h5dump not installed (Debian package hdf5-tools)")
def test_files_are_readable_with_h5dump(tmp_path, champion_file):
    path, champ = champion_file
    res = subprocess.run([H5DUMP, "-H", str(path)], check=False, capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr
    for name in ('DATASET "genome"', 'GROUP "trajectory"', 'DATASET "joint_angle"', 'ATTRIBUTE "fitness"', 'ATTRIBUTE "spec"'):
        assert name in res.stdout, name
    res = subprocess.run([H5DUMP, "-d", "/genome", "-m", "%.17g", str(path)], check=False, capture_output=True, text=True, timeout=60)
    assert res.returncode == 0
    values = [float(v) for v in res.stdout.split("DATA {")[1].split("}")[0].replace("(0):", "").replace(",", " ").split()
              if not v.startswith("(")]
    assert np.array_equal(values, champ.genome)

    evo = tmp_path / "evolution.h5"
    w, _ = _write_evolution(evo)
    w.close()
    res = subprocess.run([H5DUMP, "-H", str(evo)], check=False, capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr
    for name in ('GROUP "generations"', 'DATASET "fitness"', 'DATASET "genomes"', "( 3, 6, 60 )", 'GROUP "champions"',
                 'GROUP "0002"', 'ATTRIBUTE "generations_complete"'):
        assert name in res.stdout, name


# -- bad files -----------------------------------------------------------------------


def _one_line_error(fn, path, *words):
    with pytest.raises(BipedgaError) as info:
        fn(path)
    msg = str(info.value)
    assert "\n" not in msg and str(path) in msg, msg
    for w in words:
        assert w in msg, msg
    return msg


READERS = [store.read_champion, store.read_evolution, lambda p: store.read_trajectory(p, 0)]


@pytest.mark.parametrize("reader", READERS)
def test_missing_file_and_directory(tmp_path, reader):
    _one_line_error(reader, tmp_path / "absent.h5", "no such file")
    _one_line_error(reader, tmp_path, "directory")


@pytest.mark.parametrize("reader", READERS)
@pytest.mark.parametrize("content", [b"", b"fitness,steps\n1.0,20\n", bytes(range(256)) * 64])
def test_non_hdf5_file(tmp_path, reader, content):
    p = tmp_path / "fake.h5"
    p.write_bytes(content)
    _one_line_error(reader, p, "not a readable HDF5 file")


@pytest.mark.parametrize("fraction", [0.1, 0.5, 0.9])
def test_truncated_champion_file(tmp_path, champion_file, fraction):
    path, _ = champion_file
    data = path.read_bytes()
    cut = tmp_path / "cut.h5"
    cut.write_bytes(data[: int(len(data) * fraction)])
    _one_line_error(store.read_champion, cut)


def test_truncated_evolution_file(tmp_path):
    path = tmp_path / "e.h5"
    w, _ = _write_evolution(path, generations=3, population=20)
    w.close()
    data = path.read_bytes()
    cut = tmp_path / "cut.h5"
    cut.write_bytes(data[: len(data) // 2])
    _one_line_error(store.read_evolution, cut)


def test_hdf5_file_not_written_by_bipedga(tmp_path):
    p = tmp_path / "other.h5"
    with h5py.File(p, "w") as f:
        f["genome"] = np.zeros(60)
        f.attrs["fitness"] = 1.0
    for reader in READERS:
        _one_line_error(reader, p, "not written by bipedga")


def test_other_format_version(tmp_path, champion_file):
    path, _ = champion_file
    with h5py.File(path, "a") as f:
        f.attrs["format_version"] = store.FORMAT_VERSION + 1
    _one_line_error(store.read_champion, path, f"format {store.FORMAT_VERSION + 1}")


def test_kind_mismatch(tmp_path, champion_file):
    path, _ = champion_file
    _one_line_error(store.read_evolution, path, "champion file, not an evolution file")
    evo = tmp_path / "e.h5"
    _write_evolution(evo)[0].close()
    _one_line_error(store.read_champion, evo, "evolution file, not a champion file")


def test_champion_file_with_a_dataset_missing(tmp_path, champion_file):
    path, _ = champion_file
    with h5py.File(path, "a") as f:
        del f["genome"]
    _one_line_error(store.read_champion, path, "incomplete or damaged")


def test_unwritable_champion_path(tmp_path, champion_file):
    _, champ = champion_file
    _one_line_error(lambda p: store.write_champion(p, champ), tmp_path / "no" / "such" / "dir" / "best.h5", "cannot write")
