"""Reading a sweep file: its grid (or list of points) over a base spec, resolved into one spec per point.

Pure: nothing here runs an episode or writes a file. `load_sweep` checks every field it is asked
to vary, builds each point's spec and its directory name, and, for a pinned sweep, refuses a
point that no longer resolves to the spec stored for it (naming the first setting that differs).
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from bipedga.errors import BipedgaError
from bipedga.evolve import EXECUTION_FIELDS, spec_difference
from bipedga.spec import (
    Spec,
    load_spec,
    parse_spec,
    read_yaml_file,
    with_legacy_fields,
    yaml_values,
)

FORMAT = "bipedga-sweep"  # the manifest (sweep.json) a sweep directory keeps
MAX_POINTS = 10_000  # a bigger grid is almost surely a typo (a list where a range was meant), not a screen
#: Not sweepable: the seed (every point uses the same seeds, common random numbers, so that
#: differences between points come from their settings), the name (set per point here), and
#: the settings of where evaluations run, which never change results.
UNSWEEPABLE = frozenset({"run.seed", "name"}) | EXECUTION_FIELDS
MAX_NAME = 150  # characters of a point's directory name before it is shortened with a hash
#: A point's directory name: what point_name writes (any other character becomes '_'), one plain directory
#: inside the sweep directory. Names read back from a sweep.json are held to it too.
POINT_DIR = re.compile(r"[A-Za-z0-9_][A-Za-z0-9._,=+-]*")


class SweepFile(BaseModel):
    """A sweep file (YAML): the experiment, the grid of settings to try, and what is shared by every point."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    base: str | None = Field(None, description="A spec file the points start from, relative to the sweep file.")
    spec: dict[str, Any] | None = Field(None, description="Inline spec fields the points start from (instead of base).")
    grid: dict[str, list[Any]] | None = Field(None, min_length=1, description="Dotted spec field -> values to try; the points are the product of the lists.")
    points: list[dict[str, Any]] | None = Field(None, min_length=1, description="Instead of grid: the points themselves, each a mapping of dotted spec field -> value; a field a point leaves out keeps the base's value, and {} is the base itself (a control inside the sweep). For screening one setting at a time.")
    overrides: dict[str, Any] = Field(default_factory=dict, description="Nested spec fields set for every point (e.g. a screening budget).")
    rerun_steps: int = Field(5000, ge=1, description="Steps each replicate's champion is re-run before it is classed (the paper re-ran for 5000).")
    pinned: bool = Field(False, description="The base (base: or spec:) is a resolved spec with every field written out, so no change of defaults can move it: a field it lacks (one added since) takes its legacy value (spec.LEGACY_VALUES), as a stored spec does, and one without a legacy value is refused.")
    specs: str | None = Field(None, description="A folder, relative to the sweep file, with the resolved spec each point ran (POINT.yaml): the sweep refuses to run a point that resolves to anything else, naming the first setting that differs, unless it is run under today's defaults on purpose (--todays-defaults).")

    @model_validator(mode="after")
    def _one_start(self) -> SweepFile:
        if (self.base is None) == (self.spec is None):
            raise ValueError("give either base: (a spec file) or spec: (inline spec fields), not both or neither")
        if (self.grid is None) == (self.points is None):
            raise ValueError("give either grid: (fields -> values, crossed) or points: (a list of settings), not both or neither")
        return self


@dataclass(frozen=True)
class Point:
    """One grid point: its values by dotted field, its directory name and its validated spec."""

    values: dict[str, Any]
    name: str
    spec: Spec
    set: tuple[str, ...] | None = None  # a points: sweep's point: the fields it sets (the rest are the base's)


@dataclass(frozen=True)
class Sweep:
    source: Path
    fields: list[str]
    points: list[Point]
    rerun_steps: int
    pinned: bool = False  # its base is a resolved spec with every field written out
    specs: Path | None = None  # the folder of the resolved specs its points must match (specs:)

    def manifest(self) -> dict[str, Any]:
        """What a resumed sweep must match: every point's values, name and science hash, and the re-run length."""
        return {"format": FORMAT, "format_version": 1, "fields": self.fields, "rerun_steps": self.rerun_steps,
                "points": [{"name": p.name, "values": p.values, "spec_name": p.spec.name,
                            "spec_hash": p.spec.science_hash(), "replicates": p.spec.run.replicates}
                           | ({} if p.set is None else {"set": list(p.set)}) for p in self.points]}


# -- the sweep file ---------------------------------------------------------------------------------
def deep_update(base: dict, extra: dict) -> dict:
    """`base` with `extra`'s nested mappings merged into it, key by key (in place)."""
    for k, v in extra.items():
        if isinstance(v, dict) and isinstance(base.get(k), dict):
            deep_update(base[k], v)
        else:
            base[k] = v
    return base


def _check_field(name: str, source: str) -> None:
    """Refuse a grid field that is not a leaf spec field, or one a sweep must not vary."""
    parts = name.split(".")
    known = False
    if len(parts) == 1 and parts[0] in Spec.model_fields:
        annotation = Spec.model_fields[parts[0]].annotation
        known = not (isinstance(annotation, type) and issubclass(annotation, BaseModel))
    elif len(parts) == 2 and parts[0] in Spec.model_fields:
        section = Spec.model_fields[parts[0]].annotation
        known = isinstance(section, type) and issubclass(section, BaseModel) and parts[1] in section.model_fields
    if not known:
        raise BipedgaError(f"{source}: grid field {name!r} is not a spec field (dotted, e.g. actuator.max_torque)")
    if name in UNSWEEPABLE:
        why = ("every point uses the same seeds" if name == "run.seed" else
               "each point is named from its values" if name == "name" else "it says where evaluations run, never what results are")
        raise BipedgaError(f"{source}: grid field {name!r} cannot be swept ({why})")


def _set_field(data: dict, name: str, value: Any) -> None:
    *section, key = name.split(".")
    (data.setdefault(section[0], {}) if section else data)[key] = copy.deepcopy(value)


def _resolved(spec: Spec, name: str) -> Any:
    """A field's value as the spec holds it, in JSON form (tuples as lists)."""
    data: Any = spec.model_dump(mode="json")
    for part in name.split("."):
        data = data[part]
    return data


def value_text(value: Any) -> str:
    """A value as a point's name shows it: 30, 0.5, -0.2618,0.2618, true, decoupled."""
    if isinstance(value, (list, tuple)):
        return ",".join(value_text(v) for v in value)
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, float) and value.is_integer() and abs(value) < 1e15:
        return str(int(value))  # 30, not 30.0: the resolved spec holds every number of a float field as a float
    return str(value)


def show_value(value: Any) -> str:
    """A swept value in a table or figure: 30, [-0.2618, 0.2618], decoupled."""
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(show_value(v) for v in value) + "]"
    return value_text(value)


def point_name(values: dict[str, Any]) -> str:
    """The directory name of a point: FIELD=VALUE__FIELD=VALUE, safe as a file name on any system."""
    name = "__".join(f"{k}={value_text(v)}" for k, v in values.items())
    name = re.sub(r"[^A-Za-z0-9._,=+-]", "_", name)
    if len(name) > MAX_NAME:
        name = name[: MAX_NAME - 9] + "-" + hashlib.sha256(name.encode()).hexdigest()[:8]
    return name


def check_point_dir(name: Any, source: str) -> str:
    """`name` if it is one plain directory name inside the sweep directory (POINT_DIR, at most MAX_NAME), else refuse it."""
    if not isinstance(name, str) or len(name) > MAX_NAME or not POINT_DIR.fullmatch(name):
        raise BipedgaError(f"{source}: point directory {name!r} is not a plain directory name inside the sweep "
                           f"(letters, digits and ._,=+-, at most {MAX_NAME} characters, not starting with '.')")
    return name


def _parse_set(option: str) -> tuple[str, list[Any]]:
    name, sep, text = option.partition("=")
    if not sep or not name.strip():
        raise BipedgaError(f"--set {option!r}: expected FIELD=V1,V2,... (e.g. actuator.max_torque=30,45,60)")
    return name.strip(), yaml_values(text, f"--set {name.strip()}")


def _validation_message(exc: ValidationError) -> str:
    err = exc.errors()[0]
    where = ".".join(str(p) for p in err["loc"]) or "(top level)"
    msg = "unknown field" if err["type"] == "extra_forbidden" else err["msg"].removeprefix("Value error, ")
    got = err.get("input")
    shown = "" if isinstance(got, dict) or err["type"] in ("missing", "value_error") else f", got {got!r}"
    return f"{where}: {msg}{shown}"


def load_sweep(path: str | Path, sets: Sequence[str] = (), execution: dict[str, Any] | None = None,
               todays_defaults: bool = False) -> Sweep:
    """Read a sweep file, add or replace grid axes from `--set FIELD=V1,V2` options, apply `execution`
    (run settings of where evaluations run) to every point, and validate every point's spec; unless
    `todays_defaults`, refuse a point that does not match its stored spec (the file's specs: folder)."""
    path = Path(path)
    data = read_yaml_file(path, "sweep")
    if not isinstance(data, dict):
        raise BipedgaError(f"{path}: a sweep file must be a YAML mapping (base/spec, grid, overrides, rerun_steps)")
    data = dict(data)
    if sets and data.get("points") is not None:
        raise BipedgaError(f"{path}: --set adds a grid axis, and this sweep file lists its points (points:); add the setting to them")
    if sets:
        grid = dict(data.get("grid") or {}) if isinstance(data.get("grid") or {}, dict) else {}
        for option in sets:
            name, values = _parse_set(option)
            grid[name] = values
        data["grid"] = grid
    try:
        sweep = SweepFile.model_validate(data)
    except ValidationError as exc:
        raise BipedgaError(f"{path}: {_validation_message(exc)}") from None

    if sweep.base is not None:
        base_path = path.parent / sweep.base
        if not base_path.is_file():
            raise BipedgaError(f"{base_path}: base spec file not found (base: in {path})")
        start = (pinned_spec(read_yaml_file(base_path, "spec"), str(base_path)) if sweep.pinned
                 else load_spec(base_path, origin="file"))
    else:
        start = (pinned_spec(copy.deepcopy(sweep.spec), f"{path}: spec") if sweep.pinned
                 else parse_spec(copy.deepcopy(sweep.spec), source=f"{path}: spec", origin="file"))
    base = start.model_dump(mode="json")
    if not isinstance(sweep.overrides, dict):
        raise BipedgaError(f"{path}: overrides must be a mapping of spec sections")
    base = deep_update(base, copy.deepcopy(sweep.overrides))
    base_spec = parse_spec(base, source=f"{path}: overrides", origin="file")
    if execution:  # the command line's, applied once the file's own settings have passed the rules for files
        base["run"].update({k: v for k, v in execution.items() if v is not None})
        base_spec = parse_spec(base, source="options")

    stored = None if sweep.specs is None else path.parent / sweep.specs
    if sweep.points is not None:
        listed = Sweep(path, *_listed_points(sweep.points, base, base_spec, str(path)), sweep.rerun_steps, sweep.pinned, stored)
        return listed if stored is None or todays_defaults else check_stored_specs(listed)
    fields = list(sweep.grid)
    for name in fields:
        _check_field(name, str(path))
        if not sweep.grid[name]:
            raise BipedgaError(f"{path}: grid field {name!r} has an empty list of values")
    n = math.prod(len(v) for v in sweep.grid.values())
    if n > MAX_POINTS:
        raise BipedgaError(f"{path}: the grid has {n} points, more than {MAX_POINTS} "
                           f"({' x '.join(f'{len(sweep.grid[k])} {k}' for k in fields)})")

    points: list[Point] = []
    seen: dict[str, dict[str, int]] = {k: {} for k in fields}  # field -> resolved value (JSON) -> its index in the list
    names: dict[str, str] = {}
    for index in itertools.product(*(range(len(sweep.grid[k])) for k in fields)):
        written = {k: sweep.grid[k][i] for k, i in zip(fields, index)}
        label = ", ".join(f"{k}={value_text(v)}" for k, v in written.items())
        spec = _point_spec(base, base_spec.name, written, label, f"{path}: point {label}")
        values = {k: _resolved(spec, k) for k in fields}
        for k, i in zip(fields, index):
            j = seen[k].setdefault(json.dumps(values[k]), i)
            if j != i:  # two entries that validate to one value (30 and 30.0, or written twice)
                raise BipedgaError(f"{path}: grid field {k!r} lists the same value twice "
                                   f"({value_text(sweep.grid[k][j])} and {value_text(sweep.grid[k][i])})")
        name = check_point_dir(point_name(values), f"{path}: point {label}")
        if name in names:
            raise BipedgaError(f"{path}: points {names[name]} and {label} would share the directory {name!r}")
        names[name] = label
        points.append(Point(values, name, spec))
    crossed = Sweep(path, fields, points, sweep.rerun_steps, sweep.pinned, stored)
    return crossed if stored is None or todays_defaults else check_stored_specs(crossed)


def pinned_spec(data: Any, source: str) -> Spec:
    """A pinned sweep's base: a resolved spec whose every field is written out, or (a field added since it
    was written) has a legacy value, so that nothing in it is left to today's defaults."""
    data = with_legacy_fields(data)
    if isinstance(data, dict):
        missing = [name for name in Spec.model_fields if name not in data]
        for name, info in Spec.model_fields.items():
            if isinstance(info.annotation, type) and issubclass(info.annotation, BaseModel) and isinstance(data.get(name), dict):
                missing += [f"{name}.{key}" for key in info.annotation.model_fields if key not in data[name]]
        if missing:
            more = f" (and {len(missing) - 1} more)" if len(missing) > 1 else ""
            raise BipedgaError(f"{source}: pinned: true, but {missing[0]}{more} is not written out and has no legacy "
                               "value (spec.LEGACY_VALUES): a pinned base is a resolved spec (bipedga.spec.dump_spec)")
    return parse_spec(data, source=source, origin="file")  # a file: its name an identifier, no scheduler


def check_stored_specs(sweep: Sweep) -> Sweep:
    """`sweep`, once every point resolves to the spec stored for it (sweep.specs / POINT.yaml, read as a
    stored spec, its missing fields at their legacy values); else refuse, naming the first setting that differs."""
    folder = Path(sweep.specs or ".")
    if sweep.specs is None or not folder.is_dir():
        raise BipedgaError(f"{folder}: no folder of stored specs (specs: in {sweep.source})")
    why = "pass --todays-defaults to run it under today's code and defaults on purpose"
    for p in sweep.points:
        path = folder / f"{p.name}.yaml"
        if not path.is_file():
            raise BipedgaError(f"{sweep.source}: point {p.name} has no stored spec ({path} missing); {why}")
        stored = parse_spec(with_legacy_fields(read_yaml_file(path, "spec")), source=str(path))
        diff = spec_difference(stored, p.spec, ignore=EXECUTION_FIELDS | {"name"})
        if diff is not None:
            raise BipedgaError(f"{sweep.source}: point {p.name} no longer resolves to its stored spec {path} ({diff}); {why}")
    return sweep


def _point_spec(base: dict, base_name: str, written: dict[str, Any], label: str, source: str) -> Spec:
    """The base (resolved, as JSON) with one point's dotted fields set, named for them, validated."""
    spec_data = copy.deepcopy(base)
    for k, v in written.items():
        _set_field(spec_data, k, v)
    spec_data["name"] = f"{base_name} [{label}]"
    return parse_spec(spec_data, source=source)


def _listed_points(listed: list[dict[str, Any]], base: dict, base_spec: Spec, source: str) -> tuple[list[str], list[Point]]:
    """A `points:` sweep's fields (every field any point sets, in the order they first appear) and points.

    Each point's values hold every field, resolved (a field it leaves out shows the base's value),
    so the tables line up; its directory is named from the fields it sets ("base" for {})."""
    if len(listed) > MAX_POINTS:
        raise BipedgaError(f"{source}: {len(listed)} points, more than {MAX_POINTS}")
    fields = list(dict.fromkeys(k for written in listed for k in written))
    for name in fields:
        _check_field(name, source)
    points: list[Point] = []
    seen: dict[str, int] = {}
    for i, written in enumerate(listed):
        label = ", ".join(f"{k}={value_text(v)}" for k, v in written.items()) or "base"
        spec = _point_spec(base, base_spec.name, written, label, f"{source}: point {i + 1} ({label})")
        values = {k: _resolved(spec, k) for k in fields}
        j = seen.setdefault(json.dumps(values), i)
        if j != i:  # e.g. {physics.friction: 1.0} next to {}, when the base's friction is 1
            raise BipedgaError(f"{source}: points {j + 1} and {i + 1} are the same setting ({label})")
        name = check_point_dir(point_name({k: values[k] for k in written}) if written else "base", f"{source}: point {i + 1}")
        points.append(Point(values, name, spec, tuple(written)))
    names = [p.name for p in points]
    for i, name in enumerate(names):
        if names.index(name) != i:
            raise BipedgaError(f"{source}: points {names.index(name) + 1} and {i + 1} would share the directory {name!r}")
    return fields, points


# -- the sweep directory ------------------------------------------------------------------------------
