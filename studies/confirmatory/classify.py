"""Every re-run the protocol (results/confirmatory/PROTOCOL.md, section 4) makes of one confirmatory champion.

`classify(path)` re-runs a committed champion file from its genome and stored spec and returns one
flat row: the walker classes of re-runs A-E, claim 2's heading error and drift, the divergence rate
(F), and claim 5's measures. Nothing here reads a stored trajectory: every number is re-made.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from bipedga import analysis, episode
from bipedga.body import JOINT_NAMES, morphology_from_genes
from bipedga.controller import split_genome
from bipedga.spec import Spec, spec_from_text
from bipedga.store import read_champion
from studies.perturbed_twins import twin_spec
from studies.walker_check import check

STEPS_A = 5000
STEPS_B = 20000
TWINS, TWIN_NOISE = 20, 1e-9
NOISE_LEVELS = (1e-3, 1e-2)
NOISE_STREAMS = (2612291, 2612292, 2612293)
DIVERGENCE_STEPS, DIVERGENCE_STREAM = 3000, 5
EVALUATION_STEPS = 2000
RIGHT_OUTPUTS = [JOINT_NAMES.index(n) for n in ("right_hip_roll", "right_hip_pitch", "right_knee")]


def _walks(spec: Spec, genome: np.ndarray, steps: int) -> tuple[bool, episode.EpisodeResult]:
    r = episode.evaluate(spec, genome, record=True, steps=steps)
    return check(r.trajectory, r.stop_name, steps)[0], r


def _prefix(traj: dict[str, np.ndarray], n: int) -> dict[str, np.ndarray]:
    return {k: v[:n] for k, v in traj.items()}


def divergence_rate(a: np.ndarray, b: np.ndarray, dt: float) -> float:
    """e-folds per simulated second of the twins' waist distance, fitted where it lies in [1e-12, 1e-4] ul from step 60 on."""
    n = min(len(a), len(b))
    d = np.linalg.norm(a[:n] - b[:n], axis=1)
    window = np.flatnonzero((d > 1e-12) & (d < 1e-4))
    window = window[window >= 60]
    return float(np.polyfit(window * dt, np.log(d[window]), 1)[0]) if len(window) > 50 else math.nan


def spectral_purity(traj: dict[str, np.ndarray], frequency: float, dt: float) -> float:
    """Mean over the right leg's three motor outputs (second half) of the variance share within one bin of `frequency`."""
    if not math.isfinite(frequency) or frequency <= 0:
        return math.nan
    out = np.asarray(traj["motor_output"])
    half = out[len(out) // 2:]
    shares = []
    for j in RIGHT_OUTPUTS:
        x = half[:, j] - half[:, j].mean()
        power = np.abs(np.fft.rfft(x)) ** 2
        power[0] = 0.0
        if power.sum() == 0:
            continue
        k0 = int(round(frequency * len(x) * dt))
        shares.append(power[max(1, k0 - 1):k0 + 2].sum() / power.sum())
    return float(np.mean(shares)) if shares else math.nan


def stance_difference(gait: analysis.GaitAnalysis, half_step: int) -> float:
    """Mean left stance minus mean right stance, s, over the stances that start in the second half."""
    means = []
    for foot in ("left", "right"):
        d = [s.duration for s in gait.footsteps if s.foot == foot and not s.initial
             and s.touchdown_step >= half_step and math.isfinite(s.duration)]
        means.append(np.mean(d) if d else math.nan)
    return float(means[0] - means[1])


def classify(path: Path) -> dict[str, object]:
    """One champion's row: re-runs A-F and the measures of claims 2, 4 and 5."""
    champ = read_champion(path, with_trajectory=False)
    spec = spec_from_text(champ.spec_text, source=str(path))
    g = champ.genome
    dt = spec.physics.time_step
    walker_a, a = _walks(spec, g, STEPS_A)
    gait = analysis.analyse(a.trajectory, a.stop_name)
    n_eval = min(EVALUATION_STEPS, a.steps)
    # The protocol's first definition: the walker test on the evaluation's 2000 steps alone.
    former_2000 = check(_prefix(a.trajectory, n_eval), "completed" if a.steps >= EVALUATION_STEPS else a.stop_name,
                        EVALUATION_STEPS)[0]
    # Amendment 1 (PROTOCOL.md): a walker of re-run A, or a gait that twists off after the
    # evaluation and passes the walker test over the steps before its twist.
    twisted_late = a.stop_name == "twist" and a.steps > EVALUATION_STEPS
    former = walker_a or (twisted_late and check(a.trajectory, "completed", a.steps)[0])
    yaw = np.asarray(a.trajectory["yaw"])
    pos = np.asarray(a.trajectory["waist_position"])
    forward = float(pos[-1, 0] - pos[0, 0])
    walker_b = _walks(spec, g, STEPS_B)[0]
    twins = sum(_walks(twin_spec(spec, TWIN_NOISE, s), g, STEPS_A)[0] for s in range(1, TWINS + 1))
    noisy = {level: sum(_walks(spec.with_overrides(episode={"sensor_noise": level, "sensor_noise_seed": s}), g, STEPS_A)[0]
                        for s in NOISE_STREAMS) for level in NOISE_LEVELS}
    base = episode.evaluate(spec, g, record=True, steps=DIVERGENCE_STEPS).trajectory["waist_position"]
    twin = episode.evaluate(twin_spec(spec, TWIN_NOISE, DIVERGENCE_STREAM), g, record=True,
                            steps=DIVERGENCE_STEPS).trajectory["waist_position"]
    morph = morphology_from_genes(split_genome(g, spec.controller).morphology, spec.body)
    return {
        "champion": str(path), "controller": spec.controller.value, "seed": spec.run.seed,
        "replicate": champ.replicate, "generation": champ.generation, "fitness": champ.fitness,
        "walker_5000": walker_a, "bipedga_outcome": analysis.outcome(gait), "stop_5000": a.stop_name,
        "steps_5000": a.steps, "distance_5000": forward, "gait_former": former, "gait_former_2000": former_2000,
        "heading_error": float(np.max(np.abs(yaw - 0.0))),  # the start pose's yaw is 0
        "drift": abs(float(pos[-1, 1] - pos[0, 1])) / forward if forward > 0 else math.nan,
        "twisted_off": a.stop_name == "twist", "walker_20000": walker_b, "twins_walking": twins,
        "noise_1e-3_walking": noisy[1e-3], "noise_1e-2_walking": noisy[1e-2],
        "divergence_per_s": divergence_rate(np.asarray(base), np.asarray(twin), dt),
        "left_minus_right_stance_s": stance_difference(gait, a.steps // 2),
        "motor_purity": spectral_purity(a.trajectory, gait.frequency, dt),
        "step_length_ul": gait.step_length,
        "lower_leg_radius": morph.lower_leg_radius, "upper_leg_radius": morph.upper_leg_radius,
        "waist_radius": morph.waist_radius,
    }
