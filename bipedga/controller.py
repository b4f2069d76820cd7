"""The neural rhythm generators: architectures, genome layout, and the network update (pure numpy).

Every architecture is one or two recurrent networks of the paper's form (Eqs. 2-3):
inputs + bias -> fully recurrent hidden layer (it sees the current inputs and all hidden
outputs of the previous step, self-connections included) + bias -> outputs, every neuron
o = 2 / (1 + exp(-a)) - 1 = tanh(a / 2). Where there are two networks (one per leg) they
share one set of weights, and both see their leg's sensors in the same anatomical sign
convention, so identical inputs give mirror-symmetric motion.

Genome layout (length L = weights + 3 + 6):
    [ input->hidden weights, row-major (H rows, one per hidden neuron;
      columns: the inputs in `input_names` order, then the input bias),
      hidden->hidden recurrent weights, row-major (H x H; row = receiving neuron),
      (coupled only) other-leg hidden->hidden weights, row-major (H x H),
      hidden->output weights, row-major (outputs x (H + 1); last column the hidden bias),
      3 morphology genes: lower leg, upper leg, waist,
      6 initial motor commands in JOINT_NAMES order (left roll, pitch, knee, right roll, pitch, knee) ]
`gene_names(controller)` spells this out gene by gene.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bipedga.body import JOINT_NAMES
from bipedga.errors import BipedgaError
from bipedga.spec import Controller

N_MORPHOLOGY = 3
N_INITIAL = 6

_LEG = ("hip_roll", "hip_pitch", "knee", "touch")


@dataclass(frozen=True)
class Architecture:
    """Shape of one controller; `n_nets` networks share the weights."""

    controller: Controller
    n_nets: int
    input_names: tuple[str, ...]
    n_hidden: int
    output_names: tuple[str, ...]
    cross: bool  # coupled: each leg's hidden layer also sees the other leg's previous hidden outputs

    @property
    def n_inputs(self) -> int:
        return len(self.input_names)

    @property
    def n_outputs(self) -> int:
        return len(self.output_names)

    @property
    def n_weights(self) -> int:
        h = self.n_hidden
        return h * (self.n_inputs + 1) + h * h * (2 if self.cross else 1) + self.n_outputs * (h + 1)

    @property
    def genome_length(self) -> int:
        return self.n_weights + N_MORPHOLOGY + N_INITIAL

    @property
    def hidden_size(self) -> int:
        """Hidden neurons in the whole controller (both networks)."""
        return self.n_nets * self.n_hidden

    @property
    def uses_global_sensors(self) -> bool:
        return "WO" in self.input_names


def architecture(controller: Controller | str) -> Architecture:
    """The architecture of a controller name."""
    c = Controller(controller)
    leg_out = ("hip_roll", "hip_pitch", "knee")
    if c in (Controller.decoupled, Controller.coupled):
        return Architecture(c, 2, _LEG, 4, leg_out, cross=c is Controller.coupled)
    if c is Controller.global_sensing:
        return Architecture(c, 2, _LEG + ("WO", "WP", "FP"), 4, leg_out, cross=False)
    if c is Controller.both_sides:
        other = tuple(f"other_{n}" for n in _LEG)
        return Architecture(c, 2, _LEG + other, 4, leg_out, cross=False)
    inputs = tuple(n for n in JOINT_NAMES) + ("left_touch", "right_touch")
    return Architecture(c, 1, inputs, 3, JOINT_NAMES, cross=False)


def gene_names(controller: Controller | str) -> list[str]:
    """Name of every gene, in genome order."""
    a = architecture(controller)
    names = [f"w_in[h{i}<-{src}]" for i in range(a.n_hidden) for src in a.input_names + ("bias",)]
    names += [f"w_rec[h{i}<-h{j}]" for i in range(a.n_hidden) for j in range(a.n_hidden)]
    if a.cross:
        names += [f"w_cross[h{i}<-other_h{j}]" for i in range(a.n_hidden) for j in range(a.n_hidden)]
    names += [f"w_out[{o}<-{src}]" for o in a.output_names for src in [f"h{j}" for j in range(a.n_hidden)] + ["bias"]]
    names += [f"morph[{p}]" for p in ("lower_leg", "upper_leg", "waist")]
    names += [f"init[{j}]" for j in JOINT_NAMES]
    return names


def check_genome(genome: np.ndarray, controller: Controller | str) -> np.ndarray:
    """The genome as a float64 vector, or a BipedgaError naming what is wrong with it."""
    a = architecture(controller)
    g = np.asarray(genome, dtype=float)
    if g.ndim != 1 or g.shape[0] != a.genome_length:
        raise BipedgaError(f"genome for '{a.controller.value}' must have length {a.genome_length}, got shape {g.shape}")
    bad = np.flatnonzero(~np.isfinite(g))
    if bad.size:
        raise BipedgaError(f"genome value at index {bad[0]} is {g[bad[0]]} (must be finite)")
    out = np.flatnonzero(np.abs(g) > 1.0)
    if out.size:
        raise BipedgaError(f"genome value at index {out[0]} is {g[out[0]]} (must lie in [-1, 1])")
    return g


@dataclass(frozen=True)
class GenomeParts:
    """A genome split into its three parts."""

    weights: np.ndarray
    morphology: np.ndarray
    initial: np.ndarray


def split_genome(genome: np.ndarray, controller: Controller | str) -> GenomeParts:
    a = architecture(controller)
    g = check_genome(genome, controller)
    w = a.n_weights
    return GenomeParts(g[:w], g[w : w + N_MORPHOLOGY], g[w + N_MORPHOLOGY :])


class Network:
    """The controller's weights, packed as the compiled loop steps them (bipedga/_loop.c; its Python mirror is
    bipedga.reference.SteppingNetwork)."""

    def __init__(self, a: Architecture, weights: np.ndarray) -> None:
        if weights.shape != (a.n_weights,):
            raise BipedgaError(f"'{a.controller.value}' needs {a.n_weights} weights, got {weights.shape}")
        h, n = a.n_hidden, a.n_inputs
        i = 0

        def take(rows: int, cols: int) -> np.ndarray:
            nonlocal i
            block = weights[i : i + rows * cols].reshape(rows, cols)
            i += rows * cols
            return block

        w_in = take(h, n + 1)
        w_rec = take(h, h)
        w_cross = take(h, h) if a.cross else None
        w_out = take(a.n_outputs, h + 1)
        # Packed once so that each step is two small matrix products for both legs at once:
        # hidden = f([inputs, 1, own previous hidden, (other leg's previous hidden)] @ w_hidden),
        # outputs = f([hidden, 1] @ w_output).
        blocks = [w_in, w_rec] + ([w_cross] if w_cross is not None else [])
        # The sigmoid's 1/2, o = tanh(a/2), is folded into the weights: scaling by a power of two
        # is exact in floating point, so z @ (W/2) is bit for bit (z @ W)/2, one operation less.
        self.w_hidden = np.ascontiguousarray(np.concatenate(blocks, axis=1).T) * 0.5
        self.w_output = np.ascontiguousarray(w_out.T) * 0.5
        self.arch = a


def to_range(values: np.ndarray, ranges: np.ndarray) -> np.ndarray:
    """Map values in [-1, 1] linearly onto each joint's [low, high]."""
    lo, hi = ranges[:, 0], ranges[:, 1]
    return lo + (values + 1.0) * 0.5 * (hi - lo)


def from_range(angles: np.ndarray, ranges: np.ndarray) -> np.ndarray:
    """Map joint angles linearly from [low, high] onto [-1, 1] (the proprioceptive sensors)."""
    lo, hi = ranges[:, 0], ranges[:, 1]
    return 2.0 * (angles - lo) / (hi - lo) - 1.0
