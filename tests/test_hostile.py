"""Hostile and careless input (issue 15), through the installed `bipedga` command: each is refused with exit 1,
one line naming the problem, no traceback, and nothing written; nothing legitimate is refused."""

from __future__ import annotations

import hashlib
import shutil
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

from bipedga import episode, limits, store
from bipedga.spec import load_spec, spec_from_text
from tests.cli_checks import refused, run_cli  # the shared CLI runner and one-line refusal check


def snapshot(root: Path) -> dict[str, tuple[str, int]]:
    return {str(p.relative_to(root)): (hashlib.sha256(p.read_bytes()).hexdigest(), p.stat().st_mtime_ns)
            for p in sorted(root.rglob("*")) if p.is_file()}


SMALL = "name: small\nepisode: {steps: 40}\nga: {population: 4, generations: 2}\nrun: {replicates: 1, workers: 0}\n"


def refused_everywhere(exe: Path, tmp_path: Path, spec: Path, *words: object) -> str:
    """`validate` and `evolve` both refuse the spec; evolve creates no run directory."""
    refused(run_cli(exe, "validate", spec), spec, *words)
    out = tmp_path / "run"
    line = refused(run_cli(exe, "evolve", spec, "--out", out), *words)
    assert not out.exists()
    return line


# -- strict YAML ------------------------------------------------------------------------


@pytest.mark.parametrize("text, words", [
    ("name: x\ncontroller: decoupled\nga: {population: 8}\ncontroller: coupled\n",
     ["duplicate key 'controller'", "lines 2 and 4"]),
    ("name: x\nga:\n  population: 8\n  generations: 3\n  population: 9\n", ["duplicate key 'ga.population'", "lines 3 and 5"]),
    ("name: x\nrun: {seed: 1, workers: 0, seed: 2}\n", ["duplicate key 'run.seed'", "lines 2 and 2"]),
    ("name: x\nga: {}\nga: {}\n", ["duplicate key 'ga'", "lines 2 and 3"]),
], ids=["top-level", "nested", "flow", "section"])
def test_duplicate_keys(tmp_path, bipedga_exe, text, words):
    spec = tmp_path / "dup.yaml"
    spec.write_text(text)
    refused_everywhere(bipedga_exe, tmp_path, spec, *words)


def _alias_bomb(levels: int = 9) -> str:
    lines = ['a0: &a0 ["lol","lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
    for i in range(1, levels):
        lines.append(f"a{i}: &a{i} [" + ",".join([f"*a{i - 1}"] * 10) + "]")
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("text", [
    _alias_bomb(),  # about 400 bytes expanding to 10^9 strings
    "name: x\nga: &g {population: 8}\n",  # an anchor alone
    "name: &n x\nepisode: {fitness: *n}\n",
    "base: &b {steps: 40}\nepisode:\n  <<: *b\n",  # a merge key through an alias
], ids=["bomb", "anchor", "alias", "merge"])
def test_anchors_and_aliases_are_refused_at_once(tmp_path, bipedga_exe, text):
    assert len(text) < 1000
    spec = tmp_path / "alias.yaml"
    spec.write_text(text)
    t0 = time.perf_counter()
    refused_everywhere(bipedga_exe, tmp_path, spec, "anchors and aliases", "line ")
    assert time.perf_counter() - t0 < 60


@pytest.mark.parametrize("text", [
    "name: x\nga: " + "[" * 40 + "]" * 40 + "\n",
    "name: x\n" + "".join("  " * i + f"k{i}:\n" for i in range(40)) + "  " * 40 + "v: 1\n",
    "[" * 200_000 + "]" * 200_000,  # PyYAML's composer would recurse 200 000 levels
], ids=["flow", "block", "very-deep"])
def test_deep_nesting(tmp_path, bipedga_exe, text):
    spec = tmp_path / "deep.yaml"
    spec.write_text(text)
    refused_everywhere(bipedga_exe, tmp_path, spec, "nested more than 32 levels")


@pytest.mark.parametrize("value", ["9" * 5000, "-" + "1" * 4301, "0x" + "f" * 5000])
def test_huge_integer(tmp_path, bipedga_exe, value):
    spec = tmp_path / "int.yaml"
    spec.write_text(f"name: x\nga:\n  population: {value}\n")
    refused_everywhere(bipedga_exe, tmp_path, spec, "integer of", "digits at line 3", "at most 4300")


def test_integer_too_big_for_its_field_is_named_shortly(tmp_path, bipedga_exe):
    spec = tmp_path / "int.yaml"
    spec.write_text(f"name: x\nga:\n  population: {'9' * 4000}\n")
    line = refused_everywhere(bipedga_exe, tmp_path, spec, "ga.population", "less than or equal to 100000")
    assert len(line) < 300


def test_file_over_one_mib(tmp_path, bipedga_exe):
    spec = tmp_path / "big.yaml"
    spec.write_text(SMALL + ("# padding\n" * 110_000))  # valid YAML, 1.1 MB
    refused_everywhere(bipedga_exe, tmp_path, spec, "1 MiB")


def test_dev_zero_is_refused_fast(bipedga_exe):
    if not Path("/dev/zero").exists():
        pytest.skip("no /dev/zero")
    t0 = time.perf_counter()
    refused(run_cli(bipedga_exe, "validate", "/dev/zero"), "/dev/zero", "1 MiB")
    assert time.perf_counter() - t0 < 30


def test_stored_spec_is_read_with_the_same_rules():
    from bipedga.errors import BipedgaError

    for text, words in [("name: x\nname: y\n", "duplicate key 'name'"), (_alias_bomb(), "anchors and aliases"),
                        ("x: 1\n" + "#" * 2**20, "1 MiB")]:
        with pytest.raises(BipedgaError, match=words):
            spec_from_text(text, source="f.h5")


# -- count bounds -----------------------------------------------------------------------


@pytest.mark.parametrize("section, field, value, bound", [
    ("ga", "population", 10**8, 100000),
    ("ga", "generations", 10**6, 100000),
    ("episode", "steps", 10**7, 1000000),
    ("run", "replicates", 10**4, 1000),
    ("run", "workers", 5000, 1024),
    ("run", "seed", 2**63, 2**63 - 1),
])
def test_counts_have_upper_bounds(tmp_path, bipedga_exe, section, field, value, bound):
    spec = tmp_path / "huge.yaml"
    spec.write_text(f"name: x\n{section}:\n  {field}: {value}\n")
    refused_everywhere(bipedga_exe, tmp_path, spec, f"{section}.{field}", f"less than or equal to {bound}", value)


@pytest.mark.parametrize("args, words", [
    (["evolve", "SPEC", "--workers", "5000"], ["--workers", "1024"]),
    (["evolve", "SPEC", "--generations", "1000000"], ["--generations", "100000"]),
    (["evolve", "SPEC", "--replicates", "100000"], ["--replicates", "1000"]),
    (["evolve", "SPEC", "--seed", str(2**63)], ["--seed", 2**63 - 1]),
    (["replay", "CHAMP", "--steps", "10000000"], ["--steps", "1000000"]),
    (["replay", "CHAMP", "--video", "OUT/v.mp4", "--size", "100000x100000"], ["video size", "8192"]),
    (["robustness", "CHAMP", "--trials", "1000000"], ["--trials", "1000"]),
    (["robustness", "CHAMP", "--steps", "10000000"], ["--steps", "1000000"]),
    (["robustness", "CHAMP", "--workers", "100000"], ["--workers", "1024"]),
    (["report", "RUN", "--steps", "10000000"], ["--steps", "1000000"]),
    (["compare", "RUN", "RUN", "--steps", "10000000"], ["--steps", "1000000"]),
    (["plot", "RUN", "--steps", "10000000"], ["--steps", "1000000"]),
])
def test_cli_counts_have_upper_bounds(tmp_path, bipedga_exe, small_run, args, words):
    run = tmp_path / "run"
    shutil.copytree(small_run, run)
    spec = tmp_path / "small.yaml"
    spec.write_text(SMALL)
    out = tmp_path / "out"
    subst = {"SPEC": spec, "CHAMP": run / "best.h5", "RUN": run, "OUT/v.mp4": out / "v.mp4"}
    before = snapshot(run)
    extra = ["--out", out] if args[0] == "evolve" else []
    refused(run_cli(bipedga_exe, *[subst.get(a, a) for a in args], *extra), *words)
    assert not out.exists()
    assert snapshot(run) == before


# -- resources --------------------------------------------------------------------------


def test_run_too_big_for_the_disk(tmp_path, bipedga_exe):
    # Within every bound, yet 27 TiB of generation data: more than any disk this runs on.
    spec = tmp_path / "huge.yaml"
    spec.write_text("name: x\nga: {population: 100000, generations: 100000}\nrun: {workers: 0}\n")
    out = tmp_path / "run"
    t0 = time.perf_counter()
    refused(run_cli(bipedga_exe, "evolve", spec, "--out", out), out, "TiB", "ga.population 100000",
            "ga.generations 100000", "free")
    assert not out.exists() and time.perf_counter() - t0 < 30


def test_run_too_big_for_memory(tmp_path, bipedga_exe):
    # 1024 local workers each recording a million-step trajectory: hundreds of GiB.
    spec = tmp_path / "huge.yaml"
    spec.write_text("name: x\nepisode: {steps: 1000000}\nrun: {workers: 1024, replicates: 1}\nga: {generations: 1}\n")
    out = tmp_path / "run"
    refused(run_cli(bipedga_exe, "evolve", spec, "--out", out), "of memory", "GiB", "episode.steps 1000000",
            "run.workers 1024", "available")
    assert not out.exists()


def test_the_memory_estimate_counts_every_replicate_evolving_at_once():
    """evolve runs two replicates per worker at once in the main process (executor.replicates_at_once):
    its memory estimate holds them all, and one when evaluations run in the main process."""
    from bipedga.spec import Spec

    def terms(**run) -> dict[str, limits.Term]:
        return {t.what: t for t in limits.estimate(Spec().with_overrides(run=run)).memory}

    one, twelve, inline = terms(replicates=1), terms(replicates=12), terms(replicates=12, workers=0)
    assert twelve["genomes and fitness"].nbytes == 4 * one["genomes and fitness"].nbytes  # 2 workers: 4 at once
    assert twelve["tournaments"].nbytes == 4 * one["tournaments"].nbytes
    assert twelve["trajectories"].nbytes > one["trajectories"].nbytes
    assert "run.replicates" in twelve["genomes and fitness"].fields
    assert inline["genomes and fitness"].nbytes == one["genomes and fitness"].nbytes


def test_refused_overwrite_leaves_the_existing_run(tmp_path, bipedga_exe, small_run):
    run = tmp_path / "run"
    shutil.copytree(small_run, run)
    before = snapshot(run)
    spec = tmp_path / "huge.yaml"
    spec.write_text("name: x\nga: {population: 100000, generations: 100000}\nrun: {workers: 0}\n")
    refused(run_cli(bipedga_exe, "evolve", spec, "--out", run, "--overwrite"), "free")
    assert snapshot(run) == before


def test_full_disk_refuses_a_small_run(tmp_path, monkeypatch, capfd, repo):
    """A disk that is really full cannot be had in a test: the free-space query alone is replaced."""
    from bipedga import cli

    monkeypatch.setattr(limits, "free_disk", lambda path: 10_000)
    out = tmp_path / "run"
    monkeypatch.setattr(sys, "argv", ["bipedga", "evolve", str(repo / "experiments" / "smoke.yaml"), "--out", str(out)])
    with pytest.raises(SystemExit) as info:
        cli.run()
    err = capfd.readouterr().err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert info.value.code == 1 and len(lines) == 1 and "Traceback" not in err, err
    assert "9.8 KiB is free" in lines[0] and "run.replicates" in lines[0], lines[0]
    assert not out.exists()


def test_trajectory_estimate_matches_a_recorded_one(make_spec, random_genome):
    for controller in ("decoupled", "global_sensing", "monolithic", "coupled"):
        spec = make_spec(controller=controller, episode={"steps": 30})
        r = episode.evaluate(spec, random_genome(controller), record=True)
        recorded = sum(np.asarray(v).nbytes for v in r.trajectory.values())
        assert recorded == limits.trajectory_bytes(spec, steps=r.steps), controller


def test_committed_experiments_pass_the_resource_check(repo, tmp_path):
    for path in sorted(p for p in (repo / "experiments").rglob("*.yaml") if "sweeps" not in p.parts):  # sweeps: test_sweep.py
        est = limits.check_resources(load_spec(path), tmp_path / path.stem)
        assert est.disk_bytes < 2**30 and est.memory_bytes < 2**28, path


# -- HDF5 files that claim absurd shapes --------------------------------------------------


@pytest.fixture(scope="module")
def small_run(tmp_path_factory, bipedga_exe):
    spec = tmp_path_factory.mktemp("spec") / "small.yaml"
    spec.write_text(SMALL)
    run = tmp_path_factory.mktemp("runs") / "small"
    res = run_cli(bipedga_exe, "evolve", spec, "--out", run)
    assert res.returncode == 0, res.stderr
    return run


def _replace(f: h5py.File, name: str, shape: tuple[int, ...], dtype: str = "f8") -> None:
    """Make dataset `name` claim `shape` (chunked, never written: the file stays small)."""
    del f[name]
    f.create_dataset(name, shape=shape, dtype=dtype, chunks=(1,) * (len(shape) - 1) + (min(shape[-1], 1024),))


@pytest.mark.parametrize("name, shape, cmd", [
    ("genome", (10**12,), "replay"),
    ("genome", (61,), "replay"),
    ("genome", (60, 60), "replay"),
    ("trajectory/time", (10**10,), "replay"),
    ("trajectory/joint_angle", (40, 10**8), "replay"),
], ids=["huge genome", "one gene too many", "2-d genome", "huge trajectory", "wide trajectory"])
def test_champion_claiming_a_wrong_shape(tmp_path, bipedga_exe, small_run, name, shape, cmd):
    path = tmp_path / "best.h5"
    shutil.copy(small_run / "best.h5", path)
    with h5py.File(path, "a") as f:
        _replace(f, name, shape)
    assert path.stat().st_size < 2**20
    before = snapshot(tmp_path)
    t0 = time.perf_counter()
    refused(run_cli(bipedga_exe, cmd, path), path, name.split("/")[-1], "claims shape", "stored spec allows")
    assert time.perf_counter() - t0 < 60 and snapshot(tmp_path) == before


@pytest.mark.parametrize("name, shape", [
    ("generations/genomes", (2, 10**6, 60)),
    ("generations/genomes", (2, 4, 61)),
    ("generations/fitness", (10**9, 4)),
    ("champions/genome", (2, 10**9)),
], ids=["population", "genome length", "generations", "champion genome"])
def test_evolution_file_claiming_a_wrong_shape(tmp_path, bipedga_exe, small_run, name, shape):
    run = tmp_path / "run"
    shutil.copytree(small_run, run)
    path = run / "replicate-00" / "evolution.h5"
    with h5py.File(path, "a") as f:
        _replace(f, name, shape)
    before = snapshot(run)
    refused(run_cli(bipedga_exe, "plot", run), path, name, "claims shape")
    assert snapshot(run) == before and not (run / "figures").exists()


def test_evolution_file_claiming_more_generations_than_its_spec(tmp_path, bipedga_exe, small_run):
    run = tmp_path / "run"
    shutil.copytree(small_run, run)
    path = run / "replicate-00" / "evolution.h5"
    with h5py.File(path, "a") as f:
        f.attrs.modify("generations_complete", 10**15)
    before = snapshot(run)
    refused(run_cli(bipedga_exe, "plot", run), path, "complete generations")
    assert snapshot(run) == before


# -- nothing legitimate is refused --------------------------------------------------------


def test_committed_specs_and_results_still_load(repo, bipedga_exe):
    specs = (sorted(p for p in (repo / "experiments").rglob("*.yaml") if "sweeps" not in p.parts)
             + sorted((repo / "results").rglob("spec.yaml")))
    assert specs
    for path in specs:
        load_spec(path)
    res = run_cli(bipedga_exe, "validate", repo / "experiments" / "decoupled.yaml")
    assert res.returncode == 0, res.stderr
    for path in sorted((repo / "results").rglob("*.h5")):
        if path.name == "evolution.h5":
            spec_from_text(str(store.read_evolution(path).attrs["spec"]), source=str(path))
        else:
            spec_from_text(store.read_champion(path).spec_text, source=str(path))
