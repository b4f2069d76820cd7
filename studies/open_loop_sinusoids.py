"""How far can the body walk at all? Open-loop hip sinusoids (no network) for several torque ceilings.

    .venv/bin/python -m studies.open_loop_sinusoids 20 30 45 60

For each tau_max, a grid of gaits is driven directly through the actuators for 2000 steps,
with the evaluation's own stop rules: hip pitch L = A sin(wt), R = -A sin(wt) (anti-phase),
hip roll L = B sin(wt + phi), R = -B sin(wt + phi), knees straight. Prints the best forward
distance of a gait that completed 2000 steps. This is the evidence behind the default
tau_max (results/README.md): walking must pay clearly more than a forward fall (~3.4 ul).
"""

from __future__ import annotations

import itertools
import math
import sys

import numpy as np

from bipedga.body import build_urdf, morphology_from_genes
from bipedga.episode import fall_height, yaw_of
from bipedga.sim import World
from bipedga.spec import Spec

AMPLITUDES = (0.2, 0.45)  # hip pitch, rad
ROLLS = (0.05, 0.1, 0.2)  # hip roll, rad
FREQUENCIES = (0.5, 1.0, 2.0)  # Hz
PHASES = (0.0, math.pi / 2, math.pi, -math.pi / 2)  # roll relative to pitch


def run(world: World, spec: Spec, a: float, b: float, freq: float, phase: float) -> tuple[float, int, bool]:
    tau, kp, dt = spec.actuator.max_torque, spec.actuator.kp, spec.physics.time_step
    world.build(spec, build_urdf(spec.body, morphology_from_genes(np.zeros(3), spec.body), tau, spec.physics.merge_fixed_links))
    state = world.read()
    for t in range(spec.episode.steps):
        w = 2 * math.pi * freq * t * dt
        target = np.array([b * math.sin(w + phase), a * math.sin(w), 0.0, -b * math.sin(w + phase), -a * math.sin(w), 0.0])
        world.drive((kp * (target - state.angles)).tolist(), tau)
        world.step()
        state = world.read()
        if (state.position[2] < fall_height(spec) or abs(yaw_of(state.orientation)) > spec.episode.max_yaw
                or (t >= spec.episode.airborne_check_from and not any(state.contact))):
            return state.position[0], t + 1, False
    return state.position[0], spec.episode.steps, True


def main() -> None:
    world = World()
    for tau in [float(v) for v in sys.argv[1:]] or [20.0, 30.0, 45.0]:
        spec = Spec().with_overrides(actuator={"max_torque": tau})
        results = [(run(world, spec, *g), g) for g in itertools.product(AMPLITUDES, ROLLS, FREQUENCIES, PHASES)]
        done = [(r[0], g) for r, g in results if r[2]]
        best = max(done, default=(float("nan"), None))
        print(f"tau_max {tau:5.1f}: {len(done):2d} of {len(results)} gaits complete 2000 steps; "
              f"best distance {best[0]:6.2f} ul (A, B, f, phase = {best[1]})")


if __name__ == "__main__":
    main()
