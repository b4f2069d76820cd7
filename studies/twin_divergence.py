"""How fast do two almost identical walks of this body part? Twin re-runs, closed and open loop.

    .venv/bin/python -m studies.twin_divergence CHAMPION.h5... [--steps 3000] [--set SECTION.FIELD=VALUE ...]
    .venv/bin/python -m studies.twin_divergence --open-loop [--steps 3000] [--set ...]

Each walk is run twice: unperturbed, and with a perturbation of 1e-9 (a champion: Gaussian noise
of that std on its six angle sensors every step, episode.sensor_noise stream 5; open loop: the
left hip pitch target raised by 1e-9 rad at step 50). The distance between the twins' waist
positions is printed at a few steps, and its growth rate fitted where it is exponential (between
1e-12 and 1e-4 ul) in e-folds per simulated second. A gait on a stable limit cycle would keep the
twins together; a positive rate that no setting removes means the walks are chaotic, so a
deterministic re-run is one draw among the walks the gait can make (studies/perturbed_twins.py).

Open loop drives the body at the defaults' morphology (genes 0) through the actuators with the
hip sinusoids of studies/open_loop_sinusoids.py, knees straight, under the evaluation's stop rules.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from bipedga import episode
from bipedga.body import build_urdf, morphology_from_genes
from bipedga.episode import fall_height, yaw_of
from bipedga.sim import World
from bipedga.spec import Spec
from studies.perturbed_twins import twin_spec  # one twin's world: the spec with angle-sensor noise
from studies.walker_check import champion_runs, parse_sets  # this folder's champion loop and --set parser

EPS = 1e-9
# (hip pitch amplitude rad, hip roll amplitude rad, Hz, roll phase): three gaits that complete
# 2000 steps at torque 75 (the open-loop grid's best walkers).
OPEN_LOOP_GAITS = [(0.2, 0.2, 2.0, -math.pi / 2), (0.2, 0.1, 2.0, -math.pi / 2), (0.45, 0.1, 2.0, -math.pi / 2)]
MARKS = (100, 500, 1000, 2000)


def open_loop_walk(spec: Spec, gait: tuple[float, float, float, float], eps: float, steps: int) -> np.ndarray:
    """Waist positions of one open-loop walk; the left hip pitch target gets +eps at step 50."""
    a, b, freq, phase = gait
    tau, kp, dt = spec.actuator.max_torque, spec.actuator.kp, spec.physics.time_step
    world = World()  # a fresh client per walk: nothing cached carries from one twin to the other
    try:
        world.build(spec, build_urdf(spec.body, morphology_from_genes(np.zeros(3), spec.body), tau, spec.physics.merge_fixed_links))
        state, xs = world.read(), []
        for t in range(steps):
            w = 2 * math.pi * freq * t * dt
            target = np.array([b * math.sin(w + phase), a * math.sin(w), 0.0, -b * math.sin(w + phase), -a * math.sin(w), 0.0])
            if t == 50:
                target[1] += eps
            world.drive((kp * (target - state.angles)).tolist(), tau)
            world.step()
            state = world.read()
            xs.append(np.array(state.position))
            if (state.position[2] < fall_height(spec) or abs(yaw_of(state.orientation)) > spec.episode.max_yaw
                    or (t >= spec.episode.airborne_check_from and not any(state.contact))):
                break
        return np.array(xs)
    finally:
        world.close()


def champion_walk(spec: Spec, genome: np.ndarray, eps: float, steps: int) -> np.ndarray:
    if eps:
        spec = twin_spec(spec, eps, 5)
    return np.asarray(episode.evaluate(spec, genome, record=True, steps=steps).trajectory["waist_position"])


def report(label: str, a: np.ndarray, b: np.ndarray, dt: float) -> str:
    n = min(len(a), len(b))
    d = np.linalg.norm(a[:n] - b[:n], axis=1)
    window = np.flatnonzero((d > 1e-12) & (d < 1e-4))
    window = window[window >= 60]  # past the perturbation's own first steps
    rate = np.polyfit(window * dt, np.log(d[window]), 1)[0] if len(window) > 50 else float("nan")
    marks = " ".join(f"{t}:{d[t]:.0e}" for t in MARKS if t < n)
    return f"{label}: {len(a)}/{len(b)} steps, {a[-1, 0] - a[0, 0]:.1f} ul; gap {marks}; {rate:.2f} e-folds/s"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("champions", nargs="*")
    ap.add_argument("--open-loop", action="store_true")
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--set", action="append", default=[], metavar="SECTION.FIELD=VALUE")
    args = ap.parse_args()
    changes = parse_sets(args.set)
    if args.open_loop:
        spec = Spec().with_overrides(**changes) if changes else Spec()
        for g in OPEN_LOOP_GAITS:
            a, b = open_loop_walk(spec, g, 0.0, args.steps), open_loop_walk(spec, g, EPS, args.steps)
            print(report(f"open loop {tuple(round(v, 2) for v in g)}", a, b, spec.physics.time_step), flush=True)
    for path, champ, spec in champion_runs(args.champions, changes):
        a, b = champion_walk(spec, champ.genome, 0.0, args.steps), champion_walk(spec, champ.genome, EPS, args.steps)
        print(report(str(path), a, b, spec.physics.time_step), flush=True)


if __name__ == "__main__":
    main()
