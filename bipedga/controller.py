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

import math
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


class InputBuffer:
    """Fills the (n_nets, n_inputs) input matrix from the scaled sensors, reusing one array.

    Per leg the inputs are [hip roll, hip pitch, knee, touch] of the network's own leg, then,
    by architecture: global_sensing adds [WO, WP, FP (own foot)]; both_sides adds the other
    leg's four; monolithic has one network fed [6 joint angles in JOINT_NAMES order, left touch, right touch].
    """

    def __init__(self, a: Architecture, out: np.ndarray | None = None) -> None:
        self.controller = a.controller
        self.x = np.zeros((a.n_nets, a.n_inputs)) if out is None else out  # e.g. Network.inputs

    def fill(self, angles: np.ndarray, touch: np.ndarray, wo: float = 0.0, wp: float = 0.0,
             fp: np.ndarray | None = None) -> np.ndarray:
        """angles: 6 scaled joint angles in JOINT_NAMES order; touch: (left, right) in {-1, +1};
        wo: waist yaw deviation, one value or (left, right); wp: waist forward position;
        fp: (left, right) forward foot positions."""
        x, c = self.x, self.controller
        if c is Controller.monolithic:
            x[0, :6] = angles
            x[0, 6:] = touch
            return x
        x[:, :3] = angles.reshape(2, 3)
        x[:, 3] = touch
        if c is Controller.global_sensing:
            x[:, 4] = wo
            x[:, 5] = wp
            x[:, 6] = (0.0, 0.0) if fp is None else fp
        elif c is Controller.both_sides:
            x[0, 4:] = x[1, :4]
            x[1, 4:] = x[0, :4]
        return x


def network_inputs(a: Architecture, angles: np.ndarray, touch: np.ndarray,
                   wo: float = 0.0, wp: float = 0.0, fp: np.ndarray | None = None) -> np.ndarray:
    """The (n_nets, n_inputs) input matrix from scaled sensors (a fresh array; see InputBuffer)."""
    return InputBuffer(a).fill(np.asarray(angles, dtype=float), np.asarray(touch, dtype=float), wo, wp, fp).copy()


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
        self._z = np.zeros((a.n_nets, n + 1 + h * (2 if a.cross else 1)))
        self._z[:, n] = 1.0
        self._zh = np.zeros((a.n_nets, h + 1))
        self._zh[:, h] = 1.0  # the hidden layer's bias neuron
        self._a = np.zeros((a.n_nets, h))  # hidden activations
        self._n = n
        #: The input slots of the packed vector: an InputBuffer filling this view saves a copy per step.
        self.inputs = self._z[:, :n]

    @property
    def hidden(self) -> np.ndarray:
        """(n_nets, n_hidden) hidden outputs of the last step."""
        return self._zh[:, :-1]

    def reset(self) -> None:
        self._zh[:, :-1] = 0.0

    def step(self, x: np.ndarray) -> np.ndarray:
        """One synchronous update from the (n_nets, n_inputs) inputs; returns 6 outputs in JOINT_NAMES order."""
        n, h = self._n, self.arch.n_hidden
        z = self._z
        if x is not self.inputs:
            z[:, :n] = x
        z[:, n + 1 : n + 1 + h] = self._zh[:, :-1]
        if self.arch.cross:
            z[:, n + 1 + h :] = self._zh[::-1, :-1]
        a = self._a
        ordered_dot(z, self.w_hidden, a)
        _tanh_into(a, self._zh[:, :-1])
        out = np.empty((self.arch.n_nets, self.w_output.shape[1]))
        ordered_dot(self._zh, self.w_output, out)
        _tanh_into(out, out)
        return out.reshape(-1)


def ordered_dot(z: np.ndarray, w: np.ndarray, out: np.ndarray) -> np.ndarray:
    """out = z @ w, summed over k = 0, 1, ... in that order with one rounding per multiply and add.

    Why not np.matmul: BLAS picks a kernel for the CPU it runs on, and kernels sum in orders
    of their own (with fused multiply-adds on some), so the same genome gave other bits on
    another machine (the monolithic champions of results/previous_defaults, measured). Every
    operation here is correctly rounded, so the result is the same on every IEEE machine, and
    the compiled loop (bipedga/_loop.c) does exactly these operations.
    """
    np.multiply(z[:, :1], w[0], out=out)
    for k in range(1, w.shape[0]):
        out += z[:, k : k + 1] * w[k]
    return out


def _tanh_into(a: np.ndarray, out: np.ndarray) -> None:
    """out = tanh(a) by the C library's scalar tanh, as the compiled loop computes it (numpy's
    vectorised tanh differs in the last bit between CPU generations)."""
    out[...] = np.reshape([math.tanh(v) for v in a.ravel().tolist()], out.shape)


def to_range(values: np.ndarray, ranges: np.ndarray) -> np.ndarray:
    """Map values in [-1, 1] linearly onto each joint's [low, high]."""
    lo, hi = ranges[:, 0], ranges[:, 1]
    return lo + (values + 1.0) * 0.5 * (hi - lo)


def from_range(angles: np.ndarray, ranges: np.ndarray) -> np.ndarray:
    """Map joint angles linearly from [low, high] onto [-1, 1] (the proprioceptive sensors)."""
    lo, hi = ranges[:, 0], ranges[:, 1]
    return 2.0 * (angles - lo) / (hi - lo) - 1.0
