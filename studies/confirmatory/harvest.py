"""Copy the finished replicates of the confirmatory runs into results/confirmatory/, as the protocol records them.

    .venv/bin/python -m studies.confirmatory.harvest RUNS_DIR [--out results/confirmatory]

For every arm directory under RUNS_DIR and every replicate whose evolution file is complete:
- `ARM/replicate-NN/best.h5`, the final champion, without its trajectory (a re-run re-makes it;
  the re-run is checked against the stored fitness before the file is written);
- `ARM/replicate-NN/generation-150.h5`, the champion of generation 150 (index 149), for arms
  that ran past it (arm 1's is the control of the reversal arms 6-9);
- `ARM/replicate-NN/fitness.csv`, the best, mean and median fitness of every generation, and the
  genomes it evaluated and the steps they ran (what the generation cost: benchmarks/throughput.py
  predicts the paper's table from these);
- `ARM/spec.yaml`, the arm's resolved spec as run.
Unfinished replicates are left alone. Running it again rewrites what it wrote, identically.
"""

from __future__ import annotations

import argparse
import csv
import shutil
from dataclasses import replace
from pathlib import Path

import numpy as np

from bipedga import episode, store
from bipedga.errors import BipedgaError
from bipedga.evolve import replicate_dir, simulated_per_generation
from bipedga.spec import load_spec, spec_from_text

CONTROL_GENERATION = 149  # 0-based: the 150th generation


def _checked_champion(spec_text: str, spec, replicate: int, generation: int, genome: np.ndarray,
                      fitness: float, where: str) -> store.Champion:
    r = episode.evaluate(spec, genome)
    if r.fitness != fitness:
        raise BipedgaError(f"{where}: re-run gives fitness {r.fitness!r}, the evolution file stores {fitness!r}")
    return store.Champion(spec_text, spec.controller.value, spec.run.seed, replicate, generation,
                          r.fitness, r.steps, r.stop_reason, np.asarray(genome, dtype=float), None)


def harvest_arm(run_dir: Path, out: Path) -> list[int]:
    """Copy every complete replicate of one arm; returns the replicates copied."""
    spec = load_spec(run_dir / "spec.yaml")
    out.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(run_dir / "spec.yaml", out / "spec.yaml")
    done = []
    for r in range(spec.run.replicates):
        evo_path = replicate_dir(run_dir, r) / "evolution.h5"
        if not evo_path.is_file():
            continue
        evo = store.read_evolution(evo_path)
        if evo.attrs.get("status") != "complete" or evo.generations < spec.ga.generations:
            continue
        target = out / replicate_dir(Path("."), r)
        target.mkdir(parents=True, exist_ok=True)
        best = store.read_champion(replicate_dir(run_dir, r) / "best.h5", with_trajectory=False)
        if not np.array_equal(best.genome, evo.champion_genome[-1]):
            raise BipedgaError(f"{evo_path}: best.h5 is not the last generation's champion")
        run_spec = spec_from_text(best.spec_text, source=str(best.path))
        _checked_champion(best.spec_text, run_spec, r, best.generation, best.genome, best.fitness, str(best.path))
        store.write_champion(target / "best.h5", replace(best, trajectory=None, path=None))
        if evo.generations > CONTROL_GENERATION + 1:
            g = CONTROL_GENERATION
            champ = _checked_champion(best.spec_text, run_spec, r, g, evo.champion_genome[g],
                                      float(evo.champion_fitness[g]), f"{evo_path} generation {g}")
            store.write_champion(target / "generation-150.h5", champ)
        with open(target / "fitness.csv", "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["generation", "best", "mean", "median", "evaluated", "steps_simulated"])
            for g, (evaluated, steps) in enumerate(simulated_per_generation(evo)):
                f = evo.fitness[g]
                w.writerow([g, repr(float(evo.champion_fitness[g])), repr(float(np.mean(f))), repr(float(np.median(f))),
                            evaluated, steps])
        done.append(r)
    return done


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", type=Path)
    ap.add_argument("--out", type=Path, default=Path("results/confirmatory"))
    args = ap.parse_args()
    for run_dir in sorted(p for p in args.runs.iterdir() if (p / "spec.yaml").is_file()):
        done = harvest_arm(run_dir, args.out / run_dir.name)
        print(f"{run_dir.name}: replicates {done or 'none'} complete and copied")


if __name__ == "__main__":
    main()
