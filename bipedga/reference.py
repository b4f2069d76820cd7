"""The reference step loop: episode.evaluate's loop in Python, with the network stepping and input filling it needs.

bipedga runs every episode through its compiled loop (bipedga/_loop.c); the product never calls
this module. It is the same loop in Python, operation for operation (InputBuffer fills the
inputs, SteppingNetwork steps the networks with ordered_dot's sums and the C library's tanh),
kept as the oracle tests/test_loop.py compares the compiled loop against bit for bit (every
trajectory field, disturbances included). A physics or sensing change made in _loop.c must be
made here too, and the comparison says whether the two still agree. Studies that feed a network
other inputs (studies/position_clock_shift.py) run it; benchmarks/throughput.py times it as
`python_loop`.
"""

from __future__ import annotations

import math

import numpy as np

from bipedga import controller as ctl
from bipedga.body import build_urdf, joint_ranges, morphology_from_genes
from bipedga.episode import AIRBORNE, COMPLETED, FALL, TRAJECTORY_FIELDS, TWIST, UNSTABLE, Disturbance, EpisodeResult, _fitness, fall_height, yaw_of
from bipedga.sim import World
from bipedga.spec import Spec


class InputBuffer:
    """Fills the (n_nets, n_inputs) input matrix from the scaled sensors, reusing one array.

    Per leg the inputs are [hip roll, hip pitch, knee, touch] of the network's own leg, then,
    by architecture: global_sensing adds [WO, WP, FP (own foot)]; both_sides adds the other
    leg's four; monolithic has one network fed [6 joint angles in JOINT_NAMES order, left touch, right touch].
    """

    def __init__(self, a: ctl.Architecture, out: np.ndarray | None = None) -> None:
        self.controller = a.controller
        self.x = np.zeros((a.n_nets, a.n_inputs)) if out is None else out  # e.g. Network.inputs

    def fill(self, angles: np.ndarray, touch: np.ndarray, wo: float = 0.0, wp: float = 0.0,
             fp: np.ndarray | None = None) -> np.ndarray:
        """angles: 6 scaled joint angles in JOINT_NAMES order; touch: (left, right) in {-1, +1};
        wo: waist yaw deviation, one value or (left, right); wp: waist forward position;
        fp: (left, right) forward foot positions."""
        x, c = self.x, self.controller
        if c is ctl.Controller.monolithic:
            x[0, :6] = angles
            x[0, 6:] = touch
            return x
        x[:, :3] = angles.reshape(2, 3)
        x[:, 3] = touch
        if c is ctl.Controller.global_sensing:
            x[:, 4] = wo
            x[:, 5] = wp
            x[:, 6] = (0.0, 0.0) if fp is None else fp
        elif c is ctl.Controller.both_sides:
            x[0, 4:] = x[1, :4]
            x[1, 4:] = x[0, :4]
        return x


def network_inputs(a: ctl.Architecture, angles: np.ndarray, touch: np.ndarray,
                   wo: float = 0.0, wp: float = 0.0, fp: np.ndarray | None = None) -> np.ndarray:
    """The (n_nets, n_inputs) input matrix from scaled sensors (a fresh array; see InputBuffer)."""
    return InputBuffer(a).fill(np.asarray(angles, dtype=float), np.asarray(touch, dtype=float), wo, wp, fp).copy()


class SteppingNetwork(ctl.Network):
    """The networks with their recurrent state, stepped in Python as the compiled loop steps them;
    `step` maps inputs to 6 motor outputs in [-1, 1]."""

    def __init__(self, a: ctl.Architecture, weights: np.ndarray) -> None:
        super().__init__(a, weights)
        h, n = a.n_hidden, a.n_inputs
        self._z = np.zeros((a.n_nets, n + 1 + h * (2 if a.cross else 1)))
        self._z[:, n] = 1.0
        self._zh = np.zeros((a.n_nets, h + 1))
        self._zh[:, h] = 1.0  # the hidden layer's bias neuron
        self._a = np.zeros((a.n_nets, h))  # hidden activations
        self._n = n
        #: The input slots of the packed vector: an InputBuffer filling this view saves a copy per step.
        self.inputs = self._z[:, :n]

    @property
    def hidden(self) -> np.ndarray:
        """(n_nets, n_hidden) hidden outputs of the last step."""
        return self._zh[:, :-1]

    def reset(self) -> None:
        self._zh[:, :-1] = 0.0

    def step(self, x: np.ndarray) -> np.ndarray:
        """One synchronous update from the (n_nets, n_inputs) inputs; returns 6 outputs in JOINT_NAMES order."""
        n, h = self._n, self.arch.n_hidden
        z = self._z
        if x is not self.inputs:
            z[:, :n] = x
        z[:, n + 1 : n + 1 + h] = self._zh[:, :-1]
        if self.arch.cross:
            z[:, n + 1 + h :] = self._zh[::-1, :-1]
        a = self._a
        ordered_dot(z, self.w_hidden, a)
        _tanh_into(a, self._zh[:, :-1])
        out = np.empty((self.arch.n_nets, self.w_output.shape[1]))
        ordered_dot(self._zh, self.w_output, out)
        _tanh_into(out, out)
        return out.reshape(-1)


def ordered_dot(z: np.ndarray, w: np.ndarray, out: np.ndarray) -> np.ndarray:
    """out = z @ w, summed over k = 0, 1, ... in that order with one rounding per multiply and add.

    Why not np.matmul: BLAS picks a kernel for the CPU it runs on, and kernels sum in orders
    of their own (with fused multiply-adds on some), so the same genome gave other bits on
    another machine (the monolithic champions of results/previous_defaults, measured). Every
    operation here is correctly rounded, so the result is the same on every IEEE machine, and
    the compiled loop (bipedga/_loop.c) does exactly these operations.
    """
    np.multiply(z[:, :1], w[0], out=out)
    for k in range(1, w.shape[0]):
        out += z[:, k : k + 1] * w[k]
    return out


def _tanh_into(a: np.ndarray, out: np.ndarray) -> None:
    """out = tanh(a) by the C library's scalar tanh, as the compiled loop computes it (numpy's
    vectorised tanh differs in the last bit between CPU generations)."""
    out[...] = np.reshape([math.tanh(v) for v in a.ravel().tolist()], out.shape)


def evaluate(spec: Spec, genome: np.ndarray, record: bool = False, steps: int | None = None,
             world: World | None = None, disturbance: Disturbance | None = None,
             on_step=None) -> EpisodeResult:
    """episode.evaluate, in Python; `world` defaults to a fresh one of its own (closed afterwards)."""
    own = world is None
    world = world or World()
    try:
        return _evaluate(spec, genome, record, steps, world, disturbance, on_step)
    finally:
        if own:
            world.close()


def _evaluate(spec, genome, record, steps, world, disturbance, on_step) -> EpisodeResult:
    arch = ctl.architecture(spec.controller)
    parts = ctl.split_genome(genome, spec.controller)
    morph = morphology_from_genes(parts.morphology, spec.body)
    ranges = joint_ranges(spec.body)
    net = SteppingNetwork(arch, parts.weights * spec.network.weight_scale)
    initial_targets = ctl.to_range(parts.initial, ranges)
    n_steps = spec.episode.steps if steps is None else steps
    ep = spec.episode
    kp, tau = spec.actuator.kp, spec.actuator.max_torque
    min_z, max_yaw = fall_height(spec), ep.max_yaw

    slope = disturbance.slope if disturbance is not None else 0.0
    world.build(spec, build_urdf(spec.body, morph, tau, spec.physics.merge_fixed_links), visual_ground=on_step is not None, slope=slope)
    noise_rng = np.random.default_rng(disturbance.seed) if disturbance is not None and disturbance.sensor_noise else None
    spec_noise_rng = np.random.default_rng(spec.episode.sensor_noise_seed) if spec.episode.sensor_noise else None  # the spec's own
    pushes = disturbance.pushes if disturbance is not None else {}

    lo, hi = ranges[:, 0], ranges[:, 1]
    sense_gain, sense_offset = 2.0 / (hi - lo), -1.0 - 2.0 * lo / (hi - lo)
    if spec.actuator.output_map == "range":
        motor_gain = 0.5 * (hi - lo)
        motor_offset = lo + motor_gain
    else:
        motor_gain = np.maximum(np.abs(lo), np.abs(hi))
        motor_offset = np.zeros(6)
    measure = ep.fitness
    feet_fitness = measure != "waist"
    pos_scale = spec.network.position_input_scale
    mirrored_heading = spec.network.heading_input == "mirrored"

    state = world.read(record)
    x0 = state.position[0]
    yaw0 = yaw_of(state.orientation)
    need_feet = arch.uses_global_sensors or record
    feet0 = world.foot_positions() if need_feet or feet_fitness else None
    traj = {k: np.zeros((n_steps,) + s) for k, s in TRAJECTORY_FIELDS.items()} if record else None
    hidden_log = np.zeros((n_steps, arch.hidden_size)) if record else None

    inputs = InputBuffer(arch, out=net.inputs)
    touch = np.zeros(2)
    scaled_buf, target_buf, velocity_buf = np.zeros(6), np.zeros(6), np.zeros(6)
    noisy = noise_rng is not None or spec_noise_rng is not None
    global_sensing = arch.uses_global_sensors
    n_initial = ep.initial_command_steps
    airborne_from = ep.airborne_check_from

    reason = COMPLETED
    t = 0
    dt = spec.physics.time_step
    feet = feet0
    motor = parts.initial
    yaw = yaw0
    for t in range(n_steps):
        angles = state.angles
        if t < n_initial:
            targets = initial_targets
        else:
            scaled = np.multiply(angles, sense_gain, out=scaled_buf)
            scaled += sense_offset
            if noisy:
                row = spec_noise_rng.normal(0.0, ep.sensor_noise, 6) if spec_noise_rng is not None else None
                if noise_rng is not None:
                    extra = noise_rng.normal(0.0, disturbance.sensor_noise, 6)
                    row = extra if row is None else row + extra
                scaled = scaled + row
            touch[0] = 1.0 if state.contact[0] else -1.0
            touch[1] = 1.0 if state.contact[1] else -1.0
            if global_sensing:
                if mirrored_heading:  # the left leg's network (row 0) sees +yaw, a turn toward its side
                    wo = min(max(yaw - yaw0, -max_yaw), max_yaw)
                    wo = np.array([wo, -wo])
                else:
                    wo = min(abs(yaw - yaw0), max_yaw)
                x = inputs.fill(scaled, touch, wo, (state.position[0] - x0) * pos_scale, (feet[:, 0] - feet0[:, 0]) * pos_scale)
            else:
                x = inputs.fill(scaled, touch)
            motor = net.step(x)
            targets = np.multiply(motor, motor_gain, out=target_buf)
            targets += motor_offset
        velocity = np.subtract(targets, angles, out=velocity_buf)
        velocity *= kp
        world.drive(velocity.tolist(), tau)
        if t in pushes:
            world.apply_push(pushes[t])
        world.step()
        state = world.read(record)
        yaw = yaw_of(state.orientation)
        if need_feet:
            feet = world.foot_positions()
        if on_step is not None:
            on_step(world, t, state)

        if record:
            traj["time"][t] = (t + 1) * dt
            traj["waist_position"][t] = state.position
            traj["waist_orientation"][t] = state.orientation
            traj["yaw"][t] = yaw
            traj["joint_angle"][t] = state.angles
            traj["joint_velocity"][t] = state.velocities
            traj["joint_target"][t] = targets
            traj["motor_output"][t] = motor
            traj["foot_contact"][t] = state.contact
            traj["foot_position"][t] = feet
            hidden_log[t] = net.hidden.reshape(-1)

        px, py, z = state.position
        if not (math.isfinite(z) and math.isfinite(px) and math.isfinite(py)) or abs(z) > 1e3 or abs(px) > 1e4 or abs(py) > 1e4:
            reason = UNSTABLE
            break
        if z < min_z:
            reason = FALL
            break
        if abs(yaw - yaw0) > max_yaw:
            reason = TWIST
            break
        if t >= airborne_from and not (state.contact[0] or state.contact[1]):
            reason = AIRBORNE
            break

    steps_run = t + 1 if n_steps > 0 else 0
    feet_end = world.foot_positions()[:, 0] if feet_fitness and reason != UNSTABLE else None
    fitness = _fitness(reason, measure, x0, state.position[0], None if feet0 is None else feet0[:, 0], feet_end)
    if record:
        traj = {k: v[:steps_run] for k, v in traj.items()}
        traj["hidden"] = hidden_log[:steps_run]
    return EpisodeResult(fitness, steps_run, reason, traj)
