"""compare and robustness on small runs made here: real evolutions, real re-runs, real statistics."""

from __future__ import annotations

import csv
import shutil
import subprocess
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest
from scipy.stats import mannwhitneyu

from bipedga import compare as cp
from bipedga import evolve
from bipedga import robustness as rb
from bipedga.errors import BipedgaError
from bipedga.executor import InlineExecutor, LocalExecutor
from bipedga.plots import FIGURES, plot_run
from bipedga.replay import load_champion
from bipedga.report import build_report
from bipedga.rundir import load_run


@pytest.fixture(scope="module")
def two_conditions(tmp_path_factory, make_spec) -> tuple[Path, Path]:
    """Decoupled and global sensing, 3 replicates each: population 8, 3 generations, 200-step episodes."""
    root = tmp_path_factory.mktemp("conditions")
    dirs = []
    for controller in ("decoupled", "global_sensing"):
        spec = make_spec(name=controller, controller=controller, episode={"steps": 200},
                         run={"replicates": 3, "workers": 0, "seed": 18})  # a seed whose decoupled champion stays up 300 steps
        path = root / controller
        evolve.prepare_run_dir(path, spec)
        evolve.evolve(spec, path, InlineExecutor())
        dirs.append(path)
    return dirs[0], dirs[1]


def test_condition_values_are_the_replicates_champions(two_conditions):
    cond = cp.load_condition(two_conditions[0], steps=300)
    assert cond.replicates == 3 and cond.name == "decoupled"
    best = [load_champion(two_conditions[0] / f"replicate-{r:02d}" / "best.h5")[0].fitness for r in range(3)]
    np.testing.assert_array_equal(cond.values["final_fitness"], best)
    assert set(cond.values) == set(cp.METRICS)
    assert all(len(v) == 3 for v in cond.values.values())


def test_report_and_compare_read_a_directory_of_champion_files_as_its_run(two_conditions, tmp_path):
    """results/ keeps finished runs as champion files only (replicate-NN/best.h5 and spec.yaml): report
    and compare give the same numbers from those as from the run; plot draws all but the fitness curves."""
    light = []
    for run in two_conditions:
        d = tmp_path / run.name
        for rep in sorted(run.glob("replicate-*")):
            (d / rep.name).mkdir(parents=True)
            shutil.copy(rep / "best.h5", d / rep.name / "best.h5")
        shutil.copy(run / "spec.yaml", d / "spec.yaml")
        light.append(d)
    for full, kept in zip(two_conditions, light):
        a, b = cp.load_condition(full, steps=300), cp.load_condition(kept, steps=300)
        assert (a.stable, a.replicates) == (b.stable, b.replicates)
        assert all(np.array_equal(a.values[m], b.values[m], equal_nan=True) for m in cp.METRICS)
    assert [dict(r.rows()) for r in build_report(list(two_conditions), steps=300)] == \
        [dict(r.rows()) for r in build_report(light, steps=300)]
    with pytest.raises(BipedgaError, match="evolution.h5"):
        load_run(light[0])
    figures = plot_run(light[0], tmp_path / "figs", steps=300)  # all but the fitness curves
    assert [p.stem for p in figures] == [f for f in FIGURES if f != "fitness"]
    assert all(iio.imread(p).ndim == 3 for p in figures)


def test_pair_test_matches_scipy_and_effect_size_has_the_right_sign():
    a = cp.Condition("a", Path("a"), {m: np.array([3.0, 4.0, 5.0, 6.0]) for m in cp.METRICS}, 0, 4)
    b = cp.Condition("b", Path("b"), {m: np.array([0.0, 1.0, 2.0, 2.5]) for m in cp.METRICS}, 0, 4)
    t = cp.pair_test("distance", a, b)
    ref = mannwhitneyu([3, 4, 5, 6], [0, 1, 2, 2.5], alternative="two-sided")
    assert (t.u, t.p) == (float(ref.statistic), float(ref.pvalue))
    assert t.effect == 1.0  # every A above every B
    assert cp.pair_test("distance", b, a).effect == -1.0
    same = cp.pair_test("distance", a, a)
    assert same.effect == 0.0 and same.p == 1.0


def test_compare_command_writes_tables_and_figure(two_conditions, tmp_path, bipedga_exe):
    out = tmp_path / "cmp"
    res = subprocess.run([str(bipedga_exe), "compare", *map(str, two_conditions), "--steps", "300", "--out", str(out)],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert "Mann-Whitney" in res.stdout
    rows = list(csv.DictReader((out / "compare.csv").read_text().splitlines()))
    assert {r["metric"] for r in rows} == set(cp.METRICS)
    assert all(r["a"] == "decoupled" and r["b"] == "global_sensing" for r in rows)
    assert "| decoupled |" in (out / "compare.md").read_text()
    assert (out / "compare.png").stat().st_size > 10_000


def test_compare_needs_two_runs(two_conditions, bipedga_exe):
    res = subprocess.run([str(bipedga_exe), "compare", str(two_conditions[0])], capture_output=True, text=True, timeout=60)
    assert res.returncode == 1
    assert "at least two run directories" in res.stderr
    assert "Traceback" not in res.stderr


RESULTS = Path(__file__).resolve().parents[1] / "results" / "decoupled"


@pytest.fixture(scope="module")
def walker_and_faller(tmp_path_factory) -> Path:
    """A run of two shipped champions: results/decoupled replicate 0 walks 5000 steps, replicate 5 falls at step 2463."""
    d = tmp_path_factory.mktemp("mixed")
    for i, rep in enumerate(("replicate-00", "replicate-05")):
        (d / f"replicate-{i:02d}").mkdir()
        shutil.copy(RESULTS / rep / "best.h5", d / f"replicate-{i:02d}" / "best.h5")
    shutil.copy(RESULTS / "spec.yaml", d / "spec.yaml")
    return d


def test_walkers_only_measures_the_walkers_and_counts_every_replicate(walker_and_faller):
    every = cp.load_condition(walker_and_faller, steps=3000)
    walkers = cp.load_condition(walker_and_faller, steps=3000, walkers_only=True)
    assert (every.stable, every.replicates) == (walkers.stable, walkers.replicates) == (1, 2)
    assert all(len(v) == 2 for v in every.values.values())
    assert all(len(v) == 1 for v in walkers.values.values())
    walker = int(np.argmax(every.values["distance"]))  # the walker goes further than the faller
    assert every.values["distance"][walker] > 10.0
    for m in cp.METRICS:
        np.testing.assert_array_equal(walkers.values[m], every.values[m][[walker]])
    drift = walkers.values["drift_per_distance"][0]
    assert 0.0 <= drift < 1.0  # sideways drift per ul forward of a walker


def test_compare_command_labels_conditions_and_says_walkers_only(walker_and_faller, two_conditions, tmp_path, bipedga_exe):
    out = tmp_path / "cmp"
    res = subprocess.run([str(bipedga_exe), "compare", str(walker_and_faller), str(two_conditions[0]), "--steps", "300",
                          "--walkers-only", "--label", "shipped", "--label", "tiny", "--out", str(out)],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    text = (out / "compare.md").read_text()
    assert "| shipped | 2 |" in text and "| tiny | 3 |" in text
    assert "on the stable walkers" in text
    bad = subprocess.run([str(bipedga_exe), "compare", str(walker_and_faller), str(two_conditions[0]), "--label", "one"],
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 1 and "--label given 1 times for 2 run directories" in bad.stderr
    assert "Traceback" not in bad.stderr


def test_robustness_trials_are_deterministic_and_disturb_as_asked(two_conditions, make_spec):
    champ, spec = load_champion(two_conditions[0] / "best.h5")
    trials = rb.make_trials(spec, steps=400, trials=3, seed=4)
    again = rb.make_trials(spec, steps=400, trials=3, seed=4)
    assert [t.disturbance for t in trials] == [t.disturbance for t in again]
    other = rb.make_trials(spec, steps=400, trials=3, seed=5)
    assert [t.disturbance for t in trials] != [t.disturbance for t in other]
    pushes = [t for t in trials if t.test == "lateral_push" and t.level > 0]
    for t in pushes:
        (step, force), = t.disturbance.pushes.items()
        assert 125 <= step < 400  # after the first second, within the run
        assert force[0] == 0.0 and abs(force[1]) * spec.physics.time_step == pytest.approx(t.level)
    assert sum(t.test == "slope" for t in trials) == len(rb.DEFAULT_LEVELS["slope"])  # one trial per slope


def test_robustness_is_identical_inline_and_on_workers_and_hard_pushes_topple(two_conditions):
    champ, spec = load_champion(two_conditions[0] / "best.h5")
    levels = {"frontal_push": (0.0, 400.0), "sensor_noise": (0.0, 0.1)}
    inline = rb.robustness(spec, champ.genome, InlineExecutor(), steps=300, trials=2, seed=1, levels=levels)
    pool = LocalExecutor(2)
    try:
        pooled = rb.robustness(spec, champ.genome, pool, steps=300, trials=2, seed=1, levels=levels)
    finally:
        pool.close()
    assert [(r.test, r.level, r.survived, r.mean_distance) for r in inline] == \
           [(r.test, r.level, r.survived, r.mean_distance) for r in pooled]
    by = {(r.test, r.level): r for r in inline}
    assert by[("frontal_push", 0.0)].survived == 2  # the tiny run's champion survives 300 undisturbed steps
    assert by[("frontal_push", 400.0)].survived == 0  # a shove of 400 um ul/s (about 57 ul/s) topples it
    assert [r.walking for r in inline] == [r.walking for r in pooled]


def test_robustness_tells_walking_on_from_surviving_by_standing(two_conditions):
    """A trial walks on only if it completes and still passes the stable-walker test: a shipped
    walker does undisturbed; the tiny run's champion completes 300 steps without walking."""
    levels = {"frontal_push": (0.0,)}
    walker, spec = load_champion(RESULTS / "replicate-00" / "best.h5")
    row = rb.robustness(spec, walker.genome, InlineExecutor(), steps=2000, trials=1, levels=levels)[0]
    assert (row.survived, row.walking) == (1, 1)
    tiny, tiny_spec = load_champion(two_conditions[0] / "best.h5")
    row = rb.robustness(tiny_spec, tiny.genome, InlineExecutor(), steps=300, trials=1, levels=levels)[0]
    assert (row.survived, row.walking) == (1, 0)


def test_robustness_command_writes_csv_and_figure(two_conditions, tmp_path, bipedga_exe):
    out = tmp_path / "rob"
    res = subprocess.run([str(bipedga_exe), "robustness", str(two_conditions[0] / "best.h5"), "--steps", "200",
                          "--trials", "1", "--workers", "0", "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    rows = list(csv.DictReader((out / "robustness.csv").read_text().splitlines()))
    assert {r["test"] for r in rows} == set(rb.TESTS)
    assert all(0.0 <= float(r["fraction"]) <= 1.0 for r in rows)
    assert all(0 <= int(r["walking"]) <= int(r["survived"]) for r in rows)
    assert (out / "robustness.png").stat().st_size > 10_000
