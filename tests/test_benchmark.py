"""The throughput benchmark runs and reports consistent figures (its numbers are not judged here:
speed is measured by `make bench` on an idle machine, not by tests)."""

from __future__ import annotations

import json
import math
import subprocess
import sys


def test_quick_benchmark_reports_every_figure_consistently(repo):
    res = subprocess.run([sys.executable, "-m", "benchmarks.throughput", "--quick", "--json", "--no-dask"],
                         capture_output=True, text=True, timeout=300, cwd=repo)
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    rates = ["physics_steps_per_s", "episode_steps_per_s", "evolve_evals_per_s_1_worker",
             "evolve_evals_per_s_2_workers", "setup_s_per_eval", "rss_mb_after_200", "rss_mb_after_2000",
             "read_floor_steps_per_s", "python_loop_steps_per_s", "physics_us_per_step",
             "physics_previous_defaults_us_per_step", "paper_table_hours", "paper_table_mean_steps",
             "paper_table_steps_per_s_2_workers"]
    ratios = ["episode_vs_physics", "speedup_2_workers", "setup_fraction", "rss_growth_mb", "read_floor_vs_physics",
              "python_loop_vs_physics", "physics_vs_previous_defaults", "paper_table_share_simulated"]
    for key in rates + ratios:
        assert isinstance(out[key], float) and math.isfinite(out[key]), key
    for key in rates:
        assert out[key] > 0, key
    assert out["evolve_evals_per_s_dask"] is None and out["dask_vs_local"] is None  # --no-dask
    # The ratios are those of the figures beside them, not measured separately.
    assert out["episode_vs_physics"] == out["episode_steps_per_s"] / out["physics_steps_per_s"]
    assert out["speedup_2_workers"] == out["evolve_evals_per_s_2_workers"] / out["evolve_evals_per_s_1_worker"]
    assert out["rss_growth_mb"] == out["rss_mb_after_2000"] - out["rss_mb_after_200"]
    assert out["read_floor_vs_physics"] == out["read_floor_steps_per_s"] / out["physics_steps_per_s"]
    assert out["python_loop_vs_physics"] == out["python_loop_steps_per_s"] / out["physics_steps_per_s"]
    assert out["compiled_loop"] is True  # every episode runs the compiled loop
    assert out["physics_vs_previous_defaults"] == out["physics_us_per_step"] / out["physics_previous_defaults_us_per_step"]
    # The paper's table: 2 conditions x 6 replicates x 300 generations x 200 genomes, the simulated share of them.
    assert 0 < out["paper_table_share_simulated"] <= 1 and 1 <= out["paper_table_mean_steps"] <= 2000
    assert out["paper_table_hours"] == (2 * 6 * 300 * 200 * out["paper_table_share_simulated"] * out["paper_table_mean_steps"]
                                        / out["paper_table_steps_per_s_2_workers"] / 3600)
    assert "short run" in out["paper_table_source"]  # no converged run given: the output says so
    assert out["setup_fraction"] == out["setup_s_per_eval"] / (2000 / out["episode_steps_per_s"])
