"""Gait analysis of a recorded trajectory (pure numpy): footsteps, timing, phase, heading, limit-cycle regularity.

Input is a trajectory dict as `episode.evaluate(record=True)` returns and champion files store
(keys of `episode.TRAJECTORY_FIELDS` plus 'hidden'); sample t is the state after physics step t.
Positions and yaw are taken relative to the first sample (one step after the start pose), and
"forward" is +x, the start heading, as in the fitness.

Definitions
-----------
- Contact is the foot touch signal, debounced: gaps and blips shorter than `DEBOUNCE_STEPS`
  steps are removed (a rolling cylindrical foot flickers in and out of contact).
- A footstep is one run of debounced contact: touch-down at its first sample, lift-off after
  its last (None if the foot is still down at the end); its place is the foot's centre (x, y)
  at touch-down. A foot in contact from the first sample has not touched down (`initial`).
- The steady state is the last `STEADY_FRACTION` of the trajectory. Step period and length,
  duty factor, phase difference and orbit spread are measured over it.
- Phase difference: the dominant frequency of the two hip pitch angles (peak of their summed
  Hann-windowed spectra), then each signal's phase at that frequency by a least-squares sinusoid
  fit; reported as |phi_right - phi_left| wrapped into [0, pi] (0 in phase, pi anti-phase).
- Limit-cycle regularity of a joint: a Poincare section at upward crossings of the joint's mean
  angle (with hysteresis); `orbit_spread` is the RMS distance between successive orbits in
  (theta, theta_dot), each normalised by its standard deviation and resampled at
  `ORBIT_SAMPLES` points per cycle (0 is a perfectly repeating orbit, about 1.4 unrelated ones).

Stable walker
-------------
A re-run champion is a stable walker when all three hold:
  1. it survives the whole re-run: stop reason 'completed' (no fall, twist, airborne or unstable stop);
  2. it keeps stepping with alternating feet to the end: at least `MIN_FINAL_ALTERNATIONS`
     consecutive touch-down pairs by opposite feet within the last `FINAL_FRACTION` of the run;
  3. it keeps moving forward: the waist's forward speed over that last part is at least
     `MIN_FINAL_SPEED` ul/s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from itertools import pairwise

import numpy as np

from bipedga.body import JOINT_NAMES, SIDES

DEBOUNCE_STEPS = 3  # contact gaps and blips shorter than this many steps are flicker
STEADY_FRACTION = 0.5  # the steady state is this last fraction of a trajectory
FINAL_FRACTION = 0.25  # the stable-walker checks look at this last fraction
MIN_FINAL_ALTERNATIONS = 4  # alternating touch-down pairs needed in the final part
MIN_FINAL_SPEED = 0.05  # ul/s of forward waist progress needed in the final part (paper's walkers: ~0.5)
ORBIT_SAMPLES = 64  # points per cycle when comparing successive orbits
MIN_AMPLITUDE = 1e-3  # rad; a hip swinging less than this has no meaningful phase
HYSTERESIS = 0.1  # Poincare crossings must leave this many standard deviations around the mean
MIN_CYCLES = 2  # a rhythm must repeat at least this often in the steady state to have a phase

LEFT_HIP_PITCH = JOINT_NAMES.index("left_hip_pitch")
RIGHT_HIP_PITCH = JOINT_NAMES.index("right_hip_pitch")


@dataclass(frozen=True)
class Footstep:
    """One stance of one foot."""

    foot: str  # 'left' or 'right'
    touchdown_step: int
    liftoff_step: int | None  # first sample off the ground again; None if still down at the end
    touchdown_time: float  # s
    liftoff_time: float | None  # s
    x: float  # ul, foot centre at touch-down, relative to the waist's first position
    y: float
    initial: bool  # in contact from the first sample: standing, not a touch-down

    @property
    def duration(self) -> float:
        """Stance duration, s (NaN while the foot is still down at the end)."""
        return math.nan if self.liftoff_time is None else self.liftoff_time - self.touchdown_time


@dataclass(frozen=True)
class LimitCycle:
    """Regularity of one joint's steady-state orbit in (theta, theta_dot)."""

    cycles: int  # complete orbits between Poincare crossings
    period: float  # s, mean time between crossings (NaN with fewer than 1 cycle)
    period_cv: float  # standard deviation / mean of those times
    section_spread: float  # std of theta_dot at the crossings / std of theta_dot overall
    orbit_spread: float  # RMS distance between successive normalised orbits


@dataclass
class GaitAnalysis:
    """Everything `analyse` measures; lengths in ul, times in s, angles in rad."""

    steps: int
    duration: float
    stop_reason: str
    distance: float  # forward (+x) waist progress over the whole trajectory
    lateral_drift: float  # final sideways (y) waist offset, signed
    final_yaw: float
    max_abs_yaw: float
    footsteps: list[Footstep]
    touchdowns: tuple[int, int]  # (left, right) real touch-downs over the whole trajectory
    step_period: float  # steady state: median time between alternating touch-downs
    stride_period: float  # steady state: median time between touch-downs of the same foot
    step_length: float  # steady state: median advance between alternating touch-downs along the walking direction
    duty_factor: tuple[float, float]  # steady state: fraction of time each foot is down
    double_support: float  # steady state: fraction of time both feet are down
    phase_difference: float  # steady state: hip pitch left/right, in [0, pi]
    frequency: float  # Hz, dominant hip pitch frequency
    limit_cycles: dict[str, LimitCycle]
    final_alternations: int
    final_speed: float  # ul/s, forward speed over the final part
    unstable_because: list[str] = field(default_factory=list)

    @property
    def stable(self) -> bool:
        """The module docstring's stable-walker definition."""
        return not self.unstable_because

    @property
    def hip_orbit_spread(self) -> float:
        """Mean orbit spread of the two hip pitch joints (the paper's regularity of Figs 9, 16)."""
        values = [self.limit_cycles[JOINT_NAMES[j]].orbit_spread for j in (LEFT_HIP_PITCH, RIGHT_HIP_PITCH)]
        return float(np.mean(values)) if all(np.isfinite(values)) else math.nan

    def summary(self) -> dict[str, float | int | str | bool]:
        """Flat scalar view, for tables and CSV."""
        return {
            "steps": self.steps, "duration_s": self.duration, "stop_reason": self.stop_reason, "stable": self.stable,
            "distance_ul": self.distance, "lateral_drift_ul": self.lateral_drift, "final_yaw_rad": self.final_yaw,
            "max_abs_yaw_rad": self.max_abs_yaw, "touchdowns_left": self.touchdowns[0], "touchdowns_right": self.touchdowns[1],
            "step_period_s": self.step_period, "stride_period_s": self.stride_period, "step_length_ul": self.step_length,
            "duty_factor_left": self.duty_factor[0], "duty_factor_right": self.duty_factor[1],
            "double_support": self.double_support, "phase_difference_rad": self.phase_difference,
            "frequency_hz": self.frequency, "hip_orbit_spread": self.hip_orbit_spread,
            "final_alternations": self.final_alternations, "final_speed_ul_s": self.final_speed,
            "unstable_because": "; ".join(self.unstable_because),
        }


# -- contact and footsteps ---------------------------------------------------------------
def _runs(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Start and end (exclusive) indices of the True runs of a boolean vector."""
    padded = np.r_[False, mask, False].astype(np.int8)
    edges = np.diff(padded)
    return np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)


def debounce(contact: np.ndarray, min_steps: int = DEBOUNCE_STEPS) -> np.ndarray:
    """A boolean contact vector with gaps, then blips, shorter than min_steps removed."""
    c = np.asarray(contact) > 0.5
    if min_steps <= 1 or c.size == 0:
        return c.copy()
    out = c.copy()
    starts, ends = _runs(~out)
    for s, e in zip(starts, ends):
        if e - s < min_steps and s > 0 and e < out.size:  # a short gap between two contacts
            out[s:e] = True
    starts, ends = _runs(out)
    for s, e in zip(starts, ends):
        # A short contact at either end of the record may be cut off, not flicker: keep it.
        if e - s < min_steps and s > 0 and e < out.size:
            out[s:e] = False
    return out


def footsteps(traj: dict[str, np.ndarray], min_steps: int = DEBOUNCE_STEPS) -> list[Footstep]:
    """Every stance of both feet, sorted by touch-down time (left before right on ties)."""
    time = np.asarray(traj["time"], dtype=float)
    contact = np.asarray(traj["foot_contact"])
    feet = np.asarray(traj["foot_position"], dtype=float)
    origin = np.asarray(traj["waist_position"], dtype=float)[0, :2]
    steps: list[Footstep] = []
    for k, side in enumerate(SIDES):
        starts, ends = _runs(debounce(contact[:, k], min_steps))
        for s, e in zip(starts, ends):
            off = int(e) if e < len(time) else None
            x, y = feet[s, k, :2] - origin
            steps.append(Footstep(side, int(s), off, float(time[s]), None if off is None else float(time[off]),
                                  float(x), float(y), initial=bool(s == 0)))
    steps.sort(key=lambda f: (f.touchdown_step, SIDES.index(f.foot)))
    return steps


def _alternating_pairs(steps: list[Footstep]) -> list[tuple[Footstep, Footstep]]:
    real = [f for f in steps if not f.initial]
    return [(a, b) for a, b in pairwise(real) if a.foot != b.foot]


# -- phase -------------------------------------------------------------------------------
def dominant_frequency(signals: np.ndarray, dt: float, pad: int = 8) -> float:
    """Frequency (Hz) of the highest peak, DC excluded, of the summed Hann-windowed power spectra of the columns."""
    x = np.atleast_2d(np.asarray(signals, dtype=float).T).T
    n = x.shape[0]
    if n < 4:
        return math.nan
    x = (x - x.mean(axis=0)) * np.hanning(n)[:, None]
    nfft = pad * n  # zero-padding interpolates the spectrum, so the peak is located finely
    power = (np.abs(np.fft.rfft(x, nfft, axis=0)) ** 2).sum(axis=1)
    freqs = np.fft.rfftfreq(nfft, dt)
    low = pad * MIN_CYCLES  # slower than MIN_CYCLES per window is a trend, not a rhythm
    if low >= len(power):
        return math.nan
    return float(freqs[low + int(np.argmax(power[low:]))])


def phase_at(signal: np.ndarray, dt: float, frequency: float) -> tuple[float, float]:
    """(phase, amplitude) of the least-squares sinusoid a*cos(2 pi f t + phase) + c through the signal."""
    x = np.asarray(signal, dtype=float)
    t = np.arange(len(x)) * dt
    w = 2.0 * math.pi * frequency
    design = np.column_stack([np.cos(w * t), np.sin(w * t), np.ones_like(t)])
    (c, s, _), *_ = np.linalg.lstsq(design, x, rcond=None)
    # a*cos(wt + p) = a*cos(p)*cos(wt) - a*sin(p)*sin(wt)
    return math.atan2(-s, c), math.hypot(c, s)


def phase_difference(left: np.ndarray, right: np.ndarray, dt: float) -> tuple[float, float]:
    """(|phase(right) - phase(left)| wrapped into [0, pi], dominant frequency in Hz); NaN if either barely moves."""
    left, right = np.asarray(left, dtype=float), np.asarray(right, dtype=float)
    f = dominant_frequency(np.column_stack([left, right]), dt)
    if not math.isfinite(f) or f <= 0:
        return math.nan, math.nan
    pl, al = phase_at(left, dt, f)
    pr, ar = phase_at(right, dt, f)
    if min(al, ar) < MIN_AMPLITUDE:
        return math.nan, f
    d = (pr - pl + math.pi) % (2.0 * math.pi) - math.pi
    return abs(d), f


# -- limit cycles ------------------------------------------------------------------------
def _upward_crossings(theta: np.ndarray) -> np.ndarray:
    """Fractional sample indices where theta rises through its mean, each after a dip below mean - HYSTERESIS*std."""
    centre, band = float(np.mean(theta)), HYSTERESIS * float(np.std(theta))
    out = []
    armed = False
    for i in range(1, len(theta)):
        if theta[i] < centre - band:
            armed = True
        if armed and theta[i - 1] < centre <= theta[i]:
            out.append(i - 1 + (centre - theta[i - 1]) / (theta[i] - theta[i - 1]))
            armed = False
    return np.asarray(out)


def limit_cycle(theta: np.ndarray, theta_dot: np.ndarray, dt: float) -> LimitCycle:
    """Regularity of the orbit (theta, theta_dot) after Poincare sectioning (see the module docstring)."""
    theta, theta_dot = np.asarray(theta, dtype=float), np.asarray(theta_dot, dtype=float)
    nan = LimitCycle(0, math.nan, math.nan, math.nan, math.nan)
    if len(theta) < 4 or np.std(theta) < MIN_AMPLITUDE * 1e-2:
        return nan
    cross = _upward_crossings(theta)
    if len(cross) < 2:
        return nan
    idx = np.arange(len(theta))
    periods = np.diff(cross) * dt
    at_cross = np.interp(cross, idx, theta_dot)
    sd_dot = float(np.std(theta_dot))
    section = float(np.std(at_cross) / sd_dot) if sd_dot > 0 else math.nan
    sd_theta = float(np.std(theta))
    orbits = []
    for a, b in pairwise(cross):
        u = np.linspace(a, b, ORBIT_SAMPLES, endpoint=False)
        orbits.append(np.column_stack([np.interp(u, idx, theta) / sd_theta,
                                       np.interp(u, idx, theta_dot) / (sd_dot if sd_dot > 0 else 1.0)]))
    if len(orbits) >= 2:
        spread = float(np.mean([np.sqrt(np.mean(np.sum((p - q) ** 2, axis=1))) for p, q in pairwise(orbits)]))
    else:
        spread = math.nan
    return LimitCycle(len(orbits), float(periods.mean()), float(periods.std() / periods.mean()), section, spread)


# -- the whole analysis --------------------------------------------------------------------
def time_step(traj: dict[str, np.ndarray]) -> float:
    """The simulation time step of a trajectory (sample t is at time (t+1)*dt)."""
    time = np.asarray(traj["time"], dtype=float)
    return float(np.median(np.diff(time))) if len(time) > 1 else float(time[0])


def _median(values: list[float] | np.ndarray) -> float:
    return float(np.median(values)) if len(values) else math.nan


def analyse(traj: dict[str, np.ndarray], stop_reason: str = "completed") -> GaitAnalysis:
    """Measure a trajectory's gait; `stop_reason` is how its episode ended (stored beside the trajectory)."""
    n = len(traj["time"])
    if n == 0:
        raise ValueError("empty trajectory")
    dt = time_step(traj)
    pos = np.asarray(traj["waist_position"], dtype=float)
    rel = pos[:, :2] - pos[0, :2]
    yaw = np.unwrap(np.asarray(traj["yaw"], dtype=float))
    yaw = yaw - yaw[0]
    angles = np.asarray(traj["joint_angle"], dtype=float)
    velocities = np.asarray(traj["joint_velocity"], dtype=float)
    steps = footsteps(traj)

    steady = slice(min(n - 1, int(n * (1.0 - STEADY_FRACTION))), n)
    s0 = steady.start
    in_steady = [f for f in steps if f.touchdown_step >= s0 and not f.initial]
    pairs = [(a, b) for a, b in _alternating_pairs(steps) if a.touchdown_step >= s0]
    travel = rel[-1] - rel[s0]
    heading = travel / np.linalg.norm(travel) if np.linalg.norm(travel) > 1e-9 else np.array([1.0, 0.0])
    stride = []
    for side in SIDES:
        times = [f.touchdown_time for f in in_steady if f.foot == side]
        stride += list(np.diff(times))
    contact = np.column_stack([debounce(traj["foot_contact"][:, k]) for k in range(2)])[steady]
    dphi, freq = phase_difference(angles[steady, LEFT_HIP_PITCH], angles[steady, RIGHT_HIP_PITCH], dt)
    cycles = {name: limit_cycle(angles[steady, j], velocities[steady, j], dt) for j, name in enumerate(JOINT_NAMES)}

    f0 = min(n - 1, int(n * (1.0 - FINAL_FRACTION)))
    final_pairs = [(a, b) for a, b in _alternating_pairs(steps) if a.touchdown_step >= f0]
    final_time = (n - 1 - f0) * dt
    final_speed = float((pos[-1, 0] - pos[f0, 0]) / final_time) if final_time > 0 else math.nan

    why = []
    if stop_reason != "completed":
        why.append(f"stopped early ({stop_reason})")
    if len(final_pairs) < MIN_FINAL_ALTERNATIONS:
        why.append(f"{len(final_pairs)} alternating steps in the last {FINAL_FRACTION:.0%} (< {MIN_FINAL_ALTERNATIONS})")
    if not final_speed >= MIN_FINAL_SPEED:
        why.append(f"forward speed {final_speed:.3g} ul/s in the last {FINAL_FRACTION:.0%} (< {MIN_FINAL_SPEED})")

    return GaitAnalysis(
        steps=n, duration=float(n * dt), stop_reason=stop_reason,
        distance=float(rel[-1, 0]), lateral_drift=float(rel[-1, 1]),
        final_yaw=float(yaw[-1]), max_abs_yaw=float(np.max(np.abs(yaw))),
        footsteps=steps,
        touchdowns=tuple(sum(1 for f in steps if f.foot == side and not f.initial) for side in SIDES),
        step_period=_median([b.touchdown_time - a.touchdown_time for a, b in pairs]),
        stride_period=_median(stride),
        step_length=_median([float(np.dot([b.x - a.x, b.y - a.y], heading)) for a, b in pairs]),
        duty_factor=(float(contact[:, 0].mean()), float(contact[:, 1].mean())),
        double_support=float((contact[:, 0] & contact[:, 1]).mean()),
        phase_difference=dphi, frequency=freq, limit_cycles=cycles,
        final_alternations=len(final_pairs), final_speed=final_speed, unstable_because=why,
    )


# -- outcome classes of a re-run champion (what `bipedga sweep` counts) ---------------------
#: The classes, in the order the rules of `outcome` try them and the sweep tables list them.
OUTCOMES: tuple[str, ...] = ("walker", "stepper", "faller", "stander", "twister", "airborne", "unstable")
#: A stepper makes at least this many touch-down pairs by opposite feet over the whole re-run:
#: as many as a stable walker must still make in its last quarter, so one footfall while
#: tipping over (1 pair) or a stumble (2-3) is not counted as stepping, and a stepper is the
#: gait that a walker's own test would accept if only it lasted.
MIN_STEPPER_ALTERNATIONS = MIN_FINAL_ALTERNATIONS


def alternations(steps: list[Footstep]) -> int:
    """Consecutive touch-downs by opposite feet over a whole trajectory (standing contacts not counted)."""
    return len(_alternating_pairs(steps))


def outcome(gait: GaitAnalysis) -> str:
    """The outcome class of an analysed re-run, the first of these rules that holds:

    1. `unstable`: the simulation blew up (stop reason 'unstable'); nothing else it did means anything.
    2. `walker`: the stable-walker test of this module's docstring.
    3. `stepper`: at least MIN_STEPPER_ALTERNATIONS alternating touch-down pairs, but not a walker
       (it fell, twisted or hopped later, stopped stepping, or stepped without going forward):
       stepping is what a screen looks for, so it counts before how the re-run ended.
    4. `faller`, `twister`, `airborne`: stopped early by a fall, a twist, or both feet off the ground.
    5. `stander`: completed the re-run without stepping.
    """
    if gait.stop_reason == "unstable":
        return "unstable"
    if gait.stable:
        return "walker"
    if alternations(gait.footsteps) >= MIN_STEPPER_ALTERNATIONS:
        return "stepper"
    early = {"fall": "faller", "twist": "twister", "airborne": "airborne"}
    if gait.stop_reason in early:
        return early[gait.stop_reason]
    if gait.stop_reason != "completed":
        raise ValueError(f"unknown stop reason {gait.stop_reason!r}")
    return "stander"
