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


#: A decoupled genome that walks for 5000 steps under bipedga's defaults (25.7 ul, 106 and 103
#: touch-downs, hips in anti-phase at τ_max 60; it was found at τ_max 45, where it walks 21.2 ul).
#: Found by results/existence_search.py (CMA-ES, seed 1, 42 iterations) from a champion of
#: screen 1 that walked 10.5 ul before falling at step 2395; genes in [-1, 1] with 2 decimals, as
#: the paper's GA holds them. Also stored as a champion file, results/existence/walker.h5 (and,
#: under the τ_max-45 spec it was found on, results/existence/walker_tau45.h5).
EXISTENCE_WALKER = (
    1.00, -0.36, -0.07, -0.78, 0.21, 0.21, 0.89, 0.19, 0.39, -0.46, -0.48, 0.99, 0.06, -0.75, -0.05, -0.93,
    0.90, 0.28, 0.68, 0.86, -0.57, 0.89, 0.56, -0.92, -0.64, -0.54, 0.61, -0.58, -0.95, 1.00, 0.98, 0.31,
    -0.79, -0.85, -0.71, 0.50, 0.76, 0.72, -0.01, 0.36, 0.64, 0.47, -0.85, -0.27, 0.23, -0.05, 0.06, -0.38,
    0.24, 0.42, 1.00, -0.09, -0.25, -0.55, -0.76, -0.74, 0.63, -0.36, -0.21, 0.60,
)


def existence_walker() -> np.ndarray:
    """The shipped decoupled walker (EXISTENCE_WALKER) as a genome."""
    return np.array(EXISTENCE_WALKER)
