"""How saturated each champion's hidden neurons are, quarter by quarter of its stored evaluation (issue 13).

    .venv/bin/python -m studies.hidden_saturation RUN_DIR_OR_CHAMPION.h5...

For each champion file (a run's replicate-*/best.h5, or a file), from the trajectory it stores (its
evaluation, 2000 steps or until it stopped): the fraction of hidden-neuron samples with |output| > 0.99
in each quarter after the networks take over, and the mean over neurons of each output's standard
deviation in the first and last quarter (how much the neurons still swing). A rhythm that does not
depend on where the biped is keeps both flat; one driven by growing inputs (global sensing's positions,
in ul) saturates more as the biped travels.
"""

from __future__ import annotations

import sys

import numpy as np

from bipedga import store
from bipedga.rundir import evaluation_trajectory
from bipedga.spec import spec_from_text
from studies.walker_check import champions  # this folder's champion-file finder

SATURATED = 0.99


def quarters(hidden: np.ndarray, start: int) -> list[tuple[int, int]]:
    n = len(hidden)
    edges = np.linspace(start, n, 5).astype(int)
    return list(zip(edges[:-1], edges[1:]))


def main() -> None:
    print("champion,steps,saturated_q1,saturated_q2,saturated_q3,saturated_q4,swing_q1,swing_q4")
    for path in champions(sys.argv[1:]):
        champ = store.read_champion(path)
        spec = spec_from_text(champ.spec_text, source=str(path))
        take_over = spec.episode.initial_command_steps  # the networks drive from here
        h = evaluation_trajectory(champ, spec)["hidden"]  # committed champions keep no trajectory: re-made, checked
        qs = quarters(h, take_over)
        sat = [float(np.mean(np.abs(h[a:b]) > SATURATED)) for a, b in qs]
        swing = [float(np.mean(np.std(h[a:b], axis=0))) for a, b in (qs[0], qs[-1])]
        print(f"{path},{len(h)}," + ",".join(f"{x:.2f}" for x in sat) + "," + ",".join(f"{x:.3f}" for x in swing))


if __name__ == "__main__":
    main()
