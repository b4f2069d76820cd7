"""One evaluation of one genome: build the body, hold the initial commands, let the networks walk, stop early.

Per step t: read the sensors (state after step t-1), compute the desired angles (the genome's
initial commands for the first `initial_command_steps` steps, the networks after), command the
velocity-proportional actuators, step the physics, then check the stop conditions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from bipedga import controller as ctl
from bipedga import native
from bipedga.body import JOINT_NAMES, build_urdf, joint_ranges, morphology_from_genes
from bipedga.errors import BipedgaError
from bipedga.sim import LOOP, WORLD_FRAME, BodyState, World, native_loop, process_world
from bipedga.spec import Spec

STOP_REASONS: tuple[str, ...] = ("completed", "fall", "twist", "airborne", "unstable")
COMPLETED, FALL, TWIST, AIRBORNE, UNSTABLE = range(len(STOP_REASONS))

#: Trajectory datasets and their per-step shapes (the champion-file layout).
TRAJECTORY_FIELDS: dict[str, tuple[int, ...]] = {
    "time": (), "waist_position": (3,), "waist_orientation": (4,), "yaw": (),
    "joint_angle": (6,), "joint_velocity": (6,), "joint_target": (6,), "motor_output": (6,),
    "foot_contact": (2,), "foot_position": (2, 3),
}


@dataclass
class Disturbance:
    """Optional perturbations for robustness tests; none of them is used during evolution (the spec's own
    episode.sensor_noise, a named option, is)."""

    pushes: dict[int, tuple[float, float, float]] = field(default_factory=dict)  # step -> force on the waist
    sensor_noise: float = 0.0  # std of Gaussian noise added to the scaled joint-angle sensors (not clipped, like them)
    slope: float = 0.0  # ground slope, rad (positive: walking uphill), made by tilting gravity
    seed: int = 0


@dataclass
class EpisodeResult:
    fitness: float
    steps: int
    stop_reason: int
    trajectory: dict[str, np.ndarray] | None = None

    @property
    def stop_name(self) -> str:
        return STOP_REASONS[self.stop_reason]


#: How _loop.c fills each controller's inputs (its INPUT_LAYOUTS, checked below).
_LAYOUTS = {"legs": 0, "global": 1, "both_sides": 2, "monolithic": 3}
_INPUT_LAYOUT = {ctl.Controller.decoupled: _LAYOUTS["legs"], ctl.Controller.coupled: _LAYOUTS["legs"],
                 ctl.Controller.global_sensing: _LAYOUTS["global"], ctl.Controller.both_sides: _LAYOUTS["both_sides"],
                 ctl.Controller.monolithic: _LAYOUTS["monolithic"]}


def _fitness(reason: int, measure: str, x0: float, x_end: float, feet0_x, feet_end_x) -> float:
    """The episode's fitness from where it started and ended: the forward distance of the point
    spec.episode.fitness names (waist, the feet's mean, the rear foot), 0 for an unstable
    episode. The compiled loop and the tests' oracle (bipedga/reference.py) both end here."""
    if reason == UNSTABLE:
        return 0.0
    if measure == "waist":
        return float(x_end - x0)
    moved = np.asarray(feet_end_x) - np.asarray(feet0_x)
    if measure == "feet":
        return float(0.5 * (moved[0] + moved[1]))
    if measure == "rearmost":
        return float(min(x_end - x0, moved[0], moved[1]))
    return float(np.min(moved))


def yaw_of(q: tuple[float, float, float, float]) -> float:
    """Heading of the waist in the transverse (ground) plane, rad.

    Taken from the hip-to-hip axis (the waist's y axis) projected on the ground, not from
    Euler angles: pitching or rolling the waist, even far, leaves it unchanged, as the
    paper's waist-orientation sensor (WO) needs.
    """
    x, y, z, w = q
    return math.atan2(2.0 * (w * z - x * y), 1.0 - 2.0 * (x * x + z * z))


def fall_height(spec: Spec) -> float:
    return spec.body.knee_height if spec.episode.fall_height is None else spec.episode.fall_height


def _record_columns(hidden_size: int) -> dict[str, tuple[slice, tuple[int, ...]]]:
    """Where each trajectory field lies in a row of the compiled loop's record array (_loop.c's
    order: TRAJECTORY_FIELDS, then the hidden outputs)."""
    cols, at = {}, 0
    for name, shape in TRAJECTORY_FIELDS.items():
        n = math.prod(shape)
        cols[name] = (slice(at, at + n), shape)
        at += n
    cols["hidden"] = (slice(at, at + hidden_size), (hidden_size,))
    return cols


if LOOP is not None:  # a loop built from another _loop.c than this Python expects is refused at once
    native.check_conventions(LOOP, STOP_REASONS, sum(math.prod(shape) for shape in TRAJECTORY_FIELDS.values()), _LAYOUTS)


def evaluate(spec: Spec, genome: np.ndarray, record: bool = False, steps: int | None = None,
             world: World | None = None, disturbance: Disturbance | None = None,
             on_step=None) -> EpisodeResult:
    """Simulate one genome; fitness is the forward distance (ul) along the initial heading of the point spec.episode.fitness names.

    Every episode runs the compiled step loop (bipedga/_loop.c): evaluation, recording (`record`:
    every TRAJECTORY_FIELDS entry and the hidden outputs), disturbances, and `on_step(world, t,
    state)`, called after each step's read for videos and the GUI. Its Python reference is
    bipedga/reference.py.
    """
    loop = native_loop()  # before any work: without the extension nothing can be evaluated
    arch = ctl.architecture(spec.controller)
    parts = ctl.split_genome(genome, spec.controller)
    morph = morphology_from_genes(parts.morphology, spec.body)
    ranges = joint_ranges(spec.body)
    # weight = gene x scale: exact for the legacy scale 1, so stored runs replay bit for bit.
    net = ctl.Network(arch, parts.weights * spec.network.weight_scale)
    initial_targets = ctl.to_range(parts.initial, ranges)
    n_steps = spec.episode.steps if steps is None else steps
    ep = spec.episode
    kp, tau = spec.actuator.kp, spec.actuator.max_torque
    min_z, max_yaw = fall_height(spec), ep.max_yaw

    world = world or process_world()
    slope = disturbance.slope if disturbance is not None else 0.0
    world.build(spec, build_urdf(spec.body, morph, tau, spec.physics.merge_fixed_links), visual_ground=on_step is not None, slope=slope)

    # The sensor and motor maps are linear; precomputed so a step costs few operations.
    lo, hi = ranges[:, 0], ranges[:, 1]
    sense_gain, sense_offset = 2.0 / (hi - lo), -1.0 - 2.0 * lo / (hi - lo)
    if spec.actuator.output_map == "range":
        motor_gain = 0.5 * (hi - lo)
        motor_offset = lo + motor_gain
    else:  # a pure scale: output 0 is the joint at 0 (straight), and targets may lie past a stop
        motor_gain = np.maximum(np.abs(lo), np.abs(hi))
        motor_offset = np.zeros(6)
    measure = ep.fitness
    feet_fitness = measure != "waist"
    tol = ep.touch_tolerance

    # Disturbances, in the forms the loop takes. Noise is drawn here, all at once, for every step the
    # networks could drive: a Generator's normals come in the same stream whether drawn 6 at a time
    # or as one array, so each step sees what per-step draws would give it (unused rows change nothing).
    # The spec's own noise (episode.sensor_noise) is part of its world: every episode under it has it.
    rows = max(n_steps - ep.initial_command_steps, 0)
    noise = pushes = None
    if ep.sensor_noise:
        noise = np.random.default_rng(ep.sensor_noise_seed).normal(0.0, ep.sensor_noise, (rows, 6))
    if disturbance is not None:
        if disturbance.sensor_noise:
            extra = np.random.default_rng(disturbance.seed).normal(0.0, disturbance.sensor_noise, (rows, 6))
            noise = extra if noise is None else noise + extra
        kept = sorted((int(t), f) for t, f in disturbance.pushes.items()
                      if 0 <= t < n_steps and t == int(t))  # the steps `t in pushes` finds
        if kept:
            pushes = np.array([(t, *map(float, f)) for t, f in kept], dtype=float)
    cols = _record_columns(arch.hidden_size)
    rec = np.zeros((n_steps, cols["hidden"][0].stop)) if record else None
    callback = None
    if on_step is not None:
        def callback(t, position, orientation, angles, velocities, contact):
            on_step(world, t, BodyState(np.array(angles), list(velocities), position, orientation, contact))

    steps_run, reason, x0, x_end, feet0, feet_end = native.run(loop, native.LoopArgs(
        client=world.native_client(), body=world.robot, ground=world.ground, positions=tuple(world.positions),
        dofs=tuple(world.dofs), feet=tuple(world.feet), input_layout=_INPUT_LAYOUT[arch.controller],
        n_nets=arch.n_nets, n_inputs=arch.n_inputs, n_hidden=arch.n_hidden, cross=arch.cross,
        w_hidden=net.w_hidden, w_output=net.w_output, initial_targets=initial_targets,
        initial_outputs=np.ascontiguousarray(parts.initial), sense_gain=sense_gain, sense_offset=sense_offset,
        motor_gain=motor_gain, motor_offset=motor_offset, kp=kp, max_torque=tau, fall_height=min_z, max_yaw=max_yaw,
        steps=n_steps, initial_command_steps=ep.initial_command_steps, airborne_check_from=ep.airborne_check_from,
        read_feet=arch.uses_global_sensors or feet_fitness, position_input_scale=spec.network.position_input_scale,
        touch_tolerance=native.NO_TOLERANCE if tol is None else tol, merged_feet=world.foot_offset is not None,
        foot_offset=world.foot_offset or 0.0, time_step=spec.physics.time_step, record=rec, noise=noise,
        pushes=pushes, on_step=callback, world_frame=WORLD_FRAME, mirrored_heading=spec.network.heading_input == "mirrored"))
    traj = None
    if record:
        traj = {name: rec[:steps_run, at].reshape((steps_run,) + shape) for name, (at, shape) in cols.items()}
    return EpisodeResult(_fitness(reason, measure, x0, x_end, feet0, feet_end), steps_run, reason, traj)


def evaluate_chunk(spec: Spec, genomes: np.ndarray) -> np.ndarray:
    """Evaluate several genomes in this process; returns an (n, 3) array of fitness, steps, stop reason.

    This is the unit of work the executors ship to workers: plain arrays in, plain arrays out.
    """
    out = np.zeros((len(genomes), 3))
    for i, g in enumerate(genomes):
        r = evaluate(spec, g)
        out[i] = (r.fitness, r.steps, r.stop_reason)
    return out


def evaluate_chunk_recording(spec: Spec, genomes: np.ndarray, record_above: float) -> tuple[np.ndarray, dict[int, EpisodeResult]]:
    """`evaluate_chunk`, plus a recorded re-run of each genome whose fitness exceeds `record_above`.

    Such a genome may be the generation's new champion, whose trajectory the run stores. Recorded
    here, on the worker that found it and while the other workers are busy, it does not cost a
    serial re-run afterwards; the re-run is also the determinism check (same fitness, steps and
    stop reason). Returns the chunk's (n, 3) results and {index in chunk: recorded result}.
    """
    out = evaluate_chunk(spec, genomes)
    return out, {int(i): check_rerun(evaluate(spec, genomes[i], record=True), *out[i])
                 for i in np.flatnonzero(out[:, 0] > record_above)}


def check_rerun(result: EpisodeResult, fitness: float, steps: int, stop_reason: int) -> EpisodeResult:
    """`result`, a re-run of an evaluation that gave these figures; BipedgaError unless it gave them too."""
    if (result.fitness, result.steps, result.stop_reason) != (fitness, steps, stop_reason):
        raise BipedgaError(f"determinism broken: a re-run gave fitness {result.fitness!r} after {result.steps} steps "
                           f"({result.stop_name}), its evaluation {float(fitness)!r} after {int(steps)} steps "
                           f"({STOP_REASONS[int(stop_reason)]})")
    return result


def record_champion(spec: Spec, genome: np.ndarray, steps: int | None = None) -> EpisodeResult:
    """Evaluate with the full trajectory recorded (a picklable function for executors)."""
    return evaluate(spec, genome, record=True, steps=steps)


__all__ = ["JOINT_NAMES", "STOP_REASONS", "EpisodeResult", "Disturbance", "evaluate", "evaluate_chunk",
           "evaluate_chunk_recording", "check_rerun", "record_champion"]
