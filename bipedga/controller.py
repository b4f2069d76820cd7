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


def network_inputs(a: Architecture, angles: np.ndarray, touch: np.ndarray,
                   wo: float = 0.0, wp: float = 0.0, fp: np.ndarray | None = None) -> np.ndarray:
    """The (n_nets, n_inputs) input matrix from scaled sensors.

    angles: 6 joint angles scaled to [-1, 1] in JOINT_NAMES order; touch: (left, right) in {-1, +1};
    wo, wp: waist yaw deviation and forward position; fp: (left, right) forward foot positions.
    """
    left = np.array([angles[0], angles[1], angles[2], touch[0]])
    right = np.array([angles[3], angles[4], angles[5], touch[1]])
    c = a.controller
    if c is Controller.monolithic:
        return np.concatenate([angles, touch])[None, :]
    if c is Controller.global_sensing:
        fp = np.zeros(2) if fp is None else fp
        return np.array([np.r_[left, wo, wp, fp[0]], np.r_[right, wo, wp, fp[1]]])
    if c is Controller.both_sides:
        return np.array([np.r_[left, right], np.r_[right, left]])
    return np.array([left, right])


class Network:
    """The controller's networks with their recurrent state; `step` maps inputs to 6 motor outputs in [-1, 1]."""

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
        # Transposed once here so that each step is a row-vector product.
        self.w_in_t = np.ascontiguousarray(w_in[:, :n].T)
        self.b_in = w_in[:, n].copy()
        self.w_rec_t = np.ascontiguousarray(take(h, h).T)
        self.w_cross_t = np.ascontiguousarray(take(h, h).T) if a.cross else None
        w_out = take(a.n_outputs, h + 1)
        self.w_out_t = np.ascontiguousarray(w_out[:, :h].T)
        self.b_out = w_out[:, h].copy()
        self.arch = a
        self.hidden = np.zeros((a.n_nets, h))

    def reset(self) -> None:
        self.hidden[:] = 0.0

    def step(self, x: np.ndarray) -> np.ndarray:
        """One synchronous update from the (n_nets, n_inputs) inputs; returns 6 outputs in JOINT_NAMES order."""
        act = x @ self.w_in_t + self.b_in + self.hidden @ self.w_rec_t
        if self.w_cross_t is not None:
            act += self.hidden[::-1] @ self.w_cross_t
        self.hidden = np.tanh(0.5 * act)
        out = np.tanh(0.5 * (self.hidden @ self.w_out_t + self.b_out))
        return out.reshape(-1)


def to_range(values: np.ndarray, ranges: np.ndarray) -> np.ndarray:
    """Map values in [-1, 1] linearly onto each joint's [low, high]."""
    lo, hi = ranges[:, 0], ranges[:, 1]
    return lo + (values + 1.0) * 0.5 * (hi - lo)


def from_range(angles: np.ndarray, ranges: np.ndarray) -> np.ndarray:
    """Map joint angles linearly from [low, high] onto [-1, 1] (the proprioceptive sensors)."""
    lo, hi = ranges[:, 0], ranges[:, 1]
    return 2.0 * (angles - lo) / (hi - lo) - 1.0
