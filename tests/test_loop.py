"""The compiled step loop (bipedga/_loop.c) against the Python loop it mirrors: the same results bit for bit."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bipedga import episode, sim
from bipedga.handmade import standing
from bipedga.spec import parse_spec, spec_from_text
from bipedga.store import read_champion

REPO = Path(__file__).resolve().parent.parent
CONTROLLERS = ["decoupled", "global_sensing", "monolithic", "both_sides", "coupled"]


@pytest.fixture(scope="module")
def python_world():
    w = sim.World(compiled_loop=False)
    yield w
    w.close()


def outcome(r: episode.EpisodeResult) -> tuple[float, int, int]:
    return (r.fitness, r.steps, r.stop_reason)


def test_the_loop_is_built_where_a_compiler_is():
    """The extension is optional at install; where gcc exists a missing build is a bug, not a fallback."""
    if shutil.which("gcc") is None and shutil.which("cc") is None:
        pytest.skip("no C compiler: bipedga runs the Python loop only")
    assert sim.LOOP is not None, "bipedga._loop was not built (pip install -e . should compile bipedga/_loop.c)"
    world = sim.process_world()
    episode.evaluate(parse_spec({"name": "t", "episode": {"steps": 5}}), standing())
    assert world.native_client() is not None


def test_pybullets_handles_are_found_in_its_symbol_table():
    syms = sim.elf_symbols(sim.pb.__file__, ["sPhysicsClients1", "b3ConnectPhysicsDirect", "no_such_symbol"])
    assert set(syms) == {"sPhysicsClients1", "b3ConnectPhysicsDirect"}
    assert syms["sPhysicsClients1"][1] % 8 == 0 and syms["sPhysicsClients1"][1] >= 8  # an array of pointers
    assert sim.World(compiled_loop=False).native_client() is None


#: The engine settings of today's defaults and of the runs stored before them (issue 14).
PHYSICS = {"defaults": {}, "previous": {"merge_fixed_links": False, "solver_iterations": 50, "cone_friction": True}}


@pytest.mark.parametrize("physics", list(PHYSICS))
@pytest.mark.parametrize("controller", CONTROLLERS)
@pytest.mark.parametrize("fitness", ["waist", "feet", "rear_foot", "rearmost"])
def test_compiled_and_python_loops_agree(make_spec, random_genome, python_world, controller, fitness, physics):
    """Random genomes (they fall, twist or run out of steps at every step count) and a stander, every
    architecture, with merged legs (the foot's centre moved from the link's centre of mass) and separate ones."""
    if sim.LOOP is None:
        pytest.skip("bipedga._loop not built")
    spec = make_spec(controller=controller, episode={"steps": 300, "fitness": fitness}, physics=PHYSICS[physics])
    genomes = [random_genome(controller, seed=s) for s in range(6)] + [standing(controller)]
    reasons = set()
    for g in genomes:
        compiled = episode.evaluate(spec, g)
        reference = episode.evaluate(spec, g, world=python_world)
        assert outcome(compiled) == outcome(reference)
        reasons.add(compiled.stop_reason)
    assert len(reasons) >= 2  # the comparison saw more than one way for an episode to end


def test_compiled_loop_on_an_unstable_episode(make_spec, python_world):
    """The unstable stop (the simulation blows up) and its zero fitness, found by tests/test_episode.py's search."""
    from tests.test_episode import LAUNCH, ZERO_G_VIOLENT
    spec = make_spec(**ZERO_G_VIOLENT)
    compiled = episode.evaluate(spec, np.array(LAUNCH))
    assert compiled.stop_name == "unstable" and compiled.fitness == 0.0
    assert outcome(compiled) == outcome(episode.evaluate(spec, np.array(LAUNCH), world=python_world))


def test_committed_champions_replay_through_the_compiled_loop():
    """Every committed champion of results/ (evolved with the Python loop) gives its stored figures again."""
    files = sorted(REPO.glob("results/**/best.h5"))
    if not files:
        pytest.skip("no committed results")
    for path in files:
        champ = read_champion(path, with_trajectory=False)
        spec = spec_from_text(champ.spec_text, source=str(path))
        r = episode.evaluate(spec, champ.genome)
        assert outcome(r) == (champ.fitness, champ.steps, champ.stop_reason), path


def test_switched_off_by_the_environment():
    code = "from bipedga import sim; print(sim.LOOP is None)"
    env = dict(os.environ, BIPEDGA_PYTHON_LOOP="1")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "True"
