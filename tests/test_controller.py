"""Controllers: genome layout and counts, the network update against a reference built from gene names, sensor maps."""

from __future__ import annotations

import re

import numpy as np
import pytest

from bipedga import controller as ctl
from bipedga import reference
from bipedga.body import JOINT_NAMES, joint_ranges
from bipedga.errors import BipedgaError
from bipedga.spec import BodySpec, Controller

CONTROLLERS = tuple(c.value for c in Controller)

TWO_NETS = ("decoupled", "global_sensing", "both_sides", "coupled")


@pytest.mark.parametrize("controller, weights, length", [
    ("decoupled", 51, 60), ("global_sensing", 63, 72), ("monolithic", 60, 69), ("both_sides", 67, 76), ("coupled", 67, 76),
])
def test_weight_and_genome_counts(controller, weights, length):
    a = ctl.architecture(controller)
    assert (a.n_weights, a.genome_length) == (weights, length)
    names = ctl.gene_names(controller)
    assert len(names) == length and len(set(names)) == length
    assert names[weights:weights + 3] == ["morph[lower_leg]", "morph[upper_leg]", "morph[waist]"]
    assert names[weights + 3:] == [f"init[{j}]" for j in JOINT_NAMES]
    assert all(n.startswith("w_") for n in names[:weights])


def test_architecture_shapes():
    d = ctl.architecture("decoupled")
    assert (d.n_nets, d.n_inputs, d.n_hidden, d.n_outputs, d.cross) == (2, 4, 4, 3, False)
    assert d.input_names == ("hip_roll", "hip_pitch", "knee", "touch")
    g = ctl.architecture("global_sensing")
    assert g.input_names[4:] == ("WO", "WP", "FP") and g.uses_global_sensors and not d.uses_global_sensors
    m = ctl.architecture("monolithic")
    assert (m.n_nets, m.n_inputs, m.n_hidden, m.n_outputs) == (1, 8, 3, 6)
    assert ctl.architecture("coupled").cross
    with pytest.raises(ValueError):
        ctl.architecture("centralised")


# -- the network against a reference read from gene names -----------------------------

_NAME = re.compile(r"^(w_in|w_rec|w_cross|w_out)\[(\w+)<-(\w+)\]$")


class ReferenceNetwork:
    """The paper's network written out neuron by neuron, each weight found by its gene name."""

    def __init__(self, controller: str, weights: np.ndarray):
        self.a = ctl.architecture(controller)
        self.w: dict[tuple[str, str, str], float] = {}
        for name, value in zip(ctl.gene_names(controller), weights):
            m = _NAME.match(name)
            assert m, name
            self.w[m.groups()] = float(value)
        assert len(self.w) == self.a.n_weights
        self.hidden = np.zeros((self.a.n_nets, self.a.n_hidden))

    def step(self, x: np.ndarray) -> np.ndarray:
        a, w = self.a, self.w
        new = np.zeros_like(self.hidden)
        for n in range(a.n_nets):
            for i in range(a.n_hidden):
                act = w["w_in", f"h{i}", "bias"]
                act += sum(w["w_in", f"h{i}", src] * x[n, k] for k, src in enumerate(a.input_names))
                act += sum(w["w_rec", f"h{i}", f"h{j}"] * self.hidden[n, j] for j in range(a.n_hidden))
                if a.cross:
                    act += sum(w["w_cross", f"h{i}", f"other_h{j}"] * self.hidden[1 - n, j] for j in range(a.n_hidden))
                new[n, i] = 2 / (1 + np.exp(-act)) - 1
        self.hidden = new
        out = []
        for n in range(a.n_nets):
            for o in a.output_names:
                act = w["w_out", o, "bias"] + sum(w["w_out", o, f"h{j}"] * new[n, j] for j in range(a.n_hidden))
                out.append(2 / (1 + np.exp(-act)) - 1)
        return np.array(out)


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_network_matches_reference_built_from_gene_names(controller):
    a = ctl.architecture(controller)
    rng = np.random.default_rng(CONTROLLERS.index(controller))
    weights = rng.uniform(-1, 1, a.n_weights)
    net, ref = reference.SteppingNetwork(a, weights), ReferenceNetwork(controller, weights)
    for _ in range(6):
        x = rng.uniform(-1, 1, (a.n_nets, a.n_inputs))
        out, expected = net.step(x), ref.step(x)
        assert out.shape == (6,)
        np.testing.assert_allclose(out, expected, rtol=0, atol=1e-12)
        np.testing.assert_allclose(net.hidden, ref.hidden, rtol=0, atol=1e-12)


def _one_weight(controller: str, **named: float) -> np.ndarray:
    names = ctl.gene_names(controller)
    w = np.zeros(ctl.architecture(controller).n_weights)
    for name, value in named.items():
        w[names.index(name)] = value
    return w


def sig(a):
    return 2 / (1 + np.exp(-a)) - 1


def test_single_output_bias_moves_only_its_joint():
    net = reference.SteppingNetwork(ctl.architecture("decoupled"), _one_weight("decoupled", **{"w_out[hip_pitch<-bias]": 1.0}))
    out = net.step(np.zeros((2, 4)))
    np.testing.assert_allclose(out, [0, sig(1), 0, 0, sig(1), 0], atol=1e-15)
    mono = reference.SteppingNetwork(ctl.architecture("monolithic"), _one_weight("monolithic", **{"w_out[right_knee<-bias]": 1.0}))
    np.testing.assert_allclose(mono.step(np.zeros((1, 8))), [0, 0, 0, 0, 0, sig(1)], atol=1e-15)


def test_single_path_from_knee_sensor_to_knee_output():
    w = _one_weight("decoupled", **{"w_in[h2<-knee]": 1.0, "w_out[knee<-h2]": 1.0})
    net = reference.SteppingNetwork(ctl.architecture("decoupled"), w)
    x = np.array([[0.3, -0.2, 0.8, 1.0], [0.1, 0.5, -0.4, -1.0]])
    np.testing.assert_allclose(net.step(x), [0, 0, sig(sig(0.8)), 0, 0, sig(sig(-0.4))], atol=1e-15)
    np.testing.assert_allclose(net.hidden, [[0, 0, sig(0.8), 0], [0, 0, sig(-0.4), 0]], atol=1e-15)


def test_recurrent_and_cross_weights_act_one_step_later():
    w = _one_weight("coupled", **{"w_in[h1<-touch]": 1.0, "w_rec[h3<-h1]": 1.0, "w_cross[h0<-other_h1]": 1.0})
    net = reference.SteppingNetwork(ctl.architecture("coupled"), w)
    x = np.zeros((2, 4))
    x[:, 3] = [1.0, -1.0]  # left foot down, right foot up
    net.step(x)
    np.testing.assert_allclose(net.hidden, [[0, sig(1), 0, 0], [0, sig(-1), 0, 0]], atol=1e-15)
    net.step(np.zeros((2, 4)))
    # h3 sees its own leg's previous h1; h0 sees the other leg's previous h1.
    np.testing.assert_allclose(net.hidden, [[sig(sig(-1)), 0, 0, sig(sig(1))], [sig(sig(1)), 0, 0, sig(sig(-1))]], atol=1e-15)
    net.reset()
    assert not net.hidden.any()


def test_network_refuses_wrong_weight_count():
    with pytest.raises(BipedgaError, match="51 weights"):
        reference.SteppingNetwork(ctl.architecture("decoupled"), np.zeros(50))


# -- inputs -----------------------------------------------------------------------------


def test_network_inputs_follow_input_names():
    angles = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    touch = np.array([1.0, -1.0])
    sensors = {"left": dict(zip(("hip_roll", "hip_pitch", "knee", "touch"), [0.1, 0.2, 0.3, 1.0])),
               "right": dict(zip(("hip_roll", "hip_pitch", "knee", "touch"), [0.4, 0.5, 0.6, -1.0]))}
    for controller in TWO_NETS:
        a = ctl.architecture(controller)
        x = reference.network_inputs(a, angles, touch, wo=0.7, wp=2.5, fp=np.array([3.0, -4.0]))
        assert x.shape == (2, a.n_inputs)
        for n, (own, other) in enumerate((("left", "right"), ("right", "left"))):
            for k, name in enumerate(a.input_names):
                if name.startswith("other_"):
                    expected = sensors[other][name[6:]]
                else:
                    expected = {"WO": 0.7, "WP": 2.5, "FP": [3.0, -4.0][n]}.get(name, sensors[own].get(name))
                assert x[n, k] == expected, (controller, own, name)
    a = ctl.architecture("monolithic")
    x = reference.network_inputs(a, angles, touch)
    assert a.input_names == JOINT_NAMES + ("left_touch", "right_touch")
    np.testing.assert_array_equal(x, [[0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 1.0, -1.0]])


# -- mirror symmetry and output range ---------------------------------------------------


@pytest.mark.parametrize("controller", TWO_NETS)
def test_identical_inputs_give_identical_anatomical_commands(controller):
    a = ctl.architecture(controller)
    rng = np.random.default_rng(7)
    net = reference.SteppingNetwork(a, rng.uniform(-1, 1, a.n_weights))
    for _ in range(20):
        leg = np.r_[rng.uniform(-1, 1, 3), rng.choice([-1.0, 1.0])]
        x = reference.network_inputs(a, np.tile(leg[:3], 2), np.array([leg[3], leg[3]]), wo=0.3, wp=1.2, fp=np.array([0.4, 0.4]))
        assert np.array_equal(x[0], x[1])
        out = net.step(x)
        assert np.array_equal(out[:3], out[3:]), out
    # ...and different inputs do give different commands (the check above can fail).
    x = reference.network_inputs(a, np.array([0.5, 0.5, 0.5, -0.5, -0.5, -0.5]), np.array([1.0, -1.0]))
    out = net.step(x)
    assert not np.allclose(out[:3], out[3:])


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_outputs_stay_in_minus_one_one(controller):
    a = ctl.architecture(controller)
    rng = np.random.default_rng(3)
    for w in (np.ones(a.n_weights), -np.ones(a.n_weights), rng.choice([-1.0, 1.0], a.n_weights)):
        net = reference.SteppingNetwork(a, w)
        for scale in (1.0, 100.0):  # WP and FP are not normalised and can be large
            out = net.step(scale * rng.uniform(-1, 1, (a.n_nets, a.n_inputs)))
            assert np.all(np.abs(out) <= 1.0)
            assert np.all(np.abs(net.hidden) <= 1.0)


# -- sensor and motor maps --------------------------------------------------------------


def test_from_range_and_to_range_map_joint_ranges_onto_minus_one_one():
    ranges = joint_ranges(BodySpec())
    lo, hi = ranges[:, 0], ranges[:, 1]
    np.testing.assert_allclose(ctl.from_range(lo, ranges), -1)
    np.testing.assert_allclose(ctl.from_range(hi, ranges), 1)
    np.testing.assert_allclose(ctl.from_range((lo + hi) / 2, ranges), 0, atol=1e-15)
    np.testing.assert_allclose(ctl.to_range(np.full(6, -1.0), ranges), lo)
    np.testing.assert_allclose(ctl.to_range(np.full(6, 1.0), ranges), hi)
    # Knee: -1 is fully flexed (-pi/2), +1 straight (0); the map is linear in between.
    np.testing.assert_allclose(ctl.to_range(np.array([0, 0, 0.5, 0, 0, -0.5]), ranges)[[2, 5]], [-np.pi / 8, -3 * np.pi / 8])
    v = np.random.default_rng(0).uniform(-1, 1, 6)
    np.testing.assert_allclose(ctl.from_range(ctl.to_range(v, ranges), ranges), v, atol=1e-14)
    assert np.all((ctl.to_range(v, ranges) >= lo) & (ctl.to_range(v, ranges) <= hi))


# -- genome checks ----------------------------------------------------------------------


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_check_genome_refuses_wrong_length_naming_the_expected_one(controller):
    n = ctl.architecture(controller).genome_length
    for bad in (np.zeros(n - 1), np.zeros(n + 1), np.zeros((2, n)), np.zeros(0)):
        with pytest.raises(BipedgaError, match=f"'{controller}' must have length {n}"):
            ctl.check_genome(bad, controller)


@pytest.mark.parametrize("value, kind", [(1.01, "must lie in"), (-1.5, "must lie in"), (np.nan, "must be finite"),
                                         (np.inf, "must be finite"), (-np.inf, "must be finite")])
def test_check_genome_refuses_bad_values_naming_the_index(value, kind):
    g = np.zeros(60)
    g[17] = value
    with pytest.raises(BipedgaError, match=rf"index 17 .*{kind}"):
        ctl.check_genome(g, "decoupled")


def test_check_genome_accepts_the_closed_interval():
    g = np.r_[np.ones(30), -np.ones(30)]
    assert ctl.check_genome(g.tolist(), "decoupled").dtype == np.float64
    parts = ctl.split_genome(np.arange(60) / 60, "decoupled")
    assert parts.weights.shape == (51,) and parts.morphology.shape == (3,) and parts.initial.shape == (6,)
    assert parts.morphology[0] == 51 / 60 and parts.initial[-1] == 59 / 60
