"""The experiment spec: validation errors name the field, files fail in one line, every field is documented."""

from __future__ import annotations

import math
import typing
from pathlib import Path

import pytest
from pydantic import BaseModel

from bipedga.controller import architecture
from bipedga.errors import BipedgaError
from bipedga.spec import Spec, dump_spec, load_spec, parse_spec, spec_from_text


def _error(data) -> str:
    with pytest.raises(BipedgaError) as info:
        parse_spec(data, source="t.yaml")
    msg = str(info.value)
    assert "\n" not in msg, msg
    return msg


# -- field errors ---------------------------------------------------------------------


@pytest.mark.parametrize("data, path", [
    ({"ga": {"populaton": 8}}, "ga.populaton"),
    ({"episode": {"stpes": 8}}, "episode.stpes"),
    ({"bodyy": {}}, "bodyy"),
    ({"body": {"radius_range": [0.1, 0.2], "colour": "red"}}, "body.colour"),
])
def test_unknown_keys_are_refused_by_path(data, path):
    msg = _error(data)
    assert msg.startswith("t.yaml: "), msg
    assert path in msg and "unknown field" in msg, msg


@pytest.mark.parametrize("data, path", [
    ({"ga": {"population": "many"}}, "ga.population"),
    ({"ga": {"population": 8.5}}, "ga.population"),
    ({"episode": {"steps": [100]}}, "episode.steps"),
    ({"physics": {"gravity": "down"}}, "physics.gravity"),
    ({"body": {"knee_range": 0.5}}, "body.knee_range"),
    ({"controller": "centralised"}, "controller"),
    ({"record": {"champion_trajectories": "some"}}, "record.champion_trajectories"),
    ({"run": {"executor": "slurm"}}, "run.executor"),
    ({"ga": 5}, "ga"),
])
def test_wrong_types_are_refused_by_path(data, path):
    msg = _error(data)
    assert f": {path}: " in msg, msg


@pytest.mark.parametrize("data, path", [
    ({"ga": {"population": 2}}, "ga.population"),
    ({"ga": {"generations": 0}}, "ga.generations"),
    ({"ga": {"keep_fraction": 1.5}}, "ga.keep_fraction"),
    ({"ga": {"decimals": -1}}, "ga.decimals"),
    ({"episode": {"steps": 0}}, "episode.steps"),
    ({"episode": {"max_yaw": 0}}, "episode.max_yaw"),
    ({"physics": {"time_step": 0.5}}, "physics.time_step"),
    ({"physics": {"time_step": 0}}, "physics.time_step"),
    ({"physics": {"gravity": -9.8}}, "physics.gravity"),
    ({"physics": {"restitution": 2}}, "physics.restitution"),
    ({"actuator": {"max_torque": 0}}, "actuator.max_torque"),
    ({"body": {"segment_length": -1}}, "body.segment_length"),
    ({"run": {"replicates": 0}}, "run.replicates"),
    ({"run": {"workers": -1}}, "run.workers"),
    ({"name": ""}, "name"),
])
def test_out_of_range_values_are_refused_by_path(data, path):
    msg = _error(data)
    assert f": {path}: " in msg, msg


@pytest.mark.parametrize("data, words", [
    ({"body": {"hip_pitch_range": [0.5, -0.5]}}, ("body", "hip_pitch_range")),
    ({"body": {"radius_range": [-0.1, 0.1]}}, ("body", "radius_range")),
    ({"body": {"knee_height": 0.3}}, ("body", "knee_height")),
    ({"ga": {"keep_fraction": 0.6, "crossover_fraction": 0.4}}, ("ga", "keep_fraction + crossover_fraction")),
    ({"episode": {"sensor_noise_redraw": True}}, ("episode", "sensor_noise_redraw", "sensor_noise above 0")),
])
def test_cross_field_rules_name_their_section_and_fields(data, words):
    msg = _error(data)
    for w in words:
        assert w in msg, msg


def test_several_errors_report_the_first_and_count_the_rest():
    msg = _error({"ga": {"population": 1, "generations": 0}})
    assert "ga.population" in msg and "(and 1 more)" in msg, msg


def test_a_spec_must_be_a_mapping():
    assert "mapping" in _error([1, 2, 3])
    assert "mapping" in _error("decoupled")


def test_defaults_are_the_papers_numbers():
    s = parse_spec({})
    assert s.controller.value == "decoupled"
    assert (s.ga.population, s.ga.generations, s.ga.n_keep, s.ga.n_crossover, s.ga.n_mutants) == (200, 300, 100, 50, 50)
    assert s.ga.tournament_size == 3 and s.ga.mutations_per_genome == 7 and s.ga.decimals == 2
    assert s.episode.steps == 2000 and s.episode.max_yaw == 0.9 and s.episode.initial_command_steps == 10
    assert s.physics.time_step == 0.008 and s.physics.gravity == 9.8 and s.actuator.kp == 3.0
    assert s.body.hip_pitch_range == (-math.pi / 7, math.pi / 7)
    assert s.body.hip_roll_range == (-math.pi / 12, math.pi / 12)
    assert s.body.knee_range == (-math.pi / 2, 0.0)
    assert s.body.radius_range == (0.04, 0.16) and s.body.mass_range == (0.1, 0.4)
    assert s.run.replicates == 6


def test_with_overrides_revalidates():
    s = parse_spec({"ga": {"population": 8}})
    t = s.with_overrides(ga={"generations": 7}, run={"workers": 3})
    assert (t.ga.population, t.ga.generations, t.run.workers) == (8, 7, 3)
    with pytest.raises(BipedgaError, match="ga.population"):
        s.with_overrides(ga={"population": 1})


def test_dump_and_reparse_round_trip(make_spec):
    s = make_spec(controller="coupled", body={"hip_roll_range": [-0.2, 0.3]}, episode={"fall_height": 1.0})
    assert spec_from_text(dump_spec(s)) == s


def test_science_hash_ignores_where_evaluations_run_only():
    base = parse_spec({})
    assert base.science_hash() == base.with_overrides(run={"workers": 7, "chunk_size": 3}).science_hash()
    assert base.science_hash() == base.with_overrides(name="other").science_hash()
    assert base.science_hash() != base.with_overrides(run={"seed": 1}).science_hash()
    assert base.science_hash() != base.with_overrides(episode={"steps": 10}).science_hash()


# -- spec files -----------------------------------------------------------------------


def _file_error(path: Path) -> str:
    with pytest.raises(BipedgaError) as info:
        load_spec(path)
    msg = str(info.value)
    assert "\n" not in msg, msg
    assert str(path) in msg, msg
    return msg


def test_load_spec_missing_file(tmp_path):
    assert "not found" in _file_error(tmp_path / "nope.yaml")


def test_load_spec_directory(tmp_path):
    assert "directory" in _file_error(tmp_path)


@pytest.mark.parametrize("text", ["", "   \n\n\t\n"])
def test_load_spec_empty_file(tmp_path, text):
    p = tmp_path / "empty.yaml"
    p.write_text(text)
    assert "empty" in _file_error(p)


def test_load_spec_binary_file(tmp_path):
    p = tmp_path / "blob.yaml"
    p.write_bytes(bytes(range(256)) * 4)
    assert "not a text file" in _file_error(p)


@pytest.mark.parametrize("text, line", [("ga:\n  population: [1, 2\n", None), ("a: b\n\tc: d\n", 2),
                                        ("ga: {population: 8\n", None)])
def test_load_spec_not_yaml(tmp_path, text, line):
    p = tmp_path / "bad.yaml"
    p.write_text(text)
    msg = _file_error(p)
    assert "not valid YAML" in msg
    if line is not None:
        assert f"line {line}" in msg


def test_load_spec_yaml_that_is_not_a_mapping(tmp_path):
    p = tmp_path / "list.yaml"
    p.write_text("- decoupled\n- 200\n")
    assert "mapping" in _file_error(p)


def test_load_spec_field_error_names_file_and_field(tmp_path):
    p = tmp_path / "typo.yaml"
    p.write_text("ga:\n  population: 8\n  generatons: 3\n")
    msg = _file_error(p)
    assert "ga.generatons" in msg and "unknown field" in msg


# -- documentation --------------------------------------------------------------------


def _walk_fields(model: type[BaseModel], prefix: str = ""):
    for name, field in model.model_fields.items():
        yield prefix + name, field
        ann = field.annotation
        for t in (ann, *typing.get_args(ann)):
            if isinstance(t, type) and issubclass(t, BaseModel):
                yield from _walk_fields(t, prefix + name + ".")


def test_every_field_has_a_description():
    fields = list(_walk_fields(Spec))
    # All nine sections and their settings are walked, not only the top level.
    assert len(fields) > 50
    assert {"body.knee_range", "ga.population", "episode.max_yaw", "run.seed", "record.champion_trajectories"} <= {n for n, _ in fields}
    missing = [n for n, f in fields if not (f.description and f.description.strip())]
    assert not missing, f"fields without a description: {missing}"


# -- shipped experiments --------------------------------------------------------------


def _experiments(repo: Path) -> list[Path]:
    # experiments/sweeps/ holds sweep files, not specs (tests/test_sweep.py validates them).
    return sorted(p for p in (repo / "experiments").rglob("*.yaml") if "sweeps" not in p.relative_to(repo).parts)


def test_every_shipped_experiment_validates(repo):
    files = _experiments(repo)
    assert {"decoupled.yaml", "global_sensing.yaml", "smoke.yaml"} <= {f.name for f in files}
    for f in files:
        s = load_spec(f)
        assert architecture(s.controller).genome_length > 0
        assert spec_from_text(dump_spec(s)) == s


@pytest.mark.parametrize("name, controller", [("decoupled", "decoupled"), ("global_sensing", "global_sensing")])
def test_paper_scale_experiments(repo, name, controller):
    s = load_spec(repo / "experiments" / f"{name}.yaml")
    assert s.controller.value == controller
    assert (s.ga.population, s.ga.generations, s.run.replicates, s.episode.steps) == (200, 300, 6, 2000)
    assert (s.ga.n_keep, s.ga.n_crossover, s.ga.n_mutants) == (100, 50, 50)


def test_reference_table_keeps_small_defaults():
    """A default far below 1e-6 (the solver's residual threshold, 1e-7) prints as itself, not as 0.0,
    and π/7 still prints to six significant digits."""
    from bipedga.spec import reference_table

    rows = {line.split(" | ")[0].strip("| `"): line.split(" | ")[1] for line in reference_table().splitlines()[2:]}
    assert rows["physics.solver_residual_threshold"] == "`1e-07`"
    assert rows["body.hip_pitch_range"] == "`[-0.448799, 0.448799]`"
