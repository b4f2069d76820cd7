"""Can a leg network make a rhythm on its own? Random decoupled networks with their inputs held still.

    .venv/bin/python -m studies.intrinsic_oscillation [N]

N random genomes (the GA's initial distribution: genes uniform in [-1, 1], 2 decimals) drive
bipedga's own Network with the inputs of the standing start pose (every joint at 0, the foot on
the ground) held fixed for 1500 steps. A network still changing its outputs over the last 200
steps oscillates (or drifts) by itself; one that settles needs the body's feedback to make a
rhythm. Also printed: how many have a linearised recurrent gain, 0.5 * spectral radius of the
hidden-to-hidden weights (the sigmoid's slope is at most 0.5), above 1, the necessary condition
for self-sustained activity. Results: results/intrinsic_oscillation.txt.
"""

from __future__ import annotations

import sys

import numpy as np

from bipedga import controller as ctl
from bipedga import reference
from bipedga.body import joint_ranges
from bipedga.ga import random_genes
from bipedga.spec import Spec


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 5000
    spec = Spec()
    arch = ctl.architecture("decoupled")
    rng = np.random.default_rng(2003)
    genomes = random_genes(rng, (n, arch.genome_length), spec.ga.decimals)
    x = reference.network_inputs(arch, ctl.from_range(np.zeros(6), joint_ranges(spec.body)), np.ones(2))
    h = arch.n_hidden
    rec0 = h * (arch.n_inputs + 1)
    moving, gains = 0, []
    for g in genomes:
        parts = ctl.split_genome(g, "decoupled")
        net = reference.SteppingNetwork(arch, parts.weights)
        tail = np.array([net.step(x).copy() for _ in range(1500)][-200:])
        moving += bool(np.ptp(tail, axis=0).max() > 0.01)
        w_rec = parts.weights[rec0 : rec0 + h * h].reshape(h, h)
        gains.append(0.5 * np.abs(np.linalg.eigvals(w_rec)).max())
    gains = np.array(gains)
    print(f"{n} random decoupled networks, inputs of the standing pose held fixed for 1500 steps:")
    print(f"  outputs still moving over the last 200 steps (range > 0.01): {moving} ({moving / n:.2%})")
    print(f"  linearised recurrent gain 0.5*rho(W_rec): median {np.median(gains):.2f}, max {gains.max():.2f}, "
          f"above 1 in {np.mean(gains > 1):.2%}")


if __name__ == "__main__":
    main()
