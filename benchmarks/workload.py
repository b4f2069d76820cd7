"""What the benchmarks time: genomes that run whole episodes, and the motor commands of their evaluations."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from bipedga import episode
from bipedga.body import build_urdf, morphology_from_genes
from bipedga.controller import split_genome
from bipedga.handmade import standing
from bipedga.sim import World
from bipedga.spec import Spec

HERE = Path(__file__).resolve().parent
FULL_EPISODE = HERE / "full_episode_genomes.json"  # evolved champions (results/) that run all 2000 steps


def bench_genomes(spec: Spec) -> list[np.ndarray]:
    """Genomes that run the whole episode, so early stops do not flatter the figures."""
    genomes = []
    if FULL_EPISODE.is_file():
        genomes = [np.array(g) for g in json.loads(FULL_EPISODE.read_text()).get(spec.controller.value, [])]
    return genomes + [standing(spec.controller)]


def logged_commands(spec: Spec, genomes: list[np.ndarray], world: World) -> list[tuple[np.ndarray, str, list[list[float]]]]:
    """(genome, URDF, motor commands) of each genome's evaluation, from its recording.

    The command of step t is kp (target_t - angle before step t), computed with the loop's
    operations (bipedga/reference.py: np.subtract, then *= kp) from the recorded targets and
    angles, so it is the very command the loop sent; the replays below check this (they must
    retrace the evaluation to its last bit).
    """
    tau, kp = spec.actuator.max_torque, spec.actuator.kp
    out = []
    for genome in genomes:
        parts = split_genome(genome, spec.controller)
        urdf = build_urdf(spec.body, morphology_from_genes(parts.morphology, spec.body), tau, spec.physics.merge_fixed_links)
        world.build(spec, urdf)
        before = world.read(False).angles  # the start pose, as the loop's first reading sees it
        tr = episode.evaluate(spec, genome, record=True, world=world).trajectory
        before = np.concatenate([before[None], tr["joint_angle"][:-1]])
        commands = []
        for target, angles in zip(tr["joint_target"], before):
            v = np.subtract(target, angles)
            v *= kp
            commands.append(v.tolist())
        out.append((genome, urdf, commands))
    return out
