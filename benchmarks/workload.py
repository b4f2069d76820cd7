"""What the benchmarks time: genomes that run whole episodes, and the motor commands of their evaluations."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from bipedga import episode
from bipedga.body import build_urdf, morphology_from_genes
from bipedga.controller import split_genome
from bipedga.sim import World
from bipedga.spec import Spec
from bipedga.store import read_champion

REPO = Path(__file__).resolve().parent.parent
#: The committed runs whose champions the benchmarks time (results/, trajectory-free champion files).
CHAMPION_RUNS = ("results/decoupled", "results/global_sensing")


def bench_genomes(spec: Spec, count: int = 4) -> list[np.ndarray]:
    """Up to `count` committed champions of the spec's controller that run the whole episode under `spec`.

    A genome that falls early would time world building, not stepping (an earlier fixed list of genomes
    did exactly that once the defaults changed: its one champion fell at step 12 and halved
    episode/physics). So each champion is evaluated under `spec` and kept only if it completes.
    """
    found = []
    for run in CHAMPION_RUNS:
        for path in sorted((REPO / run).glob("replicate-*/best.h5")):
            champ = read_champion(path, with_trajectory=False)
            if champ.controller != spec.controller.value:
                continue
            if episode.evaluate(spec, champ.genome).steps == spec.episode.steps:
                found.append(champ.genome)
            if len(found) == count:
                return found
    if not found:
        raise RuntimeError(f"no champion of {', '.join(CHAMPION_RUNS)} runs the whole {spec.episode.steps}-step episode "
                           f"with the {spec.controller.value} controller under this spec; the benchmark needs one")
    return found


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


#: A real converged generation the evolution benchmark resumes from: the last generation of the
#: confirmatory study's arm 1, replicate 0 (the shipped decoupled spec, population 200, generation 300),
#: written by `python -m benchmarks.workload EVOLUTION_FILE` (4 kB compressed: a converged generation is mostly copies).
CONVERGED = Path(__file__).resolve().parent / "converged_generation.npz"
CONVERGED_SPEC = REPO / "results" / "confirmatory" / "c1_decoupled" / "spec.yaml"


def converged_generation(population: int) -> tuple[Spec, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(spec, genomes, fitness, steps, stop reasons) of CONVERGED under the spec it ran, at `population`:
    its best in rank order when smaller than its own 200, repeated whole when larger (a population of
    copies, which breeds like one: only for measuring how the serial work grows with the population).
    Its champion is re-run first, so a stored generation that today's code no longer scores the same
    is refused instead of timed."""
    from bipedga import ga
    from bipedga.spec import load_spec

    spec = load_spec(CONVERGED_SPEC)
    data = np.load(CONVERGED)
    if str(data["spec_hash"]) != spec.science_hash():
        raise RuntimeError(f"{CONVERGED} was stored under spec {data['spec_hash']}, {CONVERGED_SPEC} is {spec.science_hash()}")
    order = np.resize(ga.rank(data["fitness"]), population)
    genomes, fitness, steps, reasons = (data[k][order] for k in ("genomes", "fitness", "steps", "stop_reason"))
    r = episode.evaluate(spec, genomes[0])
    if (r.fitness, r.steps) != (float(fitness[0]), int(steps[0])):
        raise RuntimeError(f"{CONVERGED}: its champion now gives {r.fitness!r} ul in {r.steps} steps, stored "
                           f"{float(fitness[0])!r} in {int(steps[0])}; rewrite it from a run of today's code")
    spec = spec.with_overrides(ga={"population": population})
    return spec, genomes, fitness, steps, reasons


def main() -> None:
    import argparse

    from bipedga import store

    ap = argparse.ArgumentParser(description="Store a run's last generation as the benchmark's converged generation.")
    ap.add_argument("evolution", type=Path, help="a complete replicate's evolution.h5")
    args = ap.parse_args()
    ev = store.read_evolution(args.evolution)
    g = ev.generations - 1
    np.savez_compressed(CONVERGED, genomes=ev.genomes[g], fitness=ev.fitness[g], steps=ev.steps[g],
                        stop_reason=ev.stop_reason[g], spec_hash=np.array(str(ev.attrs["spec_hash"])),
                        source=np.array(f"{args.evolution}, generation {g}"))
    print(f"{CONVERGED}: generation {g} of {args.evolution}")


if __name__ == "__main__":
    main()
