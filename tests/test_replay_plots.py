"""Replay, video, figures and the results table on a tiny run made here."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest
from typer.testing import CliRunner

from bipedga import evolve, store
from bipedga import replay as rp
from bipedga.cli import app
from bipedga.errors import BipedgaError
from bipedga.executor import InlineExecutor
from bipedga.plots import FIGURES, plot_run
from bipedga.report import build_report, write_report


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory, make_spec) -> Path:
    """A two-replicate run: population 8, 3 generations, 200-step episodes, evaluated in this process."""
    spec = make_spec(name="tiny", episode={"steps": 200}, run={"replicates": 2, "workers": 0, "seed": 5})
    path = tmp_path_factory.mktemp("runs") / "tiny"
    evolve.prepare_run_dir(path, spec)
    evolve.evolve(spec, path, InlineExecutor())
    return path


@pytest.fixture
def no_display(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)


def test_replay_reproduces_the_stored_fitness_exactly(run_dir):
    champ = store.read_champion(run_dir / "best.h5")
    rep = rp.replay(run_dir / "best.h5")
    assert rep.result.fitness == champ.fitness  # bit for bit, not approximately
    assert (rep.result.steps, rep.result.stop_reason) == (champ.steps, champ.stop_reason)
    assert rep.checked_steps == 200 and rep.analysis.steps == champ.steps


def test_longer_replay_writes_a_trajectory_that_checks_itself(run_dir, tmp_path):
    rep = rp.replay(run_dir / "replicate-01" / "best.h5", steps=260)
    assert rep.spec.episode.steps == 260 and rep.result.steps <= 260
    out = tmp_path / "traj.h5"
    rp.write_trajectory(rep, out)
    again = rp.replay(out)  # its embedded spec says 260 steps, so this re-checks the long run
    assert again.result.fitness == rep.result.fitness
    stored = store.read_champion(out)
    assert np.array_equal(stored.trajectory["waist_position"], rep.result.trajectory["waist_position"])


def test_a_fitness_mismatch_is_an_error_with_a_nonzero_exit(run_dir, tmp_path, bipedga_exe):
    champ = store.read_champion(run_dir / "best.h5")
    bad = tmp_path / "tampered.h5"
    store.write_champion(bad, replace(champ, fitness=champ.fitness + 1e-12))
    with pytest.raises(BipedgaError, match="gave fitness"):
        rp.replay(bad)
    done = subprocess.run([str(bipedga_exe), "replay", str(bad)], check=False, capture_output=True, text=True, timeout=120)
    assert done.returncode == 1
    assert "not bit-for-bit" in done.stderr and len(done.stderr.strip().splitlines()) == 1


def test_replay_command_prints_the_summary(run_dir, tmp_path):
    out = tmp_path / "long.h5"
    result = CliRunner().invoke(app, ["replay", str(run_dir / "best.h5"), "--steps", "250", "--out", str(out)],
                                terminal_width=200)
    assert result.exit_code == 0, result.output
    for word in ("reproduces the stored fitness", "distance", "stopped", "footsteps", "heading", "hip phase"):
        assert word in result.output
    assert out.is_file()


def test_gui_without_a_display_says_so(run_dir, no_display, monkeypatch):
    monkeypatch.setattr(sys, "platform", "linux")
    with pytest.raises(BipedgaError, match="DISPLAY is not set"):
        rp.replay(run_dir / "best.h5", gui=True)


@pytest.mark.parametrize("suffix", [".mp4", ".gif"])
def test_short_video_is_rendered_headless(run_dir, tmp_path, no_display, suffix):
    path = tmp_path / f"walk{suffix}"
    rep = rp.replay(run_dir / "best.h5", steps=60, video=rp.VideoOptions(path, width=96, height=64))
    assert path.stat().st_size > 0
    frames = iio.imread(path)
    # Real time at 30 fps with dt = 0.008 s: a frame every 4th step.
    assert rep.frames == len(frames) == -(-rep.result.steps // 4)
    assert frames.shape[1:] == (64, 96, 3) and frames.std() > 0


def test_bad_video_options_are_refused(run_dir, tmp_path):
    with pytest.raises(BipedgaError, match=".mp4 or .gif"):
        rp.replay(run_dir / "best.h5", video=rp.VideoOptions(tmp_path / "walk.avi"))
    with pytest.raises(BipedgaError, match="even"):
        rp.replay(run_dir / "best.h5", video=rp.VideoOptions(tmp_path / "walk.mp4", width=101))


def test_plot_writes_every_figure(run_dir, tmp_path):
    written = plot_run(run_dir, tmp_path / "figs")
    assert [p.stem for p in written] == list(FIGURES)
    for p in written:
        assert p.stat().st_size > 1000
        assert iio.imread(p).ndim == 3


def test_plot_command_with_replayed_champions_and_svg(run_dir, tmp_path):
    result = CliRunner().invoke(app, ["plot", str(run_dir), "--out", str(tmp_path), "--format", "svg", "--steps", "240"])
    assert result.exit_code == 0, result.output
    assert sorted(p.stem for p in tmp_path.glob("*.svg")) == sorted(FIGURES)


def test_plot_on_an_empty_or_broken_run_says_so(tmp_path, bipedga_exe):
    with pytest.raises(BipedgaError, match="no runs found"):
        plot_run(tmp_path)
    with pytest.raises(BipedgaError, match="no such run directory"):
        plot_run(tmp_path / "missing")
    broken = tmp_path / "broken"
    (broken / "replicate-00").mkdir(parents=True)
    (broken / "replicate-00" / "evolution.h5").write_bytes(b"not an HDF5 file at all")
    with pytest.raises(BipedgaError, match="evolution.h5"):
        plot_run(broken)
    done = subprocess.run([str(bipedga_exe), "plot", str(tmp_path)], check=False, capture_output=True, text=True, timeout=120)
    assert done.returncode == 1 and "no runs found" in done.stderr
    result = CliRunner().invoke(app, ["plot", str(tmp_path), "--format", "jpg"])
    assert isinstance(result.exception, BipedgaError) and "--format" in str(result.exception)


def test_report_table_markdown_and_csv(run_dir, tmp_path):
    reports = build_report([run_dir], steps=250)
    rows = dict(reports[0].rows())
    assert rows["replicates"] == "2" and rows["re-run steps"] == "250"
    assert rows["stable walkers"].endswith("of 2")
    files = write_report(reports, tmp_path, paper=True)
    assert [p.name for p in files] == ["report.md", "report.csv", "report-replicates.csv"]
    md = files[0].read_text()
    assert "paper (decoupled)" in md and "24.34" in md and "stable walkers" in md
    assert len(files[2].read_text().strip().splitlines()) == 3  # header + 2 replicates


def test_report_command_with_paper_column(run_dir, tmp_path):
    result = CliRunner().invoke(app, ["report", str(run_dir), "--steps", "220", "--paper", "--out", str(tmp_path)],
                                terminal_width=200)
    assert result.exit_code == 0, result.output
    assert "paper (decoupled)" in result.output and "15.6" in result.output
    assert (tmp_path / "report.csv").is_file()
