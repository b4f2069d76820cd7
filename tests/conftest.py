"""Shared fixtures: small specs, hand-made genomes, and the paths of the repository and its tools.

Every test runs the real components (PyBullet, HDF5 files, worker processes); these fixtures
only keep the sizes small so that the whole suite stays quick on two cores.
"""

from __future__ import annotations

import shutil
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from bipedga import controller as ctl
from bipedga.spec import Spec, parse_spec
from bipedga.sweepfile import deep_update  # the sweep's own merge of nested spec fields

REPO = Path(__file__).resolve().parent.parent
BIN = Path(sys.executable).parent

@pytest.fixture(scope="session")
def repo() -> Path:
    """The repository root (experiments/, urdf/ live here)."""
    return REPO


@pytest.fixture(scope="session")
def bipedga_exe() -> Path:
    """The installed `bipedga` console script of the interpreter running the tests."""
    exe = BIN / "bipedga"
    if not exe.exists():
        found = shutil.which("bipedga")
        if found is None:
            pytest.skip("the bipedga console script is not installed (run `make install`)")
        exe = Path(found)
    return exe


@pytest.fixture(scope="session")
def make_spec() -> Callable[..., Spec]:
    """make_spec(controller=..., episode={...}, ...): a validated Spec, short episodes unless told otherwise."""

    def make(**sections) -> Spec:
        # The actuator, the gene -> weight scale, the fitness point and the feet's torsional friction are
        # pinned so that the hand-found genomes and hand-made weights of these tests keep their behaviour
        # when a default is retuned (they were found at weight = gene, scored at the waist, on feet
        # without torsional friction); tests of today's defaults use Spec().
        data = {"name": "test", "episode": {"steps": 150, "fitness": "waist"}, "actuator": {"kp": 3.0, "max_torque": 30.0},
                "network": {"weight_scale": 1.0}, "physics": {"spinning_friction": 0.0},
                "ga": {"population": 8, "generations": 3}, "run": {"replicates": 1, "workers": 0}}
        return parse_spec(deep_update(data, sections), source="test")

    return make


@pytest.fixture(scope="session")
def make_genome() -> Callable[..., np.ndarray]:
    """make_genome(controller, weights=0, morphology=0, initial=0): a genome from its three parts.

    `initial` is the 6 initial commands in JOINT_NAMES order (or 3 values used for both legs).
    """

    def make(controller: str = "decoupled", weights=0.0, morphology=0.0, initial=0.0) -> np.ndarray:
        a = ctl.architecture(controller)
        init = np.asarray(initial, dtype=float).reshape(-1)
        init = np.tile(init, 2) if init.size == 3 else np.broadcast_to(init, (6,))
        g = np.concatenate([np.broadcast_to(np.asarray(weights, dtype=float), (a.n_weights,)),
                            np.broadcast_to(np.asarray(morphology, dtype=float), (3,)), init])
        assert g.shape == (a.genome_length,)
        return g

    return make


@pytest.fixture(scope="session")
def random_genome() -> Callable[..., np.ndarray]:
    """random_genome(controller, seed): a uniform random genome rounded to 2 decimals, as the GA makes them."""

    def make(controller: str = "decoupled", seed: int = 0) -> np.ndarray:
        a = ctl.architecture(controller)
        return np.round(np.random.default_rng(seed).uniform(-1, 1, a.genome_length), 2)

    return make
