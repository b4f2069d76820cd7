"""Hand-made genomes with known behaviour, for checks, benchmarks and teaching (pure numpy)."""

from __future__ import annotations

import numpy as np

from bipedga import controller as ctl
from bipedga.spec import Controller


def standing(controller: Controller | str = Controller.decoupled) -> np.ndarray:
    """A genome that stands still: hips held at 0, knees driven to their straight end.

    Every hidden neuron has bias +1 and a self-connection of +1, so it settles at about
    0.76; the knee output sums all of them with weight +1 (output about 0.96, knee about
    -0.03 rad); roll and pitch outputs have zero weights (output 0, the middle of a
    symmetric range). Initial commands: roll 0, pitch 0, knee straight.
    """
    a = ctl.architecture(controller)
    h, n = a.n_hidden, a.n_inputs
    w_in = np.zeros((h, n + 1))
    w_in[:, n] = 1.0
    blocks = [w_in.ravel(), np.eye(h).ravel()]
    if a.cross:
        blocks.append(np.zeros(h * h))
    w_out = np.zeros((a.n_outputs, h + 1))
    w_out[[i for i, name in enumerate(a.output_names) if name.endswith("knee")], :] = 1.0
    blocks += [w_out.ravel(), np.zeros(ctl.N_MORPHOLOGY), np.array([0.0, 0.0, 1.0, 0.0, 0.0, 1.0])]
    return np.concatenate(blocks)


#: A decoupled genome that walks for 5000 steps under bipedga's defaults (27.8 ul, 32 and 31
#: touch-downs, hips 2.92 rad apart; 111.8 ul in 20000 steps, and in 20 of 20 re-runs perturbed
#: by 1e-9, studies/perturbed_twins.py). Found by the paper's GA under these defaults: the final champion
#: of results/decoupled's replicate 0 (seed 2003, population 200, 300 generations, weight = gene).
#: The walker shipped before the defaults changed on 2026-12-20 (weight = gene x 3, torque 60),
#: found by studies/existence_search.py (CMA-ES) from a screen-1 champion, is kept with its own
#: spec as results/existence/walker_w3_tau60.h5. Also stored as results/existence/walker.h5.
EXISTENCE_WALKER = (
    0.95, 0.06, 0.54, -0.83, -0.83, 0.23, -0.08, -0.78, -0.24, 0.54, -0.38, -0.57, 0.93, -0.28, 0.98, -0.51,
    0.14, 0.94, 0.64, 0.67, 0.49, 0.75, 0.35, 0.62, 0.68, -0.07, -0.94, -0.39, 0.54, -0.35, 0.09, 0.98,
    -0.76, 0.12, 0.98, 0.95, -0.55, -0.30, 0.38, 0.46, 0.04, 0.77, 0.80, 0.76, -0.61, -0.17, 0.64, -0.85,
    0.99, 0.94, 0.86, -0.13, 0.28, -0.60, 0.54, -0.39, 0.35, -0.04, -0.43, 0.96,
)


def existence_walker() -> np.ndarray:
    """The shipped decoupled walker (EXISTENCE_WALKER) as a genome."""
    return np.array(EXISTENCE_WALKER)
