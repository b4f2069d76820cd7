"""Does a worker's memory grow over many episodes? RSS of one pool worker, sampled as it evaluates.

    .venv/bin/python benchmarks/worker_memory.py [--episodes 5000] [--steps 200] [--chunk 100]

Half the genomes stand still for every step (zero weights, straight knees), half are random
(most fall within a few dozen steps), so both full and short episodes are counted. The worker
is the same kind the evolve command uses (bipedga.executor.LocalExecutor, one process, no
recycling), so the numbers say how large run.recycle_after may safely be.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np
import psutil

from bipedga import controller as ctl
from bipedga.episode import evaluate_chunk
from bipedga.executor import LocalExecutor
from bipedga.spec import parse_spec


def _rss_of_worker(_: int) -> tuple[int, int]:
    """(pid, resident set size in bytes) of the worker running this task."""
    return os.getpid(), psutil.Process().memory_info().rss


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=5000)
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--chunk", type=int, default=100, help="episodes per task (RSS is sampled between tasks)")
    args = ap.parse_args()

    spec = parse_spec({"episode": {"steps": args.steps}, "run": {"workers": 1}}, source="benchmark")
    length = ctl.architecture(spec.controller).genome_length
    rng = np.random.default_rng(0)
    stand = np.zeros(length)
    stand[-6:] = [0.0, 0.0, 1.0, 0.0, 0.0, 1.0]  # initial commands: roll and pitch centred, knees straight

    ex = LocalExecutor(1)
    try:
        pid, rss0 = ex.map(_rss_of_worker, [(0,)])[0]
        ex.map(evaluate_chunk, [(spec, stand[None, :])])  # connect PyBullet, load the body once
        _, rss_warm = ex.map(_rss_of_worker, [(0,)])[0]
        print(f"worker {pid}: {rss0 / 2**20:.1f} MiB at start, {rss_warm / 2**20:.1f} MiB after its first episode")
        done, steps, t0 = 1, 0, time.perf_counter()
        while done < args.episodes:
            n = min(args.chunk, args.episodes - done)
            genomes = np.where(np.arange(n)[:, None] % 2 == 0, stand, np.round(rng.uniform(-1, 1, (n, length)), 2))
            res = ex.map(evaluate_chunk, [(spec, genomes)])[0]
            done += n
            steps += int(res[:, 1].sum())
            p, rss = ex.map(_rss_of_worker, [(0,)])[0]
            assert p == pid, "the worker was replaced; the measurement needs one process"
            if done % (10 * args.chunk) < args.chunk or done >= args.episodes:
                print(f"{done:6d} episodes ({steps} steps, {time.perf_counter() - t0:.0f} s): {rss / 2**20:.1f} MiB "
                      f"({(rss - rss_warm) / 2**20:+.1f} MiB since the first episode)", flush=True)
    finally:
        ex.close()


if __name__ == "__main__":
    main()
