"""Gait analysis on synthetic trajectories whose answers are known."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bipedga import analysis
from bipedga.episode import TRAJECTORY_FIELDS

DT = 0.008
PERIOD = 100  # steps per stride of the synthetic walker
LEFT_STANCES = [(0, 60)] + [(100 * k, 100 * k + 60) for k in range(1, 20)]
RIGHT_STANCES = [(100 * k + 50, 100 * k + 110) for k in range(20)]


def walker(n: int = 2000, speed: float = 0.5, phase: float = math.pi, flicker: bool = True) -> dict[str, np.ndarray]:
    """A synthetic straight walker: alternating 60-step stances every 50 steps, hips swinging with a phase lag."""
    traj = {k: np.zeros((n,) + s) for k, s in TRAJECTORY_FIELDS.items()}
    t = (np.arange(n) + 1) * DT
    traj["time"] = t
    traj["waist_position"][:, 0] = speed * (t - DT)  # the first sample is the origin
    traj["waist_position"][:, 2] = 3.4
    traj["waist_orientation"][:, 3] = 1.0
    w = 2 * math.pi / (PERIOD * DT)
    traj["joint_angle"][:, 1] = 0.3 * np.sin(w * t)
    traj["joint_angle"][:, 4] = 0.3 * np.sin(w * t + phase)
    traj["joint_velocity"][:, 1] = 0.3 * w * np.cos(w * t)
    traj["joint_velocity"][:, 4] = 0.3 * w * np.cos(w * t + phase)
    for k, stances in enumerate((LEFT_STANCES, RIGHT_STANCES)):
        for s, e in stances:
            s, e = min(s, n), min(e, n)
            traj["foot_contact"][s:e, k] = 1.0
            # Each foot is placed 0.4 ul ahead per stride and stays put while down.
            traj["foot_position"][s:e, k, 0] = 0.4 * (s // PERIOD) + 0.2 * k
            traj["foot_position"][s:e, k, 1] = 0.8 if k == 0 else -0.8
        if flicker and n > 200:
            traj["foot_contact"][120, 0] = 0.0  # a one-step gap inside a stance
            traj["foot_contact"][180:182, 0] = 1.0  # a two-step blip in a swing
    traj["hidden"] = np.zeros((n, 8))
    return traj


def test_debounce_removes_short_gaps_and_blips_only():
    c = np.array([1, 1, 1, 0, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 1, 1, 0, 0, 0, 1, 1, 1], dtype=float)
    out = analysis.debounce(c, 3)
    expect = [1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 0, 0, 0, 1, 1, 1]
    assert out.tolist() == [bool(v) for v in expect]


def test_known_footstep_sequence():
    traj = walker(1000)
    steps = analysis.footsteps(traj)
    left = [f for f in steps if f.foot == "left"]
    right = [f for f in steps if f.foot == "right"]
    assert [(f.touchdown_step, f.liftoff_step) for f in left] == [(s, e) for s, e in LEFT_STANCES[:10]]
    assert [(f.touchdown_step, f.liftoff_step) for f in right[:-1]] == [(s, e) for s, e in RIGHT_STANCES[:9]]
    assert right[-1].touchdown_step == 950 and right[-1].liftoff_step is None and math.isnan(right[-1].duration)
    assert left[0].initial and not any(f.initial for f in left[1:] + right)
    assert left[1].touchdown_time == pytest.approx(101 * DT) and left[1].duration == pytest.approx(60 * DT)
    assert (left[3].x, left[3].y) == pytest.approx((1.2, 0.8))
    assert (right[2].x, right[2].y) == pytest.approx((1.0, -0.8))
    assert [f.touchdown_step for f in steps[:4]] == [0, 50, 100, 150]


def test_step_timing_duty_factor_and_length():
    g = analysis.analyse(walker(2000))
    assert g.touchdowns == (19, 20)
    assert g.step_period == pytest.approx(50 * DT)
    assert g.stride_period == pytest.approx(100 * DT)
    assert g.step_length == pytest.approx(0.2)
    assert g.duty_factor == pytest.approx((0.6, 0.6))
    assert g.double_support == pytest.approx(0.2)
    assert g.frequency == pytest.approx(1 / (PERIOD * DT), rel=0.01)


@pytest.mark.parametrize("phase", [math.pi, math.pi / 2, 0.0, -math.pi / 3])
def test_phase_difference_of_sinusoids(phase):
    rng = np.random.default_rng(0)
    n, f = 2345, 1.37  # not a whole number of cycles in the window
    t = np.arange(n) * DT
    left = 0.2 * np.sin(2 * math.pi * f * t) + 0.01 * rng.normal(size=n) + 0.05
    right = 0.15 * np.sin(2 * math.pi * f * t + phase) + 0.01 * rng.normal(size=n)
    dphi, freq = analysis.phase_difference(left, right, DT)
    assert freq == pytest.approx(f, rel=0.01)
    assert dphi == pytest.approx(abs(phase), abs=0.02)


def test_anti_phase_walker_gives_pi_and_still_legs_give_nan():
    assert analysis.analyse(walker(2000)).phase_difference == pytest.approx(math.pi, abs=1e-3)
    still = walker(2000)
    still["joint_angle"][:] = 0.0
    assert math.isnan(analysis.analyse(still).phase_difference)


def test_heading_and_drift():
    traj = walker(1000)
    traj["yaw"] = np.linspace(0.0, -0.5, 1000) + 0.1 * np.sin(np.linspace(0, 3 * math.pi, 1000))
    traj["waist_position"][:, 1] = np.linspace(0.0, 0.7, 1000) + 0.3
    g = analysis.analyse(traj)
    assert g.final_yaw == pytest.approx(-0.5 + 0.1 * math.sin(3 * math.pi), abs=1e-9)
    assert g.max_abs_yaw == pytest.approx(np.max(np.abs(traj["yaw"])), abs=1e-9)
    assert g.lateral_drift == pytest.approx(0.7)
    assert g.distance == pytest.approx(0.5 * 999 * DT)


def test_limit_cycle_regular_and_irregular():
    t = np.arange(3000) * DT
    w = 2 * math.pi * 1.5
    regular = analysis.limit_cycle(np.sin(w * t), w * np.cos(w * t), DT)
    assert regular.cycles >= 30 and regular.period == pytest.approx(1 / 1.5, rel=1e-3)
    assert regular.orbit_spread < 0.01 and regular.section_spread < 0.01 and regular.period_cv < 0.01
    rng = np.random.default_rng(1)
    amp = 1 + 0.5 * np.repeat(rng.uniform(-1, 1, 60), 50)  # a new amplitude every 50 steps
    irregular = analysis.limit_cycle(amp * np.sin(w * t), amp * w * np.cos(w * t), DT)
    assert irregular.orbit_spread > 10 * regular.orbit_spread + 0.05


def test_stable_walker_definition():
    good = analysis.analyse(walker(2000))
    assert good.stable, good.unstable_because
    assert good.final_alternations >= analysis.MIN_FINAL_ALTERNATIONS
    assert good.final_speed == pytest.approx(0.5)

    twisted = analysis.analyse(walker(2000), stop_reason="twist")
    assert not twisted.stable and "twist" in twisted.unstable_because[0]

    shuffler = walker(2000)
    shuffler["foot_contact"][1000:, :] = 1.0  # stands on both feet for the second half
    assert not analysis.analyse(shuffler).stable

    backwards = walker(2000, speed=-0.2)
    result = analysis.analyse(backwards)
    assert not result.stable and "forward speed" in result.unstable_because[0]


def test_short_and_degenerate_trajectories_do_not_crash():
    g = analysis.analyse(walker(5), stop_reason="fall")
    assert g.steps == 5 and not g.stable and math.isnan(g.step_period)
    summary = g.summary()
    assert summary["stable"] is False and summary["stop_reason"] == "fall"
    with pytest.raises(ValueError):
        analysis.analyse(walker(0))
