"""The experiment spec: every setting of a run, declared once, with its default and where it comes from.

Tags in the descriptions follow docs/paper-parameters.md: [P] readable in the paper,
[L] from the same lab's code, [D] decoded from garbled glyphs, [U] unknown, chosen here.
A description says what its field is; why a chosen default is what it is, with its evidence
and date, is in docs/decisions.md (the description links to the entry). docs/spec.md is
generated from these fields: `.venv/bin/python -m studies.spec_reference`.
This module is the only one that imports YAML.
"""

from __future__ import annotations

import hashlib
import math
import os
import re
import sys
from enum import Enum
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, ValidationInfo, field_validator, model_validator
from pydantic_core import PydanticCustomError

from bipedga.errors import BipedgaError


class Controller(str, Enum):
    """The neural architectures bipedga can evolve."""

    decoupled = "decoupled"
    global_sensing = "global_sensing"
    monolithic = "monolithic"
    both_sides = "both_sides"
    coupled = "coupled"


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, use_attribute_docstrings=True)


#: Where a spec's data comes from, which decides what it may hold (docs/untrusted-input.md):
#: "file", a spec or sweep file handed to bipedga; "stored", a spec bipedga wrote and reads back
#: (a run directory's spec.yaml, the text in an HDF5 file); "program", values set by code or by
#: command-line options.
Origin = Literal["file", "stored", "program"]

#: A spec file's name is an identifier: without --out it becomes the run directory runs/NAME.
NAME_PATTERN = re.compile(r"[A-Za-z0-9_-][A-Za-z0-9_.-]*")
MAX_NAME_LENGTH = 100
NAME_RULE = (f"must be an identifier of at most {MAX_NAME_LENGTH} ASCII letters, digits, '_', '-' and '.', "
             "not starting with '.' (without --out the run directory is runs/NAME)")

#: Why a file may not say where evaluations run, and how to say it instead.
_PLACEMENT_RULES = {
    "executor": "a file cannot choose where evaluations run (a Dask cluster takes connections on TCP ports); "
                "choose it on the command line: --executor dask, or --scheduler tcp://HOST:PORT",
    "scheduler": "a file cannot name a Dask scheduler (bipedga would connect to it and run what it sends back); "
                 "give the address on the command line: --scheduler tcp://HOST:PORT",
}


def _origin(info: ValidationInfo) -> str:
    return (info.context or {}).get("origin", "program")


class BodySpec(_Section):
    """Geometry and masses of the biped (Table 1 of the paper)."""

    segment_length: float = Field(1.6, gt=0, le=100, description="[L] Length of each upper and lower leg, ul (Table 1's 'h = 8 ul' read as 8 socket radii). See docs/decisions.md#body-scale.")
    socket_radius: float = Field(0.2, gt=0, le=100, description="[P] Radius of the spherical hip and knee sockets, ul.")
    socket_mass: float = Field(1.0, gt=0, le=1e4, description="[P] Mass of each socket, um (the unit of mass).")
    knee_height: float = Field(1.8, gt=0, le=100, description="[L] Height of the knee axis above the ground in the start pose, ul; the hips are one segment higher (3.4 ul), and the lower leg's end sits inside the foot, whose axis lies foot_radius above the ground.")
    hip_separation: float = Field(1.6, gt=0, le=100, description="[L] Distance between the two hip joints, ul (the waist's length). See docs/decisions.md#body-scale.")
    foot_radius: float = Field(0.4, gt=0, le=100, description="[P] Radius of the cylindrical feet, ul.")
    foot_length: float = Field(0.8, gt=0, le=100, description="[P] Length of the feet along the walking direction, ul.")
    foot_mass: float = Field(1.0, gt=0, le=1e4, description="[P] Mass of each foot, um.")
    radius_range: tuple[float, float] = Field((0.04, 0.16), description="[P] Radius of legs and waist mapped from a morphology gene in [-1, 1], ul.")
    mass_range: tuple[float, float] = Field((0.1, 0.4), description="[P] Mass of legs and waist mapped from a morphology gene in [-1, 1], um.")
    hip_pitch_range: tuple[float, float] = Field((-math.pi / 7, math.pi / 7), description="[D] Hip pitch range of motion, rad; positive is flexion (foot forward). Alternatives in the paper's glyphs: +-pi/9, +-pi/4.")
    hip_roll_range: tuple[float, float] = Field((-math.pi / 12, math.pi / 12), description="[D] Hip roll range of motion, rad; positive is abduction (foot outward) on both sides. Alternatives: pi/10, pi/14, pi/18.")
    knee_range: tuple[float, float] = Field((-math.pi / 2, 0.0), description="[D] Knee range of motion from the upper leg's axis, rad; negative is flexion (foot backward).")
    self_collision: bool = Field(True, description="[U] Whether the two legs collide with each other (links of one leg never collide with their own ancestors). See docs/decisions.md#smaller-choices.")

    @model_validator(mode="after")
    def _ranges_ordered(self) -> BodySpec:
        for name in ("radius_range", "mass_range", "hip_pitch_range", "hip_roll_range", "knee_range"):
            lo, hi = getattr(self, name)
            if not lo < hi:
                raise ValueError(f"{name} must be (low, high) with low < high, got ({lo}, {hi})")
        if self.radius_range[0] <= 0 or self.mass_range[0] <= 0:
            raise ValueError("radius_range and mass_range must be positive")
        if self.knee_height <= self.foot_radius:
            raise ValueError(f"knee_height ({self.knee_height}) must exceed foot_radius ({self.foot_radius}): the foot hangs below the knee")
        return self


class ActuatorSpec(_Section):
    """The torsional actuators of Eq. (1): velocity proportional to the angle error, torque capped."""

    kp: float = Field(3.0, gt=0, description="[L] Gain from angle error to commanded joint velocity, 1/s (the lab's later code). See docs/decisions.md#actuator-gain.")
    output_map: Literal["range", "scale"] = Field("range", description="[U] How a motor output o in [-1, 1] becomes a desired angle: 'range', linearly onto the joint's range (o = 0 is its middle); 'scale', the lab's later code, o * max(abs(low), abs(high)) (o = 0 is straight). See docs/decisions.md#output-map.")
    max_torque: float = Field(75.0, gt=0, description="[U] Torque ceiling of every actuator, um*ul^2/s^2 (the paper: 'relatively low'). See docs/decisions.md#torque-ceiling.")


class PhysicsSpec(_Section):
    """The simulated world."""

    time_step: float = Field(0.008, gt=0, le=0.05, description="[L] Physics time step, s (0.01 is the alternative).")
    gravity: float = Field(9.8, ge=0, description="[L] Gravitational acceleration, ul/s^2.")
    friction: float = Field(1.0, ge=0, description="[U] Coulomb friction coefficient of ground and feet ('high', about 1 or more). See docs/decisions.md#world.")
    restitution: float = Field(0.0, ge=0, le=1, description="[U] Restitution of ground contacts (no bounce). See docs/decisions.md#world.")
    spinning_friction: float = Field(0.2, ge=0, le=10, description="[U] Torsional friction of a foot on the ground, ul (PyBullet's spinningFriction, set on the ground): the torque that resists a foot's turn about the contact normal, per unit of normal force; PyBullet's default is 0. See docs/decisions.md#spinning-friction.")
    linear_damping: float = Field(0.04, ge=0, description="[U] Linear velocity damping of every link (PyBullet's default). See docs/decisions.md#world.")
    angular_damping: float = Field(0.04, ge=0, description="[U] Angular velocity damping of every link (PyBullet's default). See docs/decisions.md#world.")
    solver_iterations: int = Field(50, ge=1, le=1000, description="[U] Constraint solver iterations per step (PyBullet's default); fewer are cheaper but leave friction unconverged. See docs/decisions.md#solver-iterations.")
    solver_residual_threshold: float = Field(1e-7, ge=0, le=1e6, description="[U] The constraint solver stops iterating early once its squared residual falls below this (PyBullet's solverResidualThreshold; its default). See docs/decisions.md#pybullet-solver.")
    merge_fixed_links: bool = Field(True, description="[U] Each leg's knee socket, lower leg and foot (joined by fixed joints) are one link with their combined mass, centre of mass, inertia and collision shapes; false: three links, as runs stored before issue 14. See docs/decisions.md#merged-links.")
    cone_friction: bool = Field(True, description="[U] PyBullet's implicit cone friction (true, its default); false: the cheaper pyramid approximation. See docs/decisions.md#pybullet-solver.")
    constraint_solver: Literal["si", "mlcp_pgs", "mlcp_dantzig"] = Field("si", description="[U] PyBullet's constraint solver (constraintSolverType): 'si', its default sequential-impulse multibody solver; 'mlcp_pgs' and 'mlcp_dantzig', its mixed-LCP solvers (projected Gauss-Seidel; Dantzig's direct pivoting). See docs/decisions.md#pybullet-solver.")


class EpisodeSpec(_Section):
    """One evaluation of a genome."""

    steps: int = Field(2000, ge=1, le=1_000_000, description="[P] Time steps of one evaluation.")
    initial_command_steps: int = Field(10, ge=0, description="[P] Steps during which the genome's 6 initial commands are held before the networks take over.")
    max_yaw: float = Field(0.9, gt=0, description="[P] Stop when the waist turns more than this from its initial heading, rad (a twist).")
    fall_height: float | None = Field(None, description="[P] Stop when the waist's centre of mass falls below this height, ul; default (null) is the initial knee height.")
    airborne_check_from: int = Field(10, ge=0, description="[U] First step at which both feet off the ground stops the evaluation (a run or hop). See docs/decisions.md#smaller-choices.")
    fitness: Literal["waist", "feet", "rear_foot", "rearmost"] = Field("rearmost", description="[U] Which point's forward travel along the initial heading (ul) at the end of the evaluation is the paper's 'distance the biped travelled': 'rearmost' (the least of the waist's and both feet's), 'waist', 'feet' (their mean) or 'rear_foot'. See docs/decisions.md#fitness-rearmost.")
    touch_tolerance: float | None = Field(1e-3, ge=0, le=1, description="[U] A foot touches the ground when one of its contact points lies closer than this, ul; null counts every point PyBullet reports (runs stored before this field). See docs/decisions.md#touch-tolerance.")
    sensor_noise: float = Field(0.0, ge=0, le=10, description="[U] Not in the paper (a named option, never a default): std of Gaussian noise added to every scaled joint-angle sensor at every step the networks drive, from one fixed stream, in every episode under this spec; 0 is the paper's noise-free world. See docs/decisions.md#noise-free-world.")
    sensor_noise_seed: int = Field(0, ge=0, le=2**63 - 1, description="[U] Seed of episode.sensor_noise's stream (the same stream a robustness disturbance of that noise and seed draws).")
    sensor_noise_redraw: bool = Field(False, description="[U] Not in the paper (a named option, never a default; needs episode.sensor_noise): generation g evaluates, and re-scores its kept genomes, in stream sensor_noise_seed + g. See docs/decisions.md#noise-free-world.")

    @model_validator(mode="after")
    def _redraw_needs_noise(self) -> EpisodeSpec:
        if self.sensor_noise_redraw and not self.sensor_noise:
            raise ValueError("sensor_noise_redraw needs sensor_noise above 0 (there is no stream to redraw)")
        return self


class NetworkSpec(_Section):
    """How genes become the networks' synaptic weights and what scale the inputs have."""

    weight_scale: float = Field(1.0, gt=0, le=100, description="[U] Each synaptic weight is its gene (in [-1, 1]) times this; 1 is the literal reading. See docs/decisions.md#weight-scale.")
    position_input_scale: float = Field(0.001, gt=0, le=100, description="[U] Global sensing's WP and FP inputs are the forward positions (ul) times this; the paper gives no constant (1 reads them in ul). See docs/decisions.md#position-inputs.")
    heading_input: Literal["magnitude", "mirrored"] = Field("magnitude", description="[P] Global sensing's WO input: 'magnitude', the paper's unsigned turn of the waist from its initial yaw, capped at episode.max_yaw and the same for both legs; 'mirrored', the signed turn toward the network's own side, capped at +-max_yaw. See docs/decisions.md#heading-input.")


class GASpec(_Section):
    """The genetic algorithm of Section 4."""

    population: int = Field(200, ge=4, le=100_000, description="[P] Genomes per generation.")
    generations: int = Field(300, ge=1, le=100_000, description="[P] Generations per replicate (generation 0 is the random one).")
    keep_fraction: float = Field(0.5, gt=0, lt=1, description="[D] Fraction of the fittest kept each generation with their fitness (100 of 200).")
    crossover_fraction: float = Field(0.25, ge=0, lt=1, description="[D] Fraction of the population made by pairwise one-point crossover (25 pairs, 50 children of 200); the rest of the new genomes are mutated copies.")
    tournament_size: int = Field(3, ge=1, le=1000, description="[P] Tournament size for choosing parents among the kept genomes.")
    mutations_per_genome: float = Field(7.0, gt=0, description="[P] Mean number of genes replaced in a mutated copy; each gene mutates with probability this / genome length.")
    mutate_crossover_children: bool = Field(False, description="[U] Whether crossover children are also mutated. See docs/decisions.md#smaller-choices.")
    decimals: int = Field(2, ge=0, le=15, description="[P] Gene values are rounded to this many decimals.")

    @model_validator(mode="after")
    def _sizes_fit(self) -> GASpec:
        if self.keep_fraction + self.crossover_fraction >= 1:
            raise ValueError("keep_fraction + crossover_fraction must be below 1 so that some mutated copies are made")
        return self

    @property
    def n_keep(self) -> int:
        return max(1, round(self.population * self.keep_fraction))

    @property
    def n_crossover(self) -> int:
        return 2 * round(self.population * self.crossover_fraction / 2)

    @property
    def n_mutants(self) -> int:
        return self.population - self.n_keep - self.n_crossover


class RecordSpec(_Section):
    """What the run store keeps beyond every genome and fitness."""

    champion_trajectories: Literal["changed", "all", "none"] = Field("changed", description="[U] Which generations' champions are re-run and their trajectory stored: only when the champion changed, every generation, or none.")


class RunSpec(_Section):
    """Replicates, seeding and where evaluations run."""

    seed: int = Field(0, ge=0, le=2**63 - 1, description="[U] Run seed; replicate r's generation g draws from a generator seeded by (seed, r, g).")
    replicates: int = Field(6, ge=1, le=1000, description="[P] Independent evolutionary runs (the paper ran 6).")
    workers: int = Field(2, ge=0, le=1024, description="[U] Worker processes for evaluations; 0 evaluates in the main process.")
    executor: Literal["local", "dask"] = Field("local", description="[U] 'local': a pool of worker processes; 'dask': a dask.distributed cluster. Set on the command line only (--executor); a file must leave it local.")
    scheduler: str | None = Field(None, description="[U] Address of a Dask scheduler (tcp://HOST:PORT); null starts a local cluster with `workers` workers. Set on the command line only (--scheduler); a file must leave it null.")
    chunk_size: int = Field(2, ge=1, le=100_000, description="[U] Genomes sent to a worker in one hand-off; small, so that episodes of very different lengths (a fall at step 100, a walk of 2000) still balance over the workers. Results never depend on it.")
    recycle_after: int = Field(5000, ge=0, description="[U] Replace local workers after this many evaluations each, bounding any memory growth; 0 never.")

    @field_validator("executor", "scheduler")
    @classmethod
    def _placement_is_the_command_lines(cls, value: Any, info: ValidationInfo) -> Any:
        default = cls.model_fields[info.field_name].default
        origin = _origin(info)
        if value == default or origin == "program":
            return value
        if origin == "stored":
            return default  # where a stored run ran is a record, never an instruction to connect there
        raise PydanticCustomError("placement", _PLACEMENT_RULES[info.field_name])


class Spec(_Section):
    """A whole experiment."""

    name: str = Field("experiment", min_length=1, description="A name for the experiment, shown in reports.")
    controller: Controller = Field(Controller.decoupled, description="[P] Neural architecture: decoupled (Fig. 2), global_sensing (Fig. 3), monolithic (ref. [9]), both_sides (Discussion), coupled (explicit contralateral connections).")
    body: BodySpec = Field(default_factory=BodySpec, description="Geometry and masses.")
    actuator: ActuatorSpec = Field(default_factory=ActuatorSpec, description="Actuators.")
    physics: PhysicsSpec = Field(default_factory=PhysicsSpec, description="World settings.")
    episode: EpisodeSpec = Field(default_factory=EpisodeSpec, description="One evaluation.")
    network: NetworkSpec = Field(default_factory=NetworkSpec, description="Genes to weights, input scales.")
    ga: GASpec = Field(default_factory=GASpec, description="Genetic algorithm.")
    run: RunSpec = Field(default_factory=RunSpec, description="Replicates, seeds, executor.")
    record: RecordSpec = Field(default_factory=RecordSpec, description="What is stored.")

    @field_validator("name")
    @classmethod
    def _name_is_an_identifier(cls, value: str, info: ValidationInfo) -> str:
        origin = _origin(info)
        if origin == "file" and not (len(value) <= MAX_NAME_LENGTH and NAME_PATTERN.fullmatch(value)):
            raise PydanticCustomError("name", NAME_RULE)
        # A stored name (a sweep point's "decoupled [controller=coupled]") is never a path, but it is shown.
        if origin == "stored" and not value.isprintable():
            raise PydanticCustomError("name", "must be printable text (no control characters)")
        return value

    def with_overrides(self, **sections: dict[str, Any]) -> Spec:
        """A copy with some fields of some sections replaced, validated again."""
        data = self.model_dump(mode="json")
        for section, values in sections.items():
            if isinstance(data.get(section), dict):
                data[section].update({k: v for k, v in values.items() if v is not None})
            elif values is not None:
                data[section] = values
        return parse_spec(data, source="overrides")

    def science_hash(self) -> str:
        """Hash of every setting that changes results (not how or where evaluations run)."""
        data = self.model_dump(mode="json")
        data["run"] = {"seed": self.run.seed}
        data.pop("name")
        return hashlib.sha256(yaml.safe_dump(data, sort_keys=True).encode()).hexdigest()[:16]


def upper_bound(field: str) -> int | float:
    """The largest value a spec field accepts ('episode.steps' -> 1000000), for options that feed or mirror it."""
    section, name = field.split(".")
    info = type(getattr(Spec(), section)).model_fields[name]
    return next(m.le for m in info.metadata if getattr(m, "le", None) is not None)


def _field_path(loc: tuple[Any, ...]) -> str:
    return ".".join(str(p) for p in loc if not str(p).startswith("function-")) or "(top level)"


def _short(value: Any, width: int = 60) -> str:
    """repr of a refused value, cut short: a 4000-digit population is named, not printed."""
    text = repr(value)
    return text if len(text) <= width else f"{text[:width - 20]}...({len(text)} characters)"


def parse_spec(data: Any, source: str = "spec", *, origin: Origin = "program") -> Spec:
    """Validate a mapping into a Spec under the rules of its `origin`; errors name the field path and the problem."""
    if not isinstance(data, dict):
        raise BipedgaError(f"{source}: a spec must be a YAML mapping of sections, got {type(data).__name__}")
    try:
        return Spec.model_validate(data, context={"origin": origin})
    except ValidationError as exc:
        # A scheduler address in a file is named first, whatever else is wrong: it is the one not to miss.
        errors = sorted(exc.errors(), key=lambda e: (e["type"], e["loc"][-1:]) != ("placement", ("scheduler",)))
        err = errors[0]
        more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
        msg = err["msg"]
        if err["type"] == "extra_forbidden":
            msg = "unknown field"
        got = err.get("input")
        got_txt = "" if isinstance(got, dict) or err["type"] == "missing" else f", got {_short(got)}"
        raise BipedgaError(f"{source}: {_field_path(err['loc'])}: {msg}{got_txt}{more}") from None


#: Largest spec, sweep file or embedded spec text read, in bytes; a real spec is a few KiB.
MAX_YAML_BYTES = 1024 * 1024
#: Deepest nesting of mappings and sequences accepted; a spec needs 2, a sweep file a few more.
MAX_YAML_DEPTH = 32
_LIMIT_TEXT = f"{MAX_YAML_BYTES / 2**20:g} MiB"


def _int_digit_limit() -> int:
    """Python's int-string conversion limit (sys.get_int_max_str_digits, 4300 by default; Python 3.11+)."""
    get = getattr(sys, "get_int_max_str_digits", None)
    limit = get() if get is not None else 0
    return limit if limit > 0 else 4300


def _line(node_or_event: Any) -> int:
    return node_or_event.start_mark.line + 1


class _StrictLoader(yaml.SafeLoader):
    """PyYAML's SafeLoader, refusing what a hand-written spec never needs and a hostile one abuses.

    Anchors and aliases are refused outright (no expansion, so no alias bomb); nesting is counted
    while composing (PyYAML's composer recurses, so depth is also a stack bound); integers are
    checked for length before int() sees them; duplicate keys are found in the composed tree,
    where both lines are still known.
    """

    def __init__(self, text: str, source: str) -> None:
        super().__init__(text)
        self.source = source
        self.depth = 0

    def refuse(self, problem: str) -> BipedgaError:
        return BipedgaError(f"{self.source}: {problem}")

    def compose_node(self, parent: Any, index: Any) -> Any:
        event = self.peek_event()
        if isinstance(event, yaml.AliasEvent) or getattr(event, "anchor", None) is not None:
            raise self.refuse(f"YAML anchors and aliases (&, *) are not accepted, line {_line(event)}")
        if not isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
            return super().compose_node(parent, index)
        self.depth += 1
        if self.depth > MAX_YAML_DEPTH:
            raise self.refuse(f"nested more than {MAX_YAML_DEPTH} levels deep, line {_line(event)}")
        try:
            return super().compose_node(parent, index)
        finally:
            self.depth -= 1

    def construct_yaml_int(self, node: yaml.ScalarNode) -> int:
        body = node.value.replace("_", "").lstrip("+-")
        digits = len(body[2:] if body[:2].lower() in ("0x", "0o", "0b") else body)
        limit = _int_digit_limit()
        if digits > limit:
            raise self.refuse(f"integer of {digits} digits at line {_line(node)} (at most {limit})")
        return super().construct_yaml_int(node)


_StrictLoader.add_constructor("tag:yaml.org,2002:int", _StrictLoader.construct_yaml_int)


def _check_duplicates(node: yaml.Node, source: str, path: str = "") -> None:
    """Refuse a mapping that sets a key twice, at any level, naming the key and both lines."""
    if isinstance(node, yaml.MappingNode):
        seen: dict[tuple[str, str], int] = {}
        for key, value in node.value:
            name = key.value if isinstance(key, yaml.ScalarNode) else None
            if name is not None:
                if (key.tag, name) in seen:
                    where = f"{path}.{name}" if path else name
                    raise BipedgaError(f"{source}: duplicate key '{where}' at lines {seen[key.tag, name]} and {_line(key)}")
                seen[key.tag, name] = _line(key)
            _check_duplicates(value, source, f"{path}.{name}" if path else str(name))
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            _check_duplicates(item, source, f"{path}[{i}]")


def safe_yaml(text: str, source: str) -> Any:
    """Parse untrusted YAML text (a spec, a sweep file, a spec stored in HDF5) into plain data.

    Refused, each with one line naming `source` and the problem: text over MAX_YAML_BYTES,
    anchors and aliases, nesting deeper than MAX_YAML_DEPTH, integers longer than Python's
    int-string limit, a key set twice in one mapping, and anything that is not valid YAML.
    """
    if len(text) > MAX_YAML_BYTES or len(text.encode("utf-8", "surrogatepass")) > MAX_YAML_BYTES:
        raise BipedgaError(f"{source}: larger than {_LIMIT_TEXT}, the limit for YAML files and texts")
    loader = _StrictLoader(text, source)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        _check_duplicates(node, source)
        return loader.construct_document(node)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark is not None else ""
        problem = f": {exc.problem}" if getattr(exc, "problem", None) else ""
        raise BipedgaError(f"{source}: not valid YAML{where}{problem}") from None
    except (ValueError, OverflowError, TypeError) as exc:  # a constructor's, e.g. the date 2001-13-45
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise BipedgaError(f"{source}: not valid YAML: {first}") from None
    finally:
        loader.dispose()


def read_yaml_file(path: str | Path, what: str = "spec") -> Any:
    """Read a YAML file of kind `what` ('spec', 'sweep') with `safe_yaml`'s rules; at most MAX_YAML_BYTES are read."""
    path = Path(path)
    try:
        with open(path, "rb") as fh:
            size = os.fstat(fh.fileno()).st_size
            if size > MAX_YAML_BYTES:
                raise BipedgaError(f"{path}: {what} file is {size / 2**20:.1f} MiB, larger than the "
                                   f"{_LIMIT_TEXT} limit")
            raw = fh.read(MAX_YAML_BYTES + 1)  # bounded: /dev/zero or a growing file is refused too
    except FileNotFoundError:
        raise BipedgaError(f"{path}: {what} file not found") from None
    except IsADirectoryError:
        raise BipedgaError(f"{path}: is a directory, not a {what} file") from None
    except OSError as exc:
        raise BipedgaError(f"{path}: cannot read {what}: {exc.strerror}") from None
    if len(raw) > MAX_YAML_BYTES:
        raise BipedgaError(f"{path}: {what} file is larger than the {_LIMIT_TEXT} limit")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise BipedgaError(f"{path}: not a text file ({what} files are UTF-8 YAML)") from None
    if not text.strip():
        raise BipedgaError(f"{path}: {what} file is empty")
    return safe_yaml(text, str(path))


def load_spec(path: str | Path, *, origin: Literal["file", "stored"] = "stored") -> Spec:
    """Read and validate a YAML spec file: one handed to bipedga (origin "file": its name an identifier, no
    say in where evaluations run) or one bipedga wrote (a run directory's spec.yaml: where it ran is dropped)."""
    return parse_spec(read_yaml_file(path, "spec"), source=str(path), origin=origin)


#: Fields added after runs were stored, with the value that reproduces those runs. A stored spec
#: (every default written out at its time) that lacks one of them ran with this value.
LEGACY_VALUES: dict[tuple[str, str], Any] = {
    ("episode", "touch_tolerance"): None,
    ("network", "weight_scale"): 1.0,
    ("network", "position_input_scale"): 1.0,
    ("network", "heading_input"): "magnitude",
    ("episode", "fitness"): "waist",
    ("actuator", "output_map"): "range",
    ("physics", "merge_fixed_links"): False,
    ("physics", "cone_friction"): True,
    ("physics", "spinning_friction"): 0.0,
    ("physics", "solver_residual_threshold"): 1e-7,
    ("physics", "constraint_solver"): "si",
    ("episode", "sensor_noise"): 0.0,
    ("episode", "sensor_noise_seed"): 0,
    ("episode", "sensor_noise_redraw"): False,
}


def with_legacy_fields(data: Any) -> Any:
    """A stored spec's mapping with every field it predates set to its legacy value."""
    if not isinstance(data, dict):
        return data
    data = {k: dict(v) if isinstance(v, dict) else v for k, v in data.items()}
    for (section, key), value in LEGACY_VALUES.items():
        data.setdefault(section, {})
        if isinstance(data[section], dict):
            data[section].setdefault(key, value)
    return data


def spec_from_text(text: str, source: str = "spec") -> Spec:
    """Parse a spec stored as YAML text (in an HDF5 attribute), with a spec file's YAML rules, as a stored spec
    (origin "stored": where it ran is dropped); fields it predates take their legacy values."""
    return parse_spec(with_legacy_fields(safe_yaml(text, source)), source=source, origin="stored")


def dump_spec(spec: Spec) -> str:
    """The resolved spec as YAML text, every default written out, and where evaluations run at its defaults."""
    data = spec.model_dump(mode="json")
    # run.executor and run.scheduler are the command line's choice for this invocation, not a setting of the
    # run: stored, a scheduler's address would leak to whoever gets the file and be refused in a spec file.
    data["run"].update(executor=RunSpec.model_fields["executor"].default, scheduler=RunSpec.model_fields["scheduler"].default)
    return yaml.safe_dump(data, sort_keys=False)


def reference_table() -> str:
    """Markdown table of every spec field with its default and description (docs/spec.md, made by studies/spec_reference.py)."""
    import json

    def show(v: Any) -> str:
        if isinstance(v, Enum):
            v = v.value
        # six significant digits, not six decimals: a tolerance of 1e-7 must not print as 0.0
        if isinstance(v, tuple):
            v = [float(f"{x:.6g}") if isinstance(x, float) else x for x in v]
        if isinstance(v, float):
            v = float(f"{v:.6g}")
        return f"`{json.dumps(v)}`"

    spec = Spec()
    rows = ["| field | default | description |", "|---|---|---|"]
    for section, info in Spec.model_fields.items():
        value = getattr(spec, section)
        if isinstance(value, BaseModel):
            for key, sub in type(value).model_fields.items():
                rows.append(f"| `{section}.{key}` | {show(getattr(value, key))} | {sub.description} |")
        else:
            rows.append(f"| `{section}` | {show(value)} | {info.description} |")
    return "\n".join(rows)


def yaml_values(text: str, source: str) -> list[Any]:
    """Comma-separated YAML values ('30,45,60', '[-0.2,0.2],[-0.6,0.6]') as a list, read as one flow sequence."""
    try:
        return safe_yaml(f"[{text}]", source)
    except BipedgaError:
        raise BipedgaError(f"{source}: values {text!r} are not comma-separated YAML values") from None
