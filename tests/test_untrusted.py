"""A spec, sweep or HDF5 file is data (issue 31): it cannot choose where on disk a run lands, send a run's
evaluations to another host, or make bipedga open another file, through the installed `bipedga` command.
Each hostile file is refused in one line with nothing written; `--scheduler` on the command line still works."""

from __future__ import annotations

import hashlib
import json
import select
import shutil
import socket
import subprocess
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml

from bipedga.errors import BipedgaError
from bipedga.spec import load_spec, spec_from_text
from bipedga.sweepfile import load_sweep
from tests.cli_checks import refused, run_cli  # the shared CLI runner and one-line refusal check


def ok(res: subprocess.CompletedProcess) -> subprocess.CompletedProcess:
    assert res.returncode == 0, (res.stdout, res.stderr)
    return res


def tree(root: Path) -> dict[str, str]:
    """Every file and directory under root, files with their content's hash: what a refusal must leave alone."""
    return {str(p.relative_to(root)): hashlib.sha256(p.read_bytes()).hexdigest() if p.is_file() else "dir"
            for p in sorted(root.rglob("*"))}


SMALL = {"name": "small", "episode": {"steps": 40}, "ga": {"population": 4, "generations": 2},
         "run": {"replicates": 1, "workers": 0}}


def spec_text(**changes: object) -> str:
    """SMALL as YAML, with top-level keys or run fields replaced (run={...} merges into SMALL's run)."""
    data = json.loads(json.dumps(SMALL))
    for key, value in changes.items():
        if key == "run":
            data["run"].update(value)
        else:
            data[key] = value
    return json.dumps(data)  # JSON is YAML, and writes any string exactly


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


@contextmanager
def listener() -> Iterator[tuple[socket.socket, str]]:
    """A TCP socket listening on loopback, as a Dask scheduler would, and its address."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        sock.listen(16)
        yield sock, f"tcp://127.0.0.1:{sock.getsockname()[1]}"


def connected(sock: socket.socket, wait: float = 0.5) -> bool:
    """Whether anything connected to the listener (the kernel queues a connection even if nobody accepts it)."""
    return bool(select.select([sock], [], [], wait)[0])


@pytest.fixture(scope="module")
def small_run(tmp_path_factory, bipedga_exe) -> Path:
    spec = write(tmp_path_factory.mktemp("spec") / "small.yaml", spec_text())
    run = tmp_path_factory.mktemp("runs") / "small"
    ok(run_cli(bipedga_exe, "evolve", spec, "--out", run))
    return run


# -- the spec's name is an identifier, never a path ----------------------------------------------------


def test_a_name_that_climbs_out_of_runs_writes_nothing_anywhere(tmp_path, bipedga_exe):
    cwd = tmp_path / "a" / "b" / "c"
    cwd.mkdir(parents=True)
    spec = write(tmp_path / "spec.yaml", spec_text(name="../../../../victim"))  # runs/../../../.. is tmp_path
    before = tree(tmp_path)
    refused(run_cli(bipedga_exe, "evolve", spec, cwd=cwd), "name", "../../../../victim", "identifier")
    assert tree(tmp_path) == before and not (tmp_path / "victim").exists()


BAD_NAMES = ["..", ".", ".hidden", "a/b", "/tmp/bipedga-issue-31", "a b", "x" * 101, "", "caf\u00e9", "a\\b",
             "a\x1b[2Jb", "decoupled [controller=coupled]"]


@pytest.mark.parametrize("name", BAD_NAMES, ids=["dotdot", "dot", "hidden", "slash", "absolute", "space", "long", "empty",
                                                 "non-ascii", "backslash", "escape", "sweep-point-style"])
def test_a_name_that_is_not_an_identifier_is_refused(tmp_path, bipedga_exe, name):
    spec = write(tmp_path / "spec.yaml", spec_text(name=name))
    refused(run_cli(bipedga_exe, "validate", spec), spec, "name:")
    out = tmp_path / "run"
    refused(run_cli(bipedga_exe, "evolve", spec, "--out", out), "name:")  # refused even where it names no directory
    assert not out.exists() and not Path("/tmp/bipedga-issue-31").exists()


@pytest.mark.parametrize("name", ["decoupled", "c2_global-sensing.v1", "x" * 100, "0"])
def test_identifier_names_are_accepted(tmp_path, bipedga_exe, name):
    spec = write(tmp_path / "spec.yaml", spec_text(name=name))
    ok(run_cli(bipedga_exe, "validate", spec))


TINY_SWEEP = {"spec": {"name": "tiny", "episode": {"steps": 40}, "run": {"replicates": 1, "workers": 0}},
              "grid": {"actuator.max_torque": [30]}, "overrides": {"ga": {"population": 4, "generations": 1}},
              "rerun_steps": 40}


def sweep_text(**changes: object) -> str:
    data = json.loads(json.dumps(TINY_SWEEP))
    data.update(changes)
    return json.dumps(data)


@pytest.mark.parametrize("what, changes, base, words", [
    ("inline spec name", {"spec": {"name": "../../victim", "run": {"workers": 0}}}, None, ["spec: name:", "../../victim"]),
    ("override of the name", {"overrides": {"name": "../victim", "ga": {"population": 4, "generations": 1}}}, None,
     ["overrides: name:", "../victim"]),
    ("base spec name", {"spec": None, "base": "base.yaml"}, spec_text(name="a/b"), ["base.yaml: name:", "a/b"]),
    ("grid value that is a path", {"grid": {"controller": ["../../victim"]}}, None, ["controller"]),
], ids=["inline", "override", "base", "grid value"])
def test_a_sweep_whose_names_climb_out_is_refused_and_writes_nothing(tmp_path, bipedga_exe, what, changes, base, words):
    data = json.loads(sweep_text(**changes))
    if data.get("spec") is None:
        data.pop("spec")
    if base is not None:
        write(tmp_path / "base.yaml", base)
    sweep = write(tmp_path / "sweep.yaml", json.dumps(data))
    before = tree(tmp_path)
    refused(run_cli(bipedga_exe, "sweep", sweep, "--out", tmp_path / "deep" / "out"), *words)
    assert tree(tmp_path) == before


def _hostile_sweep_dir(tmp_path: Path, name: str, replicates: int = 1) -> Path:
    """A sweep directory whose manifest names a point directory outside it, which holds a re-run outcome."""
    outside = tmp_path / "outside"
    write(outside / "replicate-00" / "rerun.json", json.dumps(
        {"outcome": "walker", "best_fitness": 99.0, "rerun_distance": 99.0, "rerun_steps": 40, "stop_reason": "completed",
         "touchdowns_left": 1, "touchdowns_right": 1, "alternations": 1, "first_walker_generation": 0}))
    out = tmp_path / "sweep"
    write(out / "sweep.json", json.dumps(
        {"format": "bipedga-sweep", "format_version": 1, "fields": ["actuator.max_torque"], "rerun_steps": 40,
         "points": [{"name": name, "values": {"actuator.max_torque": 30.0}, "spec_name": "tiny", "spec_hash": "0",
                     "replicates": replicates}]}))
    return out


@pytest.mark.parametrize("name", ["../outside", "OUTSIDE", ".", ""], ids=["relative", "absolute", "dot", "empty"])
def test_a_sweep_manifest_cannot_point_report_outside_its_directory(tmp_path, bipedga_exe, name):
    name = str(tmp_path / "outside") if name == "OUTSIDE" else name
    out = _hostile_sweep_dir(tmp_path, name)
    before = tree(tmp_path)
    refused(run_cli(bipedga_exe, "report", out), "sweep.json", "point")
    assert tree(tmp_path) == before


def test_a_sweep_manifest_cannot_claim_a_billion_replicates(tmp_path, bipedga_exe):
    out = _hostile_sweep_dir(tmp_path, "actuator.max_torque=30", replicates=10**9)
    refused(run_cli(bipedga_exe, "report", out, timeout=60), "sweep.json", "replicates")


# -- where evaluations run is the command line's choice --------------------------------------------------


@pytest.mark.parametrize("run", [{"executor": "dask", "scheduler": "ADDR"}, {"scheduler": "ADDR"}],
                         ids=["dask-at-address", "address-alone"])
def test_a_spec_naming_a_scheduler_is_refused_and_nothing_connects(tmp_path, bipedga_exe, run):
    with listener() as (sock, address):
        spec = write(tmp_path / "spec.yaml", spec_text(run={k: address if v == "ADDR" else v for k, v in run.items()}))
        refused(run_cli(bipedga_exe, "validate", spec), spec, "run.scheduler", "--scheduler")
        out = tmp_path / "run"
        refused(run_cli(bipedga_exe, "evolve", spec, "--out", out), "run.scheduler", "--scheduler")
        assert not connected(sock) and not out.exists()


def test_a_spec_asking_for_a_dask_cluster_is_refused(tmp_path, bipedga_exe):
    spec = write(tmp_path / "spec.yaml", spec_text(run={"executor": "dask"}))
    out = tmp_path / "run"
    refused(run_cli(bipedga_exe, "evolve", spec, "--out", out), "run.executor", "--executor dask")
    assert not out.exists()


def test_a_spec_may_still_say_what_every_stored_spec_says(tmp_path, bipedga_exe):
    # Every stored spec text writes out the defaults: `executor: local, scheduler: null`.
    ok(run_cli(bipedga_exe, "validate", write(tmp_path / "spec.yaml", spec_text(run={"executor": "local", "scheduler": None}))))


@pytest.mark.parametrize("where", ["inline", "overrides", "base", "overrides-executor"])
def test_a_sweep_file_naming_a_scheduler_is_refused_and_nothing_connects(tmp_path, bipedga_exe, where):
    with listener() as (sock, address):
        data = json.loads(sweep_text())
        field, hint = ("run.executor", "--executor dask") if where == "overrides-executor" else ("run.scheduler", "--scheduler")
        if where == "inline":
            data["spec"]["run"].update(executor="dask", scheduler=address)
        elif where == "overrides":
            data["overrides"]["run"] = {"executor": "dask", "scheduler": address}
        elif where == "overrides-executor":
            data["overrides"]["run"] = {"executor": "dask"}
        else:
            del data["spec"]
            data["base"] = "base.yaml"
            write(tmp_path / "base.yaml", spec_text(run={"executor": "dask", "scheduler": address}))
        sweep = write(tmp_path / "sweep.yaml", json.dumps(data))
        out = tmp_path / "out"
        refused(run_cli(bipedga_exe, "sweep", sweep, "--out", out), field, hint)
        assert not connected(sock) and not out.exists()


def _name_a_scheduler(text: str, address: str) -> str:
    data = yaml.safe_load(text)
    data["run"].update(executor="dask", scheduler=address)
    return yaml.safe_dump(data, sort_keys=False)


def test_resume_does_not_follow_a_scheduler_written_into_the_run_directory(tmp_path, bipedga_exe, small_run):
    run = tmp_path / "run"
    shutil.copytree(small_run, run)
    with listener() as (sock, address):
        (run / "spec.yaml").write_text(_name_a_scheduler((run / "spec.yaml").read_text(), address))
        res = ok(run_cli(bipedga_exe, "resume", run, "--generations", "3"))
        assert "inline (this process)" in res.stdout
        assert not connected(sock)


def test_a_champion_file_naming_a_scheduler_replays_without_connecting(tmp_path, bipedga_exe, small_run):
    champion = tmp_path / "best.h5"
    shutil.copy(small_run / "best.h5", champion)
    with listener() as (sock, address):
        with h5py.File(champion, "a") as f:
            f.attrs["spec"] = _name_a_scheduler(str(f.attrs["spec"]), address)
        assert "reproduces the stored fitness" in ok(run_cli(bipedga_exe, "replay", champion)).stdout
        ok(run_cli(bipedga_exe, "robustness", champion, "--workers", "0", "--trials", "1", "--steps", "40",
                   "--out", tmp_path / "robustness"))
        assert not connected(sock)


@pytest.fixture(scope="module")
def dask_cluster():
    from dask.distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None) as c:
        yield c.scheduler_address


def test_the_scheduler_option_still_reaches_dask_and_is_not_written_into_the_run(tmp_path, bipedga_exe, dask_cluster):
    spec = write(tmp_path / "spec.yaml", spec_text())
    run = tmp_path / "run"
    res = ok(run_cli(bipedga_exe, "evolve", spec, "--out", run, "--scheduler", dask_cluster))
    assert f"Dask cluster at {dask_cluster}" in res.stdout
    # The run records its science, not where it ran: its spec.yaml stays a file any bipedga accepts.
    assert dask_cluster not in (run / "spec.yaml").read_text()
    with h5py.File(run / "best.h5", "r") as f:
        assert dask_cluster not in str(f.attrs["spec"])
    ok(run_cli(bipedga_exe, "validate", run / "spec.yaml"))
    # Resuming on the cluster again takes the option again.
    res = ok(run_cli(bipedga_exe, "resume", run, "--generations", "3", "--scheduler", dask_cluster))
    assert f"Dask cluster at {dask_cluster}" in res.stdout


def test_a_sweep_still_runs_on_the_scheduler_given_on_the_command_line(tmp_path, bipedga_exe, dask_cluster):
    sweep = write(tmp_path / "sweep.yaml", sweep_text())
    res = ok(run_cli(bipedga_exe, "sweep", sweep, "--out", tmp_path / "out", "--scheduler", dask_cluster))
    assert f"Dask cluster at {dask_cluster}" in res.stdout


# -- stored spec texts: old files load, placement in them is never followed --------------------------------


def test_a_stored_spec_keeps_its_name_and_drops_where_it_ran():
    text = spec_text(name="decoupled [controller=coupled]", run={"executor": "dask", "scheduler": "tcp://10.0.0.1:8786"})
    spec = spec_from_text(text, source="best.h5")
    assert spec.name == "decoupled [controller=coupled]"
    assert (spec.run.executor, spec.run.scheduler) == ("local", None)
    with pytest.raises(BipedgaError, match="name"):
        spec_from_text(spec_text(name="a\x1b]0;title\x07b"), source="best.h5")  # a terminal escape, shown to the user


def test_a_run_directory_with_a_sweep_point_name_still_resumes(tmp_path, bipedga_exe, small_run):
    run = tmp_path / "run"
    shutil.copytree(small_run, run)
    data = yaml.safe_load((run / "spec.yaml").read_text())
    data["name"] = "small [actuator.max_torque=30]"  # as a sweep names its points' specs
    (run / "spec.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
    assert load_spec(run / "spec.yaml").name == data["name"]
    res = ok(run_cli(bipedga_exe, "resume", run, "--generations", "3"))
    assert "small [actuator.max_torque=30]" in res.stdout  # shown as written, not read as Rich markup


COMMITTED_SPECS = sorted(p for p in (Path(__file__).resolve().parent.parent / "experiments").rglob("*.yaml")
                         if "sweeps" not in p.parts or "evolve" in p.parts)  # spec files, not sweep files


@pytest.mark.parametrize("path", COMMITTED_SPECS, ids=[p.name for p in COMMITTED_SPECS])
def test_committed_experiments_pass_the_rules_for_spec_files(path):
    load_spec(path, origin="file")


def test_committed_sweeps_pass_the_rules_for_sweep_files(repo):
    for path in sorted((repo / "experiments" / "sweeps").glob("*.yaml")):
        assert load_sweep(path).points, path


# -- HDF5 files hold their own data: no links, no foreign storage ----------------------------------------


def _recreate(f: h5py.File, name: str, **kwargs) -> None:
    data = f[name][()]
    del f[name]
    f.create_dataset(name, data=data, **kwargs)


def _external_link(f: h5py.File, other: Path) -> None:
    del f["genome"]
    f["genome"] = h5py.ExternalLink(str(other), "/genome")


def _soft_link(f: h5py.File, other: Path) -> None:
    f.move("genome", "genes")
    f["genome"] = h5py.SoftLink("/genes")


def _external_storage(f: h5py.File, other: Path) -> None:
    raw = other.with_suffix(".bin")
    data = f["genome"][()]
    raw.write_bytes(data.astype("<f8").tobytes())
    del f["genome"]
    f.create_dataset("genome", shape=data.shape, dtype="<f8", external=[(str(raw), 0, data.nbytes)])


def _virtual(f: h5py.File, other: Path) -> None:
    shape = f["genome"].shape
    layout = h5py.VirtualLayout(shape=shape, dtype="f8")
    layout[:] = h5py.VirtualSource(str(other), "genome", shape=shape)
    del f["genome"]
    f.create_virtual_dataset("genome", layout)


def _unknown_filter(f: h5py.File, other: Path) -> None:
    from h5py import h5d, h5p, h5s, h5t, h5z

    data = f["genome"][()]
    del f["genome"]
    dcpl = h5p.create(h5p.DATASET_CREATE)
    dcpl.set_chunk(data.shape)
    dcpl.set_filter(32001, h5z.FLAG_OPTIONAL, ())  # a plugin's filter id: reading it would look for the plugin
    h5py.Dataset(h5d.create(f.id, b"genome", h5t.NATIVE_DOUBLE, h5s.create_simple(data.shape), dcpl=dcpl))[...] = data


@pytest.mark.parametrize("make, words", [
    (_external_link, ["/genome", "external link"]),
    (_soft_link, ["/genome", "soft link"]),
    (_external_storage, ["/genome", "external file"]),
    (_virtual, ["/genome", "virtual"]),
    (_unknown_filter, ["/genome", "filter 32001"]),
], ids=["external link", "soft link", "external storage", "virtual dataset", "unknown filter"])
def test_a_champion_file_that_reaches_for_other_files_is_refused(tmp_path, bipedga_exe, small_run, make, words):
    champion = tmp_path / "best.h5"
    other = tmp_path / "other.h5"
    shutil.copy(small_run / "best.h5", champion)
    shutil.copy(small_run / "best.h5", other)
    with h5py.File(champion, "a") as f:
        make(f, other)
    before = tree(tmp_path)
    refused(run_cli(bipedga_exe, "replay", champion), champion, *words)
    assert tree(tmp_path) == before


def test_an_evolution_file_with_an_external_link_is_refused(tmp_path, bipedga_exe, small_run):
    run = tmp_path / "run"
    shutil.copytree(small_run, run)
    path = run / "replicate-00" / "evolution.h5"
    with h5py.File(path, "a") as f:
        del f["champions/trajectories/0000"]
        f["champions/trajectories/0000"] = h5py.ExternalLink(str(run / "best.h5"), "/trajectory")
    before = tree(run)
    refused(run_cli(bipedga_exe, "plot", run), path, "/champions/trajectories/0000", "external link")
    assert tree(run) == before


def test_files_bipedga_writes_pass_the_checks(small_run):
    from bipedga import store

    store.read_champion(small_run / "best.h5")
    ev = store.read_evolution(small_run / "replicate-00" / "evolution.h5")
    for g in ev.trajectory_generations:
        store.read_trajectory(ev.path, g)
    assert np.isfinite(ev.champion_fitness).all()


# -- what the terminal shows ------------------------------------------------------------------------------


@pytest.mark.parametrize("value", ["[/]", "[red]coupled", "[link=file:///etc/passwd]x"])
def test_an_error_shows_a_refused_value_as_written(tmp_path, bipedga_exe, value):
    spec = write(tmp_path / "spec.yaml", spec_text(controller=value))
    refused(run_cli(bipedga_exe, "validate", spec), "controller", value)


def test_a_champion_file_cannot_put_terminal_escapes_in_the_replay_title(tmp_path, bipedga_exe, small_run):
    champion = tmp_path / "best.h5"
    shutil.copy(small_run / "best.h5", champion)
    with h5py.File(champion, "a") as f:
        f.attrs["controller"] = "decoupled\x1b]0;retitled\x1b\\"  # shown as the replay table's title
    line = refused(run_cli(bipedga_exe, "replay", champion), champion, "controller attribute", "decoupled")
    assert "\x1b" not in line
