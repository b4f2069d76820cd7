"""The shipped hand-made and found genomes do what their docstrings say, under today's defaults."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from bipedga import analysis, episode, handmade
from bipedga.errors import BipedgaError
from bipedga.spec import Spec, spec_from_text
from bipedga.store import read_champion
from studies.walker_check import check  # the independent walker test of issue 13

REPO = Path(__file__).resolve().parent.parent


def test_the_existence_walker_walks_5000_steps_under_the_defaults():
    """Both walker tests, bipedga's analysis and studies/walker_check.py, on a 5000-step re-run."""
    r = episode.evaluate(Spec(), handmade.existence_walker(), record=True, steps=5000)
    assert r.stop_name == "completed" and r.steps == 5000
    gait = analysis.analyse(r.trajectory, r.stop_name)
    assert gait.stable, gait.unstable_because
    assert gait.distance > 15.0  # ul in 5000 steps: the paper's decoupled mean was 15.6
    assert min(gait.touchdowns) >= 25  # the paper's small, slow steps: 32 and 31 touch-downs in 40 s
    # The hips swing nearer anti-phase than in phase (2.92 rad apart).
    assert abs(gait.phase_difference - np.pi) < np.pi / 2
    ok, facts = check(r.trajectory, r.stop_name, 5000)
    assert ok, facts


def test_the_existence_walker_file_holds_the_same_genome_and_the_default_spec():
    champ = read_champion(REPO / "results" / "existence" / "walker.h5", with_trajectory=False)
    assert np.array_equal(champ.genome, handmade.existence_walker())
    assert spec_from_text(champ.spec_text).science_hash() == Spec(name="existence").science_hash()
    assert episode.evaluate(Spec(), champ.genome).fitness == champ.fitness


def test_genes_are_what_the_paper_s_ga_can_hold():
    g = handmade.existence_walker()
    assert g.shape == (60,) and np.all(np.abs(g) <= 1.0) and np.array_equal(g, np.round(g, 2))


def test_constraint_solver_is_set_at_every_build_silently(capfd, monkeypatch):
    """physics.constraint_solver reaches the engine (an MLCP solver moves the walker differently), a
    kept world that switches solvers gives each episode bit for bit as a fresh process would (a
    reset brings back the engine's default solver, which the world must know), and PyBullet's
    'switched solver' lines never reach the terminal."""
    from bipedga import sim

    monkeypatch.setattr(sim, "RESET_EVERY", 1)  # a reset between most of these builds
    genome = handmade.existence_walker()
    si, pgs = Spec(), Spec().with_overrides(physics={"constraint_solver": "mlcp_pgs"})
    runs = [episode.evaluate(spec, genome, steps=400) for spec in (si, pgs, si, pgs, pgs, pgs)]
    outcomes = [(r.fitness, r.steps, r.stop_reason) for r in runs]
    assert outcomes[0] != outcomes[1]
    assert outcomes[2] == outcomes[0] and outcomes[3] == outcomes[4] == outcomes[5] == outcomes[1]
    assert "solver" not in "".join(capfd.readouterr())


def test_solver_residual_threshold_is_set_at_every_build():
    """physics.solver_residual_threshold reaches the engine (a loose one changes the walker's motion)
    and is set again at every world build: an episode after one at a loose threshold, in the same kept
    world, is bit for bit the episode of the default, PyBullet's 1e-7 (explicitly set, as before it was
    a field: the stored existence walker replays)."""
    genome = handmade.existence_walker()
    default = episode.evaluate(Spec(), genome, steps=600)
    loose = episode.evaluate(Spec().with_overrides(physics={"solver_residual_threshold": 1.0}), genome, steps=600)
    again = episode.evaluate(Spec(), genome, steps=600)
    assert loose.fitness != default.fitness
    assert (again.fitness, again.steps, again.stop_reason) == (default.fitness, default.steps, default.stop_reason)


def test_survival_twins_are_small_perturbations_of_the_re_run():
    """studies/perturbed_twins.py's twins differ from the unperturbed re-run, and only by a trace at first:
    the fraction of twins that walk measures a gait's sensitivity, not a different world."""
    from studies.perturbed_twins import survival, twin_spec

    spec, genome = Spec(), handmade.existence_walker()
    own = episode.evaluate(spec, genome, record=True, steps=300).trajectory["waist_position"]
    twins = [episode.evaluate(twin_spec(spec, 1e-9, s), genome, record=True, steps=300).trajectory["waist_position"]
             for s in (1, 2)]
    gaps = [float(np.abs(np.asarray(t) - np.asarray(own)).max()) for t in twins]
    assert all(0.0 < g < 1e-5 for g in gaps), gaps
    assert not np.array_equal(twins[0], twins[1])  # each twin has its own noise stream
    walks_unperturbed, walks, lengths = survival(spec, genome, 600, 2, 1e-9)
    assert len(walks) == len(lengths) == 2 and all(0 < n <= 600 for n in lengths)
    assert walks_unperturbed == check(episode.evaluate(spec, genome, record=True, steps=600).trajectory, "completed", 600)[0]


def test_divergence_open_loop_twins_start_together_and_part():
    """studies/twin_divergence.py's open-loop twins: the same walk twice is the same walk, and a 1e-9
    nudge of one hip target at step 50 leaves a gap that is tiny at first and then grows."""
    from studies.twin_divergence import OPEN_LOOP_GAITS, open_loop_walk

    spec, gait = Spec().with_overrides(actuator={"max_torque": 75.0}), OPEN_LOOP_GAITS[0]
    a, again, nudged = (open_loop_walk(spec, gait, eps, 700) for eps in (0.0, 0.0, 1e-9))
    assert np.array_equal(a, again)
    gap = np.linalg.norm(a - nudged, axis=1)
    assert not gap[:50].any() and 0 < gap[100] < 1e-8
    assert gap[699] > 100 * gap[100]


def test_relabel_renames_a_run_without_touching_its_results(tmp_path):
    """studies/relabel_run.py rewrites only the spec name: the genome, the stored evaluation and the
    science hash stay; a damaged champion file stops it before anything is written."""
    from studies.relabel_run import main as relabel

    run = tmp_path / "run"
    (run / "replicate-00").mkdir(parents=True)
    shutil.copy(REPO / "results" / "decoupled" / "spec.yaml", run / "spec.yaml")
    shutil.copy(REPO / "results" / "decoupled" / "replicate-00" / "best.h5", run / "replicate-00" / "best.h5")
    before = read_champion(run / "replicate-00" / "best.h5")
    assert relabel([str(run), "renamed"]) == 0
    after = read_champion(run / "replicate-00" / "best.h5")
    assert spec_from_text(after.spec_text).name == "renamed" and (run / "spec.yaml").read_text().startswith("name: renamed")
    assert spec_from_text(after.spec_text).science_hash() == spec_from_text(before.spec_text).science_hash()
    assert np.array_equal(after.genome, before.genome) and after.fitness == before.fitness
    # results/ keeps no trajectories (re-made on demand); a relabel must not add or drop one
    assert (after.trajectory is None) == (before.trajectory is None)
    assert all(np.array_equal(after.trajectory[k], before.trajectory[k]) for k in (before.trajectory or {}))
    (run / "replicate-01").mkdir()
    (run / "replicate-01" / "best.h5").write_bytes(b"not HDF5")
    spec_text = (run / "spec.yaml").read_text()
    with pytest.raises(BipedgaError, match="best.h5"):
        relabel([str(run), "again"])
    assert (run / "spec.yaml").read_text() == spec_text
    assert spec_from_text(read_champion(run / "replicate-00" / "best.h5").spec_text).name == "renamed"
