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
