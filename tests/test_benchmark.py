"""The throughput benchmark runs and reports consistent figures (its numbers are not judged here:
speed is measured by `make bench` on an idle machine, not by tests)."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest


def test_quick_benchmark_reports_every_figure_consistently(repo):
    res = subprocess.run([sys.executable, "-m", "benchmarks.throughput", "--quick", "--json", "--no-dask"],
                         capture_output=True, text=True, timeout=300, cwd=repo)
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    rates = ["physics_steps_per_s", "episode_steps_per_s", "evolve_evals_per_s_1_worker",
             "evolve_evals_per_s_2_workers", "evolve_evals_per_s_1_worker_first_generations",
             "evolve_evals_per_s_2_workers_first_generations", "setup_s_per_eval", "rss_mb_after_200",
             "rss_mb_after_2000", "read_floor_steps_per_s", "python_loop_steps_per_s", "physics_us_per_step",
             "physics_previous_defaults_us_per_step", "paper_table_hours", "paper_table_replicate_minutes",
             "paper_table_steps_per_generation", "paper_table_s_per_million_steps", "generation_s_1_worker", "serial_s_per_generation",
             "evaluations_per_generation", "longest_episode_s"]
    ratios = ["episode_vs_physics", "speedup_2_workers", "speedup_2_workers_first_generations", "setup_fraction",
              "rss_growth_mb", "read_floor_vs_physics", "python_loop_vs_physics", "physics_vs_previous_defaults",
              "serial_share", "projected_speedup_8_workers", "projected_speedup_32_workers",
              "projected_speedup_128_workers", "parallel_capacity_2_processes", "speedup_2_workers_vs_capacity"]
    for key in rates + ratios:
        assert isinstance(out[key], float) and math.isfinite(out[key]), key
    for key in rates:
        assert out[key] > 0, key
    assert out["evolve_evals_per_s_dask"] is None and out["dask_vs_local"] is None  # --no-dask
    assert out["dask_vs_local_first_generations"] is None
    # The rate ratios are those of the figures beside them, not measured separately; the loop ratios are
    # medians of same-genome pairs, so they lie within what the medians allow but need not equal their quotient.
    assert 0 < out["speedup_2_workers"] < 10  # a median of paired rounds (one round with --quick: their quotient)
    assert out["speedup_2_workers"] == pytest.approx(out["evolve_evals_per_s_2_workers"] / out["evolve_evals_per_s_1_worker"])
    assert out["speedup_2_workers_first_generations"] == (out["evolve_evals_per_s_2_workers_first_generations"]
                                                          / out["evolve_evals_per_s_1_worker_first_generations"])
    assert out["rss_growth_mb"] == out["rss_mb_after_2000"] - out["rss_mb_after_200"]
    assert out["speedup_2_workers_vs_capacity"] == out["speedup_2_workers"] / out["parallel_capacity_2_processes"]
    assert 0 < out["episode_vs_physics"] < 10 and 0 < out["read_floor_vs_physics"] < 10
    assert out["compiled_loop"] is True  # every episode runs the compiled loop
    assert out["physics_vs_previous_defaults"] == out["physics_us_per_step"] / out["physics_previous_defaults_us_per_step"]
    # The serial share and Amdahl's projection follow from the measured generation.
    assert out["serial_share"] == out["serial_s_per_generation"] / out["generation_s_1_worker"]
    assert 0 < out["serial_share"] < 1
    s, t1, longest = out["serial_s_per_generation"], out["generation_s_1_worker"], out["longest_episode_s"]
    for n in (8, 32, 128):
        assert out[f"projected_speedup_{n}_workers"] == t1 / (s + max((t1 - s) / n, longest))
    assert out["projected_speedup_8_workers"] <= out["projected_speedup_32_workers"] <= out["projected_speedup_128_workers"]
    assert "128 workers" in out["projection_limit"]
    # The paper's table: 2 conditions x 6 replicates of a replicate of the committed paper-size run at the measured cost.
    assert out["paper_table_hours"] == pytest.approx(2 * 6 * out["paper_table_replicate_minutes"] / 60)
    assert "converged run results/confirmatory/c1_decoupled" in out["paper_table_source"]
    assert out["setup_fraction"] == out["setup_s_per_eval"] / (2000 / out["episode_steps_per_s"])
    assert out["genomes"] >= 1  # committed champions that run the whole episode were found
    # The converged workload is what `bipedga evolve` runs at once on 2 workers: several replicates.
    assert out["converged_replicates"] == 4


def test_benchmark_genomes_are_champions_that_complete_the_episode_or_it_refuses():
    from benchmarks.workload import bench_genomes
    from bipedga import episode
    from bipedga.spec import Spec

    spec = Spec()
    genomes = bench_genomes(spec, 2)
    assert len(genomes) == 2 and all(episode.evaluate(spec, g).steps == spec.episode.steps for g in genomes)
    # With motors too weak to hold the body up every champion falls, and the benchmark says so instead of timing falls.
    weak = spec.with_overrides(actuator={"max_torque": 0.01})
    with pytest.raises(RuntimeError, match="runs the whole 2000-step episode"):
        bench_genomes(weak, 2)


def test_paper_table_from_a_run_scales_the_measured_generation_by_that_runs_simulated_steps(tmp_path):
    from benchmarks.throughput import _steps_per_generation, paper_table_hours
    from bipedga.evolve import evolve, prepare_run_dir
    from bipedga.executor import InlineExecutor
    from bipedga.spec import parse_spec

    spec = parse_spec({"name": "t", "ga": {"population": 8, "generations": 4}, "episode": {"steps": 60},
                       "run": {"seed": 3, "replicates": 1, "workers": 0}})
    prepare_run_dir(tmp_path / "run", spec)
    evolve(spec, tmp_path / "run", InlineExecutor())
    per_gen = _steps_per_generation(tmp_path / "run" / "replicate-00" / "evolution.h5")
    assert len(per_gen) == 4 and all(0 < x <= 8 * 60 for x in per_gen)
    assert per_gen[0] > 0 and max(per_gen[1:]) < 8 * 60  # generation 0 is all simulated; later, the kept are not
    # 2 s per stand-in generation of 100 steps with 0.5 s serial: 0.015 s per step, plus 0.5 s per generation.
    out = paper_table_hours(2.0, 100.0, 0.5, tmp_path / "run")
    assert out["paper_table_hours"] == pytest.approx(2 * 6 * sum(0.5 + x * 0.015 for x in per_gen) / 3600)
    assert "converged run" in out["paper_table_source"]
