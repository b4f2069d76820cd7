"""`bipedga sweep`: real sweeps on tiny grids (real PyBullet, HDF5 files and worker processes), SIGKILL and
resume, bad input refused in one line with nothing written, and the outcome classes on hand-made trajectories."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

import h5py
import numpy as np
import pytest

from bipedga import analysis, store
from bipedga.analysis import MIN_STEPPER_ALTERNATIONS
from bipedga.episode import STOP_REASONS, TRAJECTORY_FIELDS
from bipedga.errors import BipedgaError
from bipedga.spec import LEGACY_VALUES, Spec, dump_spec, load_spec, read_yaml_file, spec_from_text
from bipedga.sweep import first_walker_generation
from bipedga.sweepfile import load_sweep, point_name

TIMEOUT = 120

#: Long enough (2 points x 2 replicates x 6 generations) to be killed partway, short enough for seconds.
RESUME_SWEEP = """\
spec:
  name: resume-sweep
  episode: {steps: 200}
  run: {seed: 7, replicates: 2, workers: 1, chunk_size: 2}
grid:
  actuator.max_torque: [30, 45]
overrides:
  ga: {population: 6, generations: 6}
rerun_steps: 300
"""


def _env() -> dict[str, str]:
    return dict(os.environ, COLUMNS="200", NO_COLOR="1")


def run_cli(exe: Path, *args) -> subprocess.CompletedProcess:
    return subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True, timeout=TIMEOUT, env=_env())


def one_error_line(res: subprocess.CompletedProcess) -> str:
    lines = [ln for ln in res.stderr.splitlines() if ln.strip() and not ln.startswith("pybullet build time:")]
    assert res.returncode == 1, (res.returncode, res.stderr)
    assert "Traceback" not in res.stderr and len(lines) == 1 and lines[0].startswith("error: "), res.stderr
    return lines[0]


def h5_datasets(path: Path) -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset) else None)
    return out


def assert_same_sweep(a: Path, b: Path) -> None:
    """Every HDF5 dataset bit for bit, and every table and re-run outcome byte for byte."""
    h5 = sorted(p.relative_to(a) for p in a.rglob("*.h5"))
    assert h5 == sorted(p.relative_to(b) for p in b.rglob("*.h5")) and len(h5) == 2 * (1 + 2 * 2)
    for rel in h5:
        da, db = h5_datasets(a / rel), h5_datasets(b / rel)
        assert da.keys() == db.keys(), rel
        for name in da:
            assert np.array_equal(da[name], db[name]), f"{rel}:{name}"
    texts = sorted(p.relative_to(a) for p in a.rglob("*") if p.suffix in (".csv", ".md", ".json"))
    assert texts == sorted(p.relative_to(b) for p in b.rglob("*") if p.suffix in (".csv", ".md", ".json"))
    assert len([t for t in texts if t.name == "rerun.json"]) == 4
    for rel in texts:
        assert (a / rel).read_bytes() == (b / rel).read_bytes(), rel


def rows(path: Path) -> list[dict[str, str]]:
    with path.open() as f:
        return list(csv.DictReader(f))


# -- a real sweep -------------------------------------------------------------------------------------


def test_two_point_sweep_writes_run_dirs_tables_and_figure(tmp_path, repo, bipedga_exe):
    out = tmp_path / "sweep"
    res = run_cli(bipedga_exe, "sweep", repo / "experiments/sweeps/tiny_max_torque.yaml", "--out", out)
    assert res.returncode == 0, res.stderr
    points = [out / "actuator.max_torque=30", out / "actuator.max_torque=45"]
    for p in points:  # ordinary run directories
        assert (p / "spec.yaml").is_file() and (p / "best.h5").is_file() and (p / "replicate-00/evolution.h5").is_file()
        assert store.read_evolution(p / "replicate-00/evolution.h5").attrs["status"] == "complete"
    table = rows(out / "sweep.csv")
    assert len(table) == 2
    header = list(table[0])
    assert header[0] == "actuator.max_torque" and "walkers" in header and header[-1] == "median_first_walker_generation"
    assert [r["actuator.max_torque"] for r in table] == ["30.0", "45.0"]
    counts = [sum(int(r[c]) for c in ("walkers", "steppers", "fallers", "standers", "twisters", "airborne", "unstable"))
              for r in table]
    assert counts == [1, 1] and all(r["replicates"] == "1" for r in table)
    assert (out / "sweep.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "| actuator.max_torque | replicates | walkers |" in (out / "sweep.md").read_text()

    # Common random numbers: both points start from the very same random population.
    g0 = [store.read_evolution(p / "replicate-00/evolution.h5").genomes[0] for p in points]
    assert np.array_equal(g0[0], g0[1])
    # Each re-run is the champion's own episode run longer: its outcome agrees with replaying it.
    reps = rows(out / "sweep-replicates.csv")
    assert [r["point"] for r in reps] == [p.name for p in points]
    replayed = run_cli(bipedga_exe, "replay", points[1] / "best.h5", "--steps", 400)
    assert replayed.returncode == 0, replayed.stderr
    assert f"{float(reps[1]['rerun_distance']):.3f} ul forward in {reps[1]['rerun_steps']} of 400 steps" in replayed.stdout
    # `report` on the sweep prints the sweep's table, from the stored re-runs.
    rep = run_cli(bipedga_exe, "report", out)
    assert rep.returncode == 0, rep.stderr
    assert "walkers" in rep.stdout and "median re-run (ul)" in rep.stdout
    assert f"{float(table[0]['median_rerun_distance']):.3f}" in rep.stdout
    # `status` on the sweep: one row per point and replicate, all complete.
    st = run_cli(bipedga_exe, "status", out)
    assert st.returncode == 0, st.stderr
    assert "sweep of 2 points" in st.stdout and "2 of 2 replicates complete" in st.stdout
    assert all(f"{p.name} │         0 │ complete │       3 / 3" in st.stdout for p in points), st.stdout


def test_a_points_sweep_runs_each_listed_setting_against_the_base_in_it(tmp_path, bipedga_exe):
    path = _write(tmp_path, _points([{}, {"actuator.max_torque": 45}, {"physics.friction": 2, "actuator.kp": 5}]))
    sweep = load_sweep(path)
    assert [p.name for p in sweep.points] == ["base", "actuator.max_torque=45", "physics.friction=2__actuator.kp=5"]
    # Every point shows every field, the base's value where it sets none, so the table's columns line up.
    tau = Spec().actuator.max_torque  # the base sets none: the default
    assert [p.values for p in sweep.points] == [
        {"actuator.max_torque": tau, "physics.friction": 1.0, "actuator.kp": 3.0},
        {"actuator.max_torque": 45.0, "physics.friction": 1.0, "actuator.kp": 3.0},
        {"actuator.max_torque": tau, "physics.friction": 2.0, "actuator.kp": 5.0}]
    base, torque, both = (p.spec.model_dump() for p in sweep.points)
    assert {k for k in base if base[k] != torque[k]} == {"name", "actuator"} and torque["actuator"]["max_torque"] == 45
    assert {k for k in base if base[k] != both[k]} == {"name", "actuator", "physics"}

    out = tmp_path / "sweep"
    res = run_cli(bipedga_exe, "sweep", path, "--out", out)
    assert res.returncode == 0, res.stderr
    table = rows(out / "sweep.csv")
    assert [(r["actuator.max_torque"], r["physics.friction"], r["actuator.kp"]) for r in table] == \
        [(str(tau), "1.0", "3.0"), ("45.0", "1.0", "3.0"), (str(tau), "2.0", "5.0")]
    assert [p["set"] for p in json.loads((out / "sweep.json").read_text())["points"]] == \
        [[], ["actuator.max_torque"], ["physics.friction", "actuator.kp"]]
    assert (out / "sweep.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    g0 = [store.read_evolution(out / p.name / "replicate-00/evolution.h5").genomes[0] for p in sweep.points]
    assert all(np.array_equal(g0[0], g) for g in g0[1:])  # the control evolves from the same population
    assert run_cli(bipedga_exe, "sweep", path, "--out", out, "--resume").returncode == 0  # nothing left to do, same sweep


# -- killed and resumed ---------------------------------------------------------------------------------


def generations_complete(path: Path) -> int:
    try:
        with h5py.File(path, "r", locking=False) as f:
            return int(f.attrs["generations_complete"])
    except (OSError, KeyError, RuntimeError):
        return 0


def start_cli(exe: Path, *args) -> subprocess.Popen:
    return subprocess.Popen([str(exe), *map(str, args)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=_env(), start_new_session=True)


def holders_of(folder: Path) -> str:
    """Every process with a file or directory under `folder` open, for a failure's message: who held a lock."""
    found = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            fds = os.listdir(f"/proc/{pid}/fd")
            cmd = Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")[:200]
        except OSError:
            continue
        for fd in fds:
            try:
                target = os.readlink(f"/proc/{pid}/fd/{fd}")
            except OSError:
                continue
            if target == str(folder) or target.startswith(str(folder) + os.sep):
                found.append(f"pid {pid} ({cmd}) fd {fd}: {target}")
    return "\nopen under the sweep: " + ("; ".join(found) or "nothing")


def kill_when(proc: subprocess.Popen, done, what: str) -> None:
    t0 = time.monotonic()
    while not done():
        if proc.poll() is not None:
            pytest.fail(f"the sweep exited (code {proc.returncode}) before {what}: {proc.stderr.read()}")
        if time.monotonic() - t0 > TIMEOUT:
            os.killpg(proc.pid, signal.SIGKILL)
            pytest.fail(f"timed out waiting for {what}")
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.communicate(timeout=TIMEOUT)
    assert proc.returncode == -signal.SIGKILL


def test_sigkill_at_any_moment_then_resume_gives_the_uninterrupted_sweep(tmp_path, bipedga_exe):
    sweep_file = tmp_path / "resume.yaml"
    sweep_file.write_text(RESUME_SWEEP)
    reference = tmp_path / "reference"
    res = run_cli(bipedga_exe, "sweep", sweep_file, "--out", reference)
    assert res.returncode == 0, res.stderr

    out = tmp_path / "killed"
    first = out / "actuator.max_torque=30" / "replicate-00"
    # Killed in the middle of the first evolutions (two workers, so several replicates are under way) ...
    proc = start_cli(bipedga_exe, "sweep", sweep_file, "--out", out, "--workers", "2")
    kill_when(proc, lambda: generations_complete(first / "evolution.h5") >= 2, "2 generations")
    assert not (out / "sweep.csv").exists() and not (first / "rerun.json").exists()
    # ... then, resumed, killed again once a replicate has been re-run and classed ...
    proc = start_cli(bipedga_exe, "sweep", sweep_file, "--out", out, "--resume")
    kill_when(proc, lambda: any(out.glob("*/replicate-*/rerun.json")), "a re-run outcome")
    assert len(list(out.glob("*/replicate-*/rerun.json"))) < 4
    # ... and finished: the same files as the uninterrupted sweep.
    res = run_cli(bipedga_exe, "sweep", sweep_file, "--out", out, "--resume", "--workers", "2")
    assert res.returncode == 0, res.stderr + holders_of(out)  # seen once in CI under load: "in use by another process"
    assert_same_sweep(reference, out)
    # A finished sweep resumed again has nothing to do and changes nothing.
    before = {p: p.read_bytes() for p in out.rglob("*.json")}
    res = run_cli(bipedga_exe, "sweep", sweep_file, "--out", out, "--resume")
    assert res.returncode == 0, res.stderr
    assert before == {p: p.read_bytes() for p in out.rglob("*.json")}


# -- bad input ------------------------------------------------------------------------------------------

GOOD = {"spec": {"episode": {"steps": 50}, "run": {"replicates": 1, "workers": 0}},
        "grid": {"actuator.max_torque": [30, 45]}, "overrides": {"ga": {"population": 4, "generations": 1}}}


def _write(tmp_path: Path, data: dict | str) -> Path:
    path = tmp_path / "bad.yaml"
    path.write_text(data if isinstance(data, str) else json.dumps(data))  # JSON is YAML
    return path


def _with(**changes) -> dict:
    data = json.loads(json.dumps(GOOD))
    data.update(changes)
    return data


def _points(points) -> dict:
    """GOOD with a list of points in place of its grid."""
    data = _with(points=points)
    del data["grid"]
    return data


BAD = [
    ("unknown grid field", _with(grid={"actuator.max_torq": [1, 2]}), [], ["'actuator.max_torq'", "not a spec field"]),
    ("section as a field", _with(grid={"ga": [1, 2]}), [], ["'ga'", "not a spec field"]),
    ("empty value list", _with(grid={"actuator.max_torque": []}), [], ["'actuator.max_torque'", "empty"]),
    ("duplicate values", _with(grid={"actuator.max_torque": [30, 45, 30.0]}), [], ["'actuator.max_torque'", "twice", "30"]),
    ("wrong-typed value", _with(grid={"actuator.max_torque": [30, "strong"]}), [],
     ["point actuator.max_torque=strong", "actuator.max_torque:", "'strong'"]),
    ("value out of range", _with(grid={"ga.population": [6, 2]}), [], ["point ga.population=2", "ga.population"]),
    ("seed swept", _with(grid={"run.seed": [1, 2]}), [], ["'run.seed'", "cannot be swept", "same seeds"]),
    ("name swept", _with(grid={"name": ["a", "b"]}), [], ["'name'", "cannot be swept"]),
    ("execution field swept", _with(grid={"run.workers": [1, 2]}), [], ["'run.workers'", "cannot be swept"]),
    ("missing base file", {"base": "nowhere.yaml", "grid": {"actuator.max_torque": [30]}}, [], ["nowhere.yaml", "not found"]),
    ("both base and spec", _with(base="x.yaml"), [], ["base", "spec"]),
    ("unknown key", _with(grdi={}), [], ["grdi", "unknown field"]),
    ("grid not a list", _with(grid={"actuator.max_torque": 30}), [], ["grid.actuator.max_torque", "list"]),
    ("more than 10,000 points", _with(grid={"actuator.max_torque": list(range(1, 23)), "actuator.kp": list(range(1, 23)),
                                            "physics.friction": list(range(1, 23))}), [], ["10648 points", "10000"]),
    ("bad override", _with(overrides={"ga": {"populaton": 4}}), [], ["ga.populaton", "unknown field"]),
    ("--set unknown field", GOOD, ["--set", "actuator.torque=1,2"], ["'actuator.torque'", "not a spec field"]),
    ("--set without values", GOOD, ["--set", "actuator.max_torque"], ["--set", "FIELD=V1,V2"]),
    ("--set wrong type", GOOD, ["--set", "episode.steps=10,ten"], ["point actuator.max_torque=30, episode.steps=ten", "episode.steps"]),
    ("not YAML", "grid: [", [], ["not valid YAML"]),
    ("both grid and points", _with(points=[{}]), [], ["grid", "points", "not both"]),
    ("neither grid nor points", _points(None), [], ["grid", "points", "neither"]),
    ("no points", _points([]), [], ["points"]),
    ("unknown field in a point", _points([{}, {"physics.frictoin": 5}]), [], ["'physics.frictoin'", "not a spec field"]),
    ("a point that is the base", _points([{}, {"actuator.kp": 3.0}]), [], ["points 1 and 2", "same setting"]),
    ("a point's bad value", _points([{"episode.steps": "ten"}]), [], ["point 1 (episode.steps=ten)", "episode.steps"]),
    ("--set on points", _points([{}]), ["--set", "actuator.kp=1,2"], ["--set", "points:"]),
]


@pytest.mark.parametrize("what, data, extra, words", BAD, ids=[b[0] for b in BAD])
def test_bad_sweep_is_refused_in_one_line_and_writes_nothing(tmp_path, capsys, monkeypatch, what, data, extra, words):
    from bipedga import cli

    path = _write(tmp_path, data)
    out = tmp_path / "out"
    monkeypatch.setattr(sys, "argv", ["bipedga", "sweep", str(path), "--out", str(out), *extra])
    monkeypatch.setattr(cli.faulthandler, "register", lambda *a, **k: None)  # pytest's captured stderr has no file descriptor
    with pytest.raises(SystemExit) as exc:
        cli.run()
    err = capsys.readouterr().err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert exc.value.code == 1 and len(lines) == 1 and lines[0].startswith("error: ") and "Traceback" not in err, err
    for w in words:
        assert w in lines[0], (w, lines[0])
    assert not out.exists()


def test_existing_directory_is_refused_and_left_alone(tmp_path, bipedga_exe):
    path = _write(tmp_path, GOOD)
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    line = one_error_line(run_cli(bipedga_exe, "sweep", path, "--out", out))
    assert str(out) in line and "--overwrite" in line and "--resume" in line
    assert str(out) in one_error_line(run_cli(bipedga_exe, "sweep", path, "--out", out, "--overwrite"))  # not a sweep
    assert "no sweep to resume" in one_error_line(run_cli(bipedga_exe, "sweep", path, "--out", out, "--resume"))
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt"] and (out / "notes.txt").read_text() == "mine"


def test_every_shipped_sweep_validates(repo):
    files = sorted((repo / "experiments/sweeps").glob("*.yaml"))
    assert {"example_max_torque.yaml", "tiny_max_torque.yaml"} <= {f.name for f in files}
    for f in files:
        sweep = load_sweep(f)  # a file with specs: is also checked, point by point, against the specs it ran
        # A one-point screen is compared with a control run outside it (results/README.md names it).
        assert sweep.points and len({p.spec.run.seed for p in sweep.points}) == 1, f.name
        # Named for what they vary (issue 28): no bare screenN.yaml.
        assert f.stem.count("_") >= 1, f.name
    # A sweep file whose screen kept results says which resolved specs it must reproduce.
    kept = {f.name for f in files if f.name.startswith("screen") and load_sweep(f).specs is not None}
    assert len(kept) == 33, sorted(kept)
    # Screens run by `bipedga evolve` keep their spec files beside the sweep files.
    specs = sorted((repo / "experiments/sweeps/evolve").glob("*.yaml"))
    assert len(specs) == 7
    for f in specs:
        assert load_spec(f).run.replicates >= 1


def _stored_specs(folder: Path) -> dict[str, Spec]:
    """A results folder's specs/POINT.yaml, each loadable with today's load_spec, as a stored spec reads it."""
    out = {}
    for path in sorted((folder / "specs").glob("*.yaml")):
        as_file, as_stored = load_spec(path), spec_from_text(path.read_text(), source=str(path))
        assert as_file == as_stored, path  # every field written out: no default and no legacy value fills it in
        out[path.stem] = as_stored
    return out


def test_every_screen_results_folder_keeps_its_specs_and_re_makes_them(repo):
    screens = repo / "results/screens"
    folders = sorted(p for p in screens.iterdir() if p.is_dir())
    assert len(folders) >= 36
    for folder in folders:
        specs = _stored_specs(folder)
        assert specs, f"{folder.name}: no resolved specs (specs/POINT.yaml)"
        readme = (folder / "README.md").read_text()
        if folder.name == "screen1":  # two `bipedga evolve` runs, not a sweep
            for name in specs:
                assert f"bipedga evolve results/screens/screen1/specs/{name}.yaml" in readme
            continue
        assert f"bipedga sweep results/screens/{folder.name}/sweep.yaml --out runs/sweeps/{folder.name}" in readme
        raw = read_yaml_file(folder / "sweep.yaml", "sweep")
        assert raw["pinned"] is True and raw["specs"] == "specs" and "base" not in raw, folder.name
        sweep = load_sweep(folder / "sweep.yaml")  # today's code, its stored specs checked
        assert sorted(p.name for p in sweep.points) == sorted(specs), folder.name
        for p in sweep.points:
            assert p.spec.science_hash() == specs[p.name].science_hash(), (folder.name, p.name)
            assert p.spec.run.replicates == specs[p.name].run.replicates and p.spec.name == specs[p.name].name
        # The tables name the same points, with as many replicates as each spec asks for (screen 2a kept
        # only its first four re-runs).
        if (folder / "sweep-replicates.csv").is_file():
            counts = Counter(r["point"] for r in rows(folder / "sweep-replicates.csv"))
            assert counts == {n: s.run.replicates for n, s in specs.items()}, folder.name


def test_a_champions_spec_is_its_folders_stored_spec(repo):
    """Where champion files exist they are the ground truth: the stored specs agree with them."""
    folder = repo / "results/screens/controls_w1"
    specs = _stored_specs(folder)
    for path in sorted(folder.glob("controller=*/replicate-0[05]/best.h5")):
        stored = spec_from_text(store.read_champion(path, with_trajectory=False).spec_text, source=str(path))
        assert stored.science_hash() == specs[path.parent.parent.name].science_hash(), path


PINNED_TINY = """pinned: true
specs: specs
spec: {SPEC}
grid:
  actuator.max_torque: [30, 45]
rerun_steps: 300
"""


def _pinned(tmp_path: Path, drop: tuple[str, str] | None = None) -> Path:
    """A pinned two-point sweep whose specs/ holds what it resolves to today."""
    data = Spec(name="pin", episode={"steps": 50}, ga={"population": 4, "generations": 1},
                run={"replicates": 1, "workers": 0}).model_dump(mode="json")
    if drop is not None:
        del data[drop[0]][drop[1]]
    tmp_path.mkdir(exist_ok=True)
    path = tmp_path / "sweep.yaml"
    path.write_text(PINNED_TINY.replace("{SPEC}", json.dumps(data)))
    (tmp_path / "specs").mkdir(exist_ok=True)
    for p in load_sweep(path, todays_defaults=True).points:
        (tmp_path / "specs" / f"{p.name}.yaml").write_text(dump_spec(p.spec))
    return path


def test_a_pinned_base_takes_no_default(tmp_path):
    assert [p.name for p in load_sweep(_pinned(tmp_path)).points] == ["actuator.max_torque=30", "actuator.max_torque=45"]
    # A field added since the base was written takes its legacy value, as a stored spec's does...
    field = next(iter(LEGACY_VALUES))
    sweep = load_sweep(_pinned(tmp_path / "a", drop=field), todays_defaults=True)
    assert getattr(getattr(sweep.points[0].spec, field[0]), field[1]) == LEGACY_VALUES[field]
    # ...and one with no legacy value is refused, not left to today's default.
    with pytest.raises(BipedgaError, match=r"pinned: true, but ga\.population .*no legacy value"):
        load_sweep(_pinned(tmp_path / "b", drop=("ga", "population")))


def test_a_point_that_no_longer_resolves_to_its_stored_spec_is_refused(tmp_path, bipedga_exe):
    path = _pinned(tmp_path)
    stored = tmp_path / "specs" / "actuator.max_torque=45.yaml"
    stored.write_text(stored.read_text().replace("kp: 3.0", "kp: 2.0"))  # as if the spec it ran had another gain
    with pytest.raises(BipedgaError, match=r"actuator\.max_torque=45 no longer resolves .*actuator\.kp was 2\.0, now 3\.0"):
        load_sweep(path)
    assert len(load_sweep(path, todays_defaults=True).points) == 2  # on purpose
    out = tmp_path / "out"
    line = one_error_line(run_cli(bipedga_exe, "sweep", path, "--out", out))
    assert "actuator.kp was 2.0, now 3.0" in line and "--todays-defaults" in line and not out.exists()
    # A point the stored sweep never ran has no stored spec: refused too.
    with pytest.raises(BipedgaError, match="has no stored spec"):
        load_sweep(path, ["episode.steps=40"])
    stored.unlink()
    with pytest.raises(BipedgaError, match="has no stored spec"):
        load_sweep(path)


def test_point_names_are_readable_and_safe():
    assert point_name({"actuator.max_torque": 30.0, "body.hip_roll_range": [-0.2618, 0.2618]}) == \
        "actuator.max_torque=30__body.hip_roll_range=-0.2618,0.2618"
    assert point_name({"name2": "a b/c"}) == "name2=a_b_c"
    long = point_name({"episode.steps": 1, "x": "y" * 400})
    assert len(long) <= 150 and long != point_name({"episode.steps": 1, "x": "y" * 401})


def test_overrides_apply_to_every_point_and_execution_options_are_not_swept(tmp_path):
    sweep = load_sweep(_write(tmp_path, GOOD), ["episode.steps=40,60"], {"workers": 2})
    assert [p.values for p in sweep.points] == [{"actuator.max_torque": 30.0, "episode.steps": 40},
                                                {"actuator.max_torque": 30.0, "episode.steps": 60},
                                                {"actuator.max_torque": 45.0, "episode.steps": 40},
                                                {"actuator.max_torque": 45.0, "episode.steps": 60}]
    assert {(p.spec.ga.population, p.spec.run.workers, p.spec.run.seed) for p in sweep.points} == {(4, 2, 0)}
    assert len({p.spec.science_hash() for p in sweep.points}) == 4


# -- outcome classes on hand-made trajectories ------------------------------------------------------------

DT = 0.008


def gait(n: int = 2000, touchdowns: int = 0, speed: float = 0.0, start: int = 100) -> dict[str, np.ndarray]:
    """Both feet down from the start; from step `start` on, `touchdowns` touch-downs alternating right, left,
    right..., one every 50 steps, each a 60-step stance (the foot lifts 10 steps before it comes down again)."""
    traj = {k: np.zeros((n,) + s) for k, s in TRAJECTORY_FIELDS.items()}
    t = (np.arange(n) + 1) * DT
    traj["time"] = t
    traj["waist_position"][:, 0] = speed * (t - DT)
    traj["waist_position"][:, 2] = 3.4
    traj["waist_orientation"][:, 3] = 1.0
    first_down = {0: start, 1: start}  # each foot stands from step 0 until just before its first touch-down
    downs = [(1 - (i % 2), start + 50 * i) for i in range(touchdowns)]  # (foot, step): right first
    for foot in (0, 1):
        mine = [s for f, s in downs if f == foot]
        first_down[foot] = mine[0] - 10 if mine else n
        traj["foot_contact"][:first_down[foot], foot] = 1.0
        for s in mine:
            traj["foot_contact"][s : min(n, s + 60), foot] = 1.0
    traj["hidden"] = np.zeros((n, 8))
    return traj


def classify(traj: dict[str, np.ndarray], stop: str = "completed") -> str:
    return analysis.outcome(analysis.analyse(traj, stop))


def test_each_outcome_class_from_a_hand_made_trajectory():
    walking = gait(2000, touchdowns=38, speed=0.5)
    assert analysis.analyse(walking).stable
    assert classify(walking) == "walker"
    assert classify(gait(1000, touchdowns=18, speed=0.5), "fall") == "stepper"  # stepped, then fell
    assert classify(gait(2000, touchdowns=38, speed=0.0)) == "stepper"  # stepped to the end, in place
    assert classify(gait(2000, touchdowns=8, speed=0.5)) == "stepper"  # stopped stepping half way
    assert classify(gait(300), "fall") == "faller"
    assert classify(gait(2000)) == "stander"
    assert classify(gait(2000, touchdowns=2, speed=0.01)) == "stander"  # a shuffle is not stepping
    assert classify(gait(400), "twist") == "twister"
    assert classify(gait(400, touchdowns=1), "airborne") == "airborne"
    assert classify(gait(2000, touchdowns=38, speed=0.5), "unstable") == "unstable"  # a blow-up outranks all
    assert set(analysis.OUTCOMES) == {"walker", "stepper", "faller", "stander", "twister", "airborne", "unstable"}


@pytest.mark.parametrize("stop, below", [("fall", "faller"), ("twist", "twister"), ("completed", "stander")])
def test_the_stepper_rule_starts_at_its_named_number_of_alternations(stop, below):
    at = gait(1200, touchdowns=MIN_STEPPER_ALTERNATIONS + 1, speed=0.2)  # k + 1 alternating touch-downs: k pairs
    under = gait(1200, touchdowns=MIN_STEPPER_ALTERNATIONS, speed=0.2)
    assert analysis.alternations(analysis.footsteps(at)) == MIN_STEPPER_ALTERNATIONS
    assert analysis.alternations(analysis.footsteps(under)) == MIN_STEPPER_ALTERNATIONS - 1
    assert classify(at, stop) == "stepper"
    assert classify(under, stop) == below


def test_first_walker_generation_is_the_first_stored_champion_that_walks(tmp_path):
    path = tmp_path / "evolution.h5"
    population, length = 4, 60
    writer = store.EvolutionWriter.create(path, {"seed": 0, "replicate": 0, "spec": "name: x"}, population, length)
    falls, walks = STOP_REASONS.index("fall"), STOP_REASONS.index("completed")
    stored = {0: (gait(300), falls), 2: (gait(300, touchdowns=4, speed=0.3), falls), 3: (gait(2000, 38, 0.5), walks)}
    for g in range(5):
        traj, reason = stored.get(g, (None, walks))
        fitness = np.array([0.0, 1.0 + g, 0.5, 0.2])  # the champion is genome 1
        writer.append(g, np.full((population, length), g / 10), fitness, np.full(population, 300, np.int32),
                      np.array([falls, reason, falls, falls], np.int8), 1, traj)
    writer.set_status("complete")
    writer.close()
    assert first_walker_generation(path) == 3


def test_a_sweep_started_before_a_field_was_added_resumes_and_a_changed_setting_does_not(tmp_path, bipedga_exe):
    """A field added since a sweep started changes every point's hash; the stored point specs, read with
    the field at its legacy value, are the same settings, so --resume goes on. A setting that really
    changed is still refused, by name."""
    path = _write(tmp_path, _with(rerun_steps=100))
    out = tmp_path / "out"
    assert run_cli(bipedga_exe, "sweep", path, "--out", out).returncode == 0
    manifest = json.loads((out / "sweep.json").read_text())
    for p in manifest["points"]:  # as the sweep's code wrote them before physics.solver_residual_threshold
        p["spec_hash"] = "0123456789abcdef"
        spec_file = out / p["name"] / "spec.yaml"
        text = spec_file.read_text()
        assert "solver_residual_threshold: 1.0e-07\n" in text
        spec_file.write_text(text.replace("  solver_residual_threshold: 1.0e-07\n", ""))
    (out / "sweep.json").write_text(json.dumps(manifest))
    res = run_cli(bipedga_exe, "sweep", path, "--out", out, "--resume")
    assert res.returncode == 0, res.stderr
    spec_file = out / "actuator.max_torque=45" / "spec.yaml"
    spec_file.write_text(spec_file.read_text().replace("steps: 50\n", "steps: 60\n"))
    line = one_error_line(run_cli(bipedga_exe, "sweep", path, "--out", out, "--resume"))
    assert "actuator.max_torque=45" in line and "episode.steps was 60, now 50" in line


def test_a_signal_that_lands_on_a_replicate_thread_still_stops_the_sweep(tmp_path):
    """The OS may hand Ctrl-C or SIGTERM to any thread of the process, and Python runs the handler
    only in the main thread, the next time it executes: a main thread asleep until every replicate
    is done would leave a sweep that cannot be stopped (seen on a 300-generation sweep)."""
    import threading

    from bipedga.executor import LocalExecutor
    from bipedga.sweep import prepare_out_dir, run_sweep

    path = tmp_path / "long.yaml"
    path.write_text(RESUME_SWEEP.replace("generations: 6", "generations: 1000"))
    sweep, out = load_sweep(path), tmp_path / "out"
    prepare_out_dir(sweep, out, overwrite=False, resume=False)
    first = out / "actuator.max_torque=30" / "replicate-00" / "evolution.h5"
    sent = []

    def interrupt_a_replicate_thread() -> None:
        t0 = time.monotonic()
        while time.monotonic() - t0 < TIMEOUT:
            threads = [t for t in threading.enumerate() if t.name.startswith("replicate")]
            if threads and generations_complete(first) >= 2:
                signal.pthread_kill(threads[0].ident, signal.SIGINT)
                sent.append(threads[0].name)
                return
            time.sleep(0.02)

    previous = signal.signal(signal.SIGINT, signal.default_int_handler)  # a background job may ignore it
    helper = threading.Thread(target=interrupt_a_replicate_thread)
    pool = LocalExecutor(1)
    try:
        helper.start()
        with pytest.raises(KeyboardInterrupt):
            run_sweep(sweep, out, pool, threads=2)
    finally:
        helper.join()
        pool.close()
        signal.signal(signal.SIGINT, previous)
    assert sent, "no replicate thread was found to signal"
    done = [generations_complete(p) for p in out.glob("*/replicate-*/evolution.h5")]
    assert done and max(done) < 1000, done  # stopped, not run to the end and then interrupted
