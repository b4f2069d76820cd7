"""Existence search (issue 13, step 1): is there a decoupled genome that walks for 5000 steps?

    .venv/bin/python -m studies.existence_search START.h5 --out results/existence [--seed 1] [--iterations 150]

CMA-ES (the `cma` package) over the whole genome, started from a stored champion (a screen's
stepper), genes clipped to [-1, 1] and rounded to the spec's decimals before every evaluation,
so every candidate is a genome the paper's GA could hold. Each candidate is simulated for
--steps steps with the champion's own stored spec; its search score is that episode's fitness
minus --penalty if it stopped early (a shaping used by the search only, never by evolution).
Every new best genome that passes studies/walker_check.py's walker test is written as a
champion file (OUT/walker.h5), which `bipedga replay` checks bit for bit.
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

import cma
import numpy as np

from bipedga import episode
from bipedga.executor import LocalExecutor
from bipedga.spec import dump_spec, load_spec, spec_from_text
from bipedga.store import read_champion, write_champion
from studies.walker_check import check


def score_chunk(spec_text: str, genomes: np.ndarray, steps: int, penalty: float) -> list[float]:
    spec = spec_from_text(spec_text)
    out = []
    for g in genomes:
        r = episode.evaluate(spec, g, steps=steps)
        out.append(r.fitness - (penalty if r.stop_reason != episode.COMPLETED else 0.0))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("start")
    ap.add_argument("--out", required=True)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--iterations", type=int, default=150)
    ap.add_argument("--steps", type=int, default=5000)
    ap.add_argument("--penalty", type=float, default=5.0)
    ap.add_argument("--sigma", type=float, default=0.15)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--spec", help="evaluate under this spec file instead of the start champion's stored spec")
    args = ap.parse_args()
    champ = read_champion(args.start, with_trajectory=False)
    spec = load_spec(args.spec) if args.spec else spec_from_text(champ.spec_text, source=args.start)
    decimals = spec.ga.decimals
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    def legal(x: np.ndarray) -> np.ndarray:
        return np.round(np.clip(x, -1.0, 1.0), decimals)

    es = cma.CMAEvolutionStrategy(champ.genome, args.sigma, {"seed": args.seed, "bounds": [-1, 1], "verbose": -9})
    executor = LocalExecutor(args.workers)
    text = dump_spec(spec)
    best = -np.inf
    try:
        for it in range(args.iterations):
            xs = es.ask()
            genomes = np.array([legal(x) for x in xs])
            chunks = [(text, genomes[i::args.workers], args.steps, args.penalty) for i in range(args.workers)]
            parts = executor.map(score_chunk, chunks)
            scores = np.empty(len(genomes))
            for i in range(args.workers):
                scores[i::args.workers] = parts[i]
            es.tell(xs, (-scores).tolist())
            k = int(np.argmax(scores))
            if scores[k] > best:
                best = float(scores[k])
                r = episode.evaluate(spec, genomes[k], record=True, steps=args.steps)
                ok, facts = check(r.trajectory, r.stop_name, args.steps)
                print(f"iteration {it}: best score {best:.3f} walker={ok} {facts}", flush=True)
                if ok:
                    result = episode.evaluate(spec, genomes[k], record=True)  # the spec's own episode length
                    stored = replace(champ, spec_text=text, genome=genomes[k], fitness=result.fitness, steps=result.steps,
                                     stop_reason=result.stop_reason, trajectory=result.trajectory)
                    write_champion(out / "walker.h5", stored)
                    np.savetxt(out / "walker_genome.txt", genomes[k][None, :], fmt="%.2f", delimiter=", ")
            if it % 10 == 0:
                print(f"iteration {it}: generation best {scores.max():.3f}, mean {scores.mean():.3f}", flush=True)
    finally:
        executor.close()


if __name__ == "__main__":
    main()
