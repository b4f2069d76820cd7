"""The experiment spec: every setting of a run, declared once, with its default and where it comes from.

Tags in the descriptions follow shared/paper/PARAMETERS.md: [P] readable in the paper,
[L] from the same lab's code, [D] decoded from garbled glyphs, [U] unknown, chosen here.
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

    segment_length: float = Field(1.6, gt=0, le=100, description="[L] Length of each upper and lower leg, ul (Table 1's 'h = 8 ul' is 8 socket radii).")
    socket_radius: float = Field(0.2, gt=0, le=100, description="[P] Radius of the spherical hip and knee sockets, ul.")
    socket_mass: float = Field(1.0, gt=0, le=1e4, description="[P] Mass of each socket, um (the unit of mass).")
    knee_height: float = Field(1.8, gt=0, le=100, description="[L] Height of the knee axis above the ground in the start pose, ul; the hips are one segment higher (3.4 ul) and the foot's axis lies foot_radius above the ground, so the lower leg's end sits inside the foot.")
    hip_separation: float = Field(1.6, gt=0, le=100, description="[L] Distance between the two hip joints, ul (the waist's length).")
    foot_radius: float = Field(0.4, gt=0, le=100, description="[P] Radius of the cylindrical feet, ul.")
    foot_length: float = Field(0.8, gt=0, le=100, description="[P] Length of the feet along the walking direction, ul.")
    foot_mass: float = Field(1.0, gt=0, le=1e4, description="[P] Mass of each foot, um.")
    radius_range: tuple[float, float] = Field((0.04, 0.16), description="[P] Radius of legs and waist mapped from a morphology gene in [-1, 1], ul.")
    mass_range: tuple[float, float] = Field((0.1, 0.4), description="[P] Mass of legs and waist mapped from a morphology gene in [-1, 1], um.")
    hip_pitch_range: tuple[float, float] = Field((-math.pi / 7, math.pi / 7), description="[D] Hip pitch range of motion, rad; positive is flexion (foot forward). Alternatives in the paper's glyphs: +-pi/9, +-pi/4.")
    hip_roll_range: tuple[float, float] = Field((-math.pi / 12, math.pi / 12), description="[D] Hip roll range of motion, rad; positive is abduction (foot outward) on both sides. Alternatives: pi/10, pi/14, pi/18.")
    knee_range: tuple[float, float] = Field((-math.pi / 2, 0.0), description="[D] Knee range of motion from the upper leg's axis, rad; negative is flexion (foot backward).")
    self_collision: bool = Field(True, description="[U] Whether the two legs collide with each other (links of one leg never collide with their own ancestors).")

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

    kp: float = Field(3.0, gt=0, description="[L] Gain from angle error to commanded joint velocity, 1/s. Screened (results/README.md, screen 34: decoupled, torque 75, friction 5, 60 generations): 2 and 5 evolve 3 of 6 walkers each, the lab's 3 evolves 6 of 6.")
    output_map: Literal["range", "scale"] = Field("range", description="[U] How a motor output o in [-1, 1] becomes a desired angle: 'range', linearly onto the joint's range (o = 0 is its middle); or 'scale', the lab's later code, a pure scale o * max(|low|, |high|) (o = 0 is straight, and half of the knee's outputs press it against its straight stop). The paper: outputs 'are scaled to fit the range'.")
    max_torque: float = Field(75.0, gt=0, description="[U] Torque ceiling of every actuator, um*ul^2/s^2. The paper: 'relatively low'. Chosen by screening (README, 'Which defaults are recovered'; results/README.md, screens 4, 8, 25, 39): below 60 the paper's GA finds only lunges (0 walkers of 24 replicates at 30-55, weight x 3; about 57 lets the stance hip roll carry the body on one leg); at weight x 1 (the default) 60 still gives 1 of 6 global-sensing walkers at 60 generations, a lucky draw, against 3 of 4 at 75, so 75 is the least ceiling screened at which both conditions walk. 60 was the default before 2026-12-20.")


class PhysicsSpec(_Section):
    """The simulated world."""

    time_step: float = Field(0.008, gt=0, le=0.05, description="[L] Physics time step, s (0.01 is the alternative).")
    gravity: float = Field(9.8, ge=0, description="[L] Gravitational acceleration, ul/s^2.")
    friction: float = Field(1.0, ge=0, description="[U] Coulomb friction coefficient of ground and feet ('high', about 1 or more).")
    restitution: float = Field(0.0, ge=0, le=1, description="[U] Restitution of ground contacts (no bounce).")
    spinning_friction: float = Field(0.2, ge=0, le=10, description="[U] Torsional friction of a foot on the ground (PyBullet's spinningFriction, set on the ground; a length, ul: the torque that resists a foot's turn about the contact normal, per unit of normal force). 0.2 is a cylinder foot lying along its whole length (friction x length / 4 for a line contact of length 0.8). PyBullet's default, 0, lets a foot that touches at one point (most steps) pivot freely about the vertical. Chosen by screening (README, 'Which defaults are recovered'; results/README.md, screens 15, 15b, 16): at the paper's budget (decoupled, 6 replicates, 300 generations) 4 of 6 final champions walk 5000 steps at 0.2, none of 36 classed champions (generations 60-300) twists and the final heading stays within 0.15 rad on average; at 0, 1 of 6 final champions walk and 2 twist off after step 3800 (over generations 60-300 both walk in about half: 18 and 17 of 36). Global sensing with the paper's inputs walks at neither (0 of 6 at 60 generations). Strides are longer at 0.2 (0.73 against 0.50 ul).")
    linear_damping: float = Field(0.04, ge=0, description="[U] Linear velocity damping of every link (PyBullet's default).")
    angular_damping: float = Field(0.04, ge=0, description="[U] Angular velocity damping of every link (PyBullet's default).")
    solver_iterations: int = Field(50, ge=1, le=1000, description="[U] Constraint solver iterations per step (PyBullet's default). Fewer are cheaper (10: the bare physics at 0.58 of this with merged legs) but leave friction unconverged: screen 2 evolved champions that slide 3-4.6 ul over 5000 steps with both feet down 99 % of the time at 10 and 20 iterations, and stand or fall at 50 (results/README.md).")
    solver_residual_threshold: float = Field(1e-7, ge=0, le=1e6, description="[U] The constraint solver stops iterating early once its squared residual falls below this (PyBullet's solverResidualThreshold; its default). Larger values are cheaper only when they change the motion: on the existence walker 1e-2 saved about 10 % of the step and 1 saved 40 % but walked 2.9 instead of 9.8 ul; at 1e-2 results/previous_defaults/decoupled_w3_tau60's replicate-1 champion falls at step 1214 instead of walking 37.3 ul (README, Performance).")
    merge_fixed_links: bool = Field(True, description="[U] Each leg's knee socket, lower leg and foot (joined by fixed joints) are one link with their combined mass, centre of mass and inertia and all three collision shapes: the same rigid body, two links fewer for the solver. The foot's touch sensor reads that link's contacts, the foot's position is its cylinder's centre. false: three links, as runs stored before issue 14.")
    cone_friction: bool = Field(True, description="[U] PyBullet's implicit cone friction (true, its default); false: the cheaper pyramid approximation.")
    constraint_solver: Literal["si", "mlcp_pgs", "mlcp_dantzig"] = Field("si", description="[U] PyBullet's constraint solver (constraintSolverType): 'si', its default sequential-impulse multibody solver (solver_iterations sweeps); 'mlcp_pgs' and 'mlcp_dantzig', its mixed-LCP solvers (projected Gauss-Seidel; Dantzig's direct pivoting). Both MLCP solvers cost about 0.6 of 'si' per step on this body but move it differently: the existence walker walks 9.7 (PGS) and 2.9 ul (Dantzig) instead of 7.0 in 2000 steps, and results/previous_defaults/decoupled_w3_tau60's four walkers stop under both (benchmarks/solver_types.py; README, Performance).")


class EpisodeSpec(_Section):
    """One evaluation of a genome."""

    steps: int = Field(2000, ge=1, le=1_000_000, description="[P] Time steps of one evaluation.")
    initial_command_steps: int = Field(10, ge=0, description="[P] Steps during which the genome's 6 initial commands are held before the networks take over.")
    max_yaw: float = Field(0.9, gt=0, description="[P] Stop when the waist turns more than this from its initial heading, rad (a twist).")
    fall_height: float | None = Field(None, description="[P] Stop when the waist's centre of mass falls below this height, ul; default (null) is the initial knee height.")
    airborne_check_from: int = Field(10, ge=0, description="[U] First step at which both feet off the ground stops the evaluation (a run or hop).")
    fitness: Literal["waist", "feet", "rear_foot", "rearmost"] = Field("rearmost", description="[U] Which point's forward travel along the initial heading (ul), at the end of the evaluation, is the paper's 'distance the biped travelled': 'rearmost' (default), the least of the waist's and both feet's travel, how far the whole biped got, so that no fall pays; 'waist', the waist's centre of mass (a forward fall pays about 3 ul, and walkers evolved to dive at the end); 'feet', the mean of the feet's centres (a backward fall that kicks the feet forward pays); 'rear_foot', the foot further back. Evidence: results/README.md.")
    touch_tolerance: float | None = Field(1e-3, ge=0, le=1, description="[U] A foot touches the ground when one of its contact points lies closer than this, ul. PyBullet also reports points up to its contact margin (about 0.02) apart, which would let a hopping foot read as touching and pass the airborne stop; null counts every reported point (runs stored before this field).")
    sensor_noise: float = Field(0.0, ge=0, le=10, description="[U] Not in the paper (a named option, never a default): std of Gaussian noise added to every scaled joint-angle sensor at every step the networks drive, in every episode under this spec (evaluation, champion recording, replay; a robustness test's noise adds to it). One fixed stream (episode.sensor_noise_seed) for every genome, so an evaluation stays a deterministic function of the genome and selection sees a gait that survives perturbed sensing instead of one exact trajectory. 0: the paper's noise-free world.")
    sensor_noise_seed: int = Field(0, ge=0, le=2**63 - 1, description="[U] Seed of episode.sensor_noise's stream (the same stream a robustness disturbance of that noise and seed draws).")
    sensor_noise_redraw: bool = Field(False, description="[U] Not in the paper (a named option, never a default; needs episode.sensor_noise): generation g of the GA evaluates in stream sensor_noise_seed + g, a new draw each generation, and re-evaluates its kept genomes in it too (a change to the paper's GA, which keeps their fitness), so that selection sees the noise's distribution rather than one draw. A champion file holds the spec of the stream it was scored in (its seed, redraw off), so it replays its fitness.")

    @model_validator(mode="after")
    def _redraw_needs_noise(self) -> EpisodeSpec:
        if self.sensor_noise_redraw and not self.sensor_noise:
            raise ValueError("sensor_noise_redraw needs sensor_noise above 0 (there is no stream to redraw)")
        return self


class NetworkSpec(_Section):
    """How genes become the networks' synaptic weights and what scale the inputs have."""

    weight_scale: float = Field(1.0, gt=0, le=100, description="[U] Each synaptic weight is its gene (in [-1, 1]) times this; 1, the literal reading (the paper bounds genome values and says nothing of a scale). Under the rearmost fitness and torque 75 it evolves robust walkers at the paper's speed that the GA keeps to generation 300 (results/README.md sections 32 and 34): at the paper's budget 5 of 6 decoupled and 5 of 6 global-sensing final champions walk 5000 steps, all ten robust (20 of 20 re-runs perturbed by 1e-9 walk), against 4 and 1 of 6 at x 3. x 3, the default before 2026-12-20 (chosen when the fitness was the waist's travel and the torque 45, where x 1 had evolved no walker in 36 replicates), evolved gaits twice as fast that the GA traded for fragile ones (the late loss): 4 and 1 walkers of 6 at the paper's budget.")
    position_input_scale: float = Field(0.001, gt=0, le=100, description="[U] Global sensing's WP and FP inputs are the forward positions (ul) times this. The paper: 'proportional to position without further normalisation', which gives no constant; 1 reads it as ul. Inputs that grow without bound as the biped travels become a clock the networks time their gait by, which ends it (results/README.md sections 17, 21-23): at x 1 global sensing walks in 1 of 6 at 60 generations under weight x 1 (screen 38; 3 of the 5 others walk once the positions are frozen) and in 1-2 of 6 at the paper's budget under x 3; the smaller the constant the more walkers (screens 32-33). x 0.001 keeps them in the network at a thousandth and is the default since 2026-12-20 (1 before).")
    heading_input: Literal["magnitude", "mirrored"] = Field("magnitude", description="[P] Global sensing's WO input: 'magnitude', the paper's absolute turn of the waist from its initial yaw, capped at episode.max_yaw, in [0, 0.9] and the same for both legs (it says how far the biped veered, not to which side); 'mirrored', the signed deviation capped at +-max_yaw in the legs' mirrored (anatomical) convention, positive when the waist has turned toward the network's own side, so that two identical networks can steer.")


class GASpec(_Section):
    """The genetic algorithm of Section 4."""

    population: int = Field(200, ge=4, le=100_000, description="[P] Genomes per generation.")
    generations: int = Field(300, ge=1, le=100_000, description="[P] Generations per replicate (generation 0 is the random one).")
    keep_fraction: float = Field(0.5, gt=0, lt=1, description="[D] Fraction of the fittest kept each generation with their fitness (100 of 200).")
    crossover_fraction: float = Field(0.25, ge=0, lt=1, description="[D] Fraction of the population made by pairwise one-point crossover (25 pairs, 50 children of 200); the rest of the new genomes are mutated copies.")
    tournament_size: int = Field(3, ge=1, le=1000, description="[P] Tournament size for choosing parents among the kept genomes.")
    mutations_per_genome: float = Field(7.0, gt=0, description="[P] Mean number of genes replaced in a mutated copy; each gene mutates with probability this / genome length.")
    mutate_crossover_children: bool = Field(False, description="[U] Whether crossover children are also mutated.")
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
    executor: Literal["local", "dask"] = Field("local", description="[U] 'local': a pool of worker processes; 'dask': a dask.distributed cluster.")
    scheduler: str | None = Field(None, description="[U] Address of a Dask scheduler (tcp://HOST:PORT); null starts a local cluster with `workers` workers.")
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
    """Markdown table of every spec field with its default and description (the README's spec reference)."""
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
