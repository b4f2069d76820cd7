"""The compiled step loop (bipedga/_loop.c), which runs every episode, against the Python oracle
(bipedga/reference.py): the same results and the same recorded trajectories, bit for bit."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bipedga import episode, native, sim
from bipedga import reference as loop_oracle
from bipedga.errors import BipedgaError
from bipedga.handmade import standing
from bipedga.spec import LEGACY_VALUES, parse_spec, spec_from_text
from bipedga.store import read_champion

REPO = Path(__file__).resolve().parent.parent
CONTROLLERS = ["decoupled", "global_sensing", "monolithic", "both_sides", "coupled"]


@pytest.fixture(scope="module")
def oracle_world():
    w = sim.World()
    yield w
    w.close()


def outcome(r: episode.EpisodeResult) -> tuple[float, int, int]:
    return (r.fitness, r.steps, r.stop_reason)


def assert_same_recording(compiled: episode.EpisodeResult, reference: episode.EpisodeResult) -> None:
    assert outcome(compiled) == outcome(reference)
    assert set(compiled.trajectory) == set(episode.TRAJECTORY_FIELDS) | {"hidden"} == set(reference.trajectory)
    for name, values in reference.trajectory.items():
        got = compiled.trajectory[name]
        assert got.shape == values.shape and got.dtype == values.dtype, name
        assert np.array_equal(got, values), name  # no NaN in a trajectory: NaN != NaN would fail here too


def test_the_loop_is_built_and_drives_this_pybullet():
    """The extension is required (setup.py), and its fast path reaches this PyBullet's client."""
    assert sim.LOOP is not None, sim.LOOP_MISSING
    world = sim.process_world()
    episode.evaluate(parse_spec({"name": "t", "episode": {"steps": 5}}), standing())
    assert isinstance(world.native_client(), int)


def test_pybullets_handles_are_found_in_its_symbol_table():
    syms = native.elf_symbols(sim.pb.__file__, ["sPhysicsClients1", "b3ConnectPhysicsDirect", "no_such_symbol"])
    assert set(syms) == {"sPhysicsClients1", "b3ConnectPhysicsDirect"}
    assert syms["sPhysicsClients1"][1] % 8 == 0 and syms["sPhysicsClients1"][1] >= 8  # an array of pointers


def test_a_pybullet_that_breaks_the_fast_path_fails_loudly(monkeypatch, make_spec):
    """No silent slow fallback: a PyBullet whose client handles cannot be found fails every evaluation, naming its version."""
    monkeypatch.setattr(sim, "_client_handles", lambda: None)
    world = sim.World()
    try:
        with pytest.raises(BipedgaError, match=f"PyBullet {sim.PYBULLET_VERSION}.*sPhysicsClients1"):
            episode.evaluate(make_spec(episode={"steps": 5}), standing(), world=world)
    finally:
        world.close()


def test_without_the_extension_evaluate_says_how_to_build_it():
    code = ("import sys; sys.modules['bipedga._loop'] = None\n"  # as if it had never been compiled
            "from bipedga import episode\nfrom bipedga.errors import BipedgaError\nfrom bipedga.handmade import standing\n"
            "from bipedga.spec import Spec\n"
            "try:\n    episode.evaluate(Spec(), standing())\nexcept BipedgaError as e:\n    print(e)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=REPO)
    message = out.stdout.strip()
    assert "\n" not in message and "not built" in message and "make install" in message


#: The engine settings of today's defaults and of the runs stored before them (issue 14).
PHYSICS = {"defaults": {}, "previous": {"merge_fixed_links": False, "solver_iterations": 50, "cone_friction": True}}


@pytest.mark.parametrize("physics", list(PHYSICS))
@pytest.mark.parametrize("controller", CONTROLLERS)
@pytest.mark.parametrize("fitness", ["waist", "feet", "rear_foot", "rearmost"])
def test_compiled_loop_and_oracle_agree(make_spec, random_genome, oracle_world, controller, fitness, physics):
    """Random genomes (they fall, twist or run out of steps at every step count) and a stander, every
    architecture, with merged legs (the foot's centre moved from the link's centre of mass) and separate
    ones: the evaluation, and the recording field by field."""
    spec = make_spec(controller=controller, episode={"steps": 300, "fitness": fitness}, physics=PHYSICS[physics])
    genomes = [random_genome(controller, seed=s) for s in range(6)] + [standing(controller)]
    reasons = set()
    for g in genomes:
        reference = loop_oracle.evaluate(spec, g, record=True, world=oracle_world)
        assert outcome(episode.evaluate(spec, g)) == outcome(reference)
        assert_same_recording(episode.evaluate(spec, g, record=True), reference)
        reasons.add(reference.stop_reason)
    assert len(reasons) >= 2  # the comparison saw more than one way for an episode to end


@pytest.mark.parametrize("physics", list(PHYSICS))
@pytest.mark.parametrize("controller", CONTROLLERS)
def test_compiled_loop_and_oracle_agree_under_disturbances(make_spec, random_genome, oracle_world, controller, physics):
    """Pushes on the waist (one during the initial commands, one after), sensor noise drawn from the
    disturbance's seed, and a slope, alone and together, recorded and not."""
    spec = make_spec(controller=controller, episode={"steps": 250, "fitness": "rearmost"}, physics=PHYSICS[physics])
    D = episode.Disturbance
    disturbances = [D(pushes={5: (0.0, 900.0, 0.0), 40: (1500.0, 0.0, 0.0), 10**6: (1e9, 0.0, 0.0)}),
                    D(sensor_noise=0.1, seed=3), D(slope=0.04),
                    D(pushes={60: (-800.0, 400.0, 0.0)}, sensor_noise=0.05, slope=-0.03, seed=11)]
    for d in disturbances:
        for g in (standing(controller), random_genome(controller, seed=4)):
            reference = loop_oracle.evaluate(spec, g, record=True, world=oracle_world, disturbance=d)
            assert_same_recording(episode.evaluate(spec, g, record=True, disturbance=d), reference)
            assert outcome(episode.evaluate(spec, g, disturbance=d)) == outcome(reference)
    # The disturbances act: a push moves the stander, noise changes the networks' inputs.
    quiet = episode.evaluate(spec, standing(controller), record=True)
    pushed = episode.evaluate(spec, standing(controller), record=True, disturbance=disturbances[0])
    assert not np.array_equal(quiet.trajectory["waist_position"][:pushed.steps], pushed.trajectory["waist_position"])


def test_the_specs_own_sensor_noise_is_a_disturbance_in_every_episode_and_agrees_with_the_oracle(make_spec, random_genome,
                                                                                                  oracle_world):
    """episode.sensor_noise (a named option): every episode under the spec has it, the same stream as a
    robustness disturbance of that noise and seed, a 5000-step re-run begins with the evaluation's
    steps, a disturbance's noise adds to it, and the compiled loop and the oracle agree bit for bit."""
    noisy = make_spec(episode={"steps": 250, "fitness": "rearmost", "sensor_noise": 0.05, "sensor_noise_seed": 9})
    quiet = make_spec(episode={"steps": 250, "fitness": "rearmost"})
    g = random_genome("decoupled", seed=4)
    r = episode.evaluate(noisy, g, record=True)
    assert_same_recording(r, episode.evaluate(quiet, g, record=True,
                                              disturbance=episode.Disturbance(sensor_noise=0.05, seed=9)))
    assert not np.array_equal(r.trajectory["motor_output"], episode.evaluate(quiet, g, record=True).trajectory["motor_output"][:r.steps])
    assert_same_recording(r, loop_oracle.evaluate(noisy, g, record=True, world=oracle_world))
    longer = episode.evaluate(noisy, g, record=True, steps=400)
    assert np.array_equal(longer.trajectory["motor_output"][:r.steps], r.trajectory["motor_output"])
    both = episode.Disturbance(pushes={60: (-800.0, 400.0, 0.0)}, sensor_noise=0.1, seed=3)
    assert_same_recording(episode.evaluate(noisy, g, record=True, disturbance=both),
                          loop_oracle.evaluate(noisy, g, record=True, world=oracle_world, disturbance=both))


def test_the_mirrored_heading_input_agrees_with_the_oracle_and_changes_what_the_legs_see(make_spec, random_genome,
                                                                                         oracle_world):
    """network.heading_input 'mirrored': WO signed, + toward each leg's own side. The compiled loop and
    the oracle agree bit for bit, and random genomes (which veer) do not all act as with the magnitude."""
    spec = make_spec(controller="global_sensing", episode={"steps": 300, "fitness": "rearmost"},
                     network={"heading_input": "mirrored"})
    paper = make_spec(controller="global_sensing", episode={"steps": 300, "fitness": "rearmost"})
    differ = 0
    for s in range(6):
        g = random_genome("global_sensing", seed=s)
        reference = loop_oracle.evaluate(spec, g, record=True, world=oracle_world)
        assert_same_recording(episode.evaluate(spec, g, record=True), reference)
        magnitude = episode.evaluate(paper, g, record=True)
        differ += not np.array_equal(magnitude.trajectory["hidden"], reference.trajectory["hidden"][:magnitude.steps])
    assert differ >= 3


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_compiled_loop_and_oracle_agree_on_legacy_values(random_genome, oracle_world, controller):
    """A stored run's spec (spec.LEGACY_VALUES: every contact point touches, the range output map,
    separate leg links) at the previous 50 solver iterations, the paper's episode length."""
    data = {"name": "legacy", "controller": controller, "episode": {"steps": 600}, "physics": {"solver_iterations": 50}}
    for (section, key), value in LEGACY_VALUES.items():
        data.setdefault(section, {})[key] = value
    spec = parse_spec(data)
    for g in (standing(controller), random_genome(controller, seed=7)):
        reference = loop_oracle.evaluate(spec, g, record=True, world=oracle_world)
        assert_same_recording(episode.evaluate(spec, g, record=True), reference)


def test_on_step_sees_every_step_as_the_oracle_did(make_spec, random_genome, oracle_world):
    """The video/GUI callback: called after every step with the world and the state just read, the
    episode unchanged by it; an exception in it ends the episode and propagates."""
    spec = make_spec(controller="global_sensing", episode={"steps": 120, "fitness": "feet"})
    g = random_genome("global_sensing", seed=2)

    def watcher(log):
        def on_step(world, t, state):
            assert world.robot >= 0
            log.append((t, state.angles.copy(), list(state.velocities), state.position, state.orientation, state.contact))
        return on_step

    seen, expected = [], []
    compiled = episode.evaluate(spec, g, record=True, on_step=watcher(seen))
    reference = loop_oracle.evaluate(spec, g, record=True, world=oracle_world, on_step=watcher(expected))
    assert_same_recording(compiled, reference)
    assert len(seen) == compiled.steps and [s[0] for s in seen] == list(range(compiled.steps))
    for a, b in zip(seen, expected):
        assert a[0] == b[0] and np.array_equal(a[1], b[1]) and a[2:] == b[2:]
        assert all(type(c) is bool for c in a[5])

    def broken(world, t, state):
        if t == 3:
            raise KeyError("stop")
    with pytest.raises(KeyError):
        episode.evaluate(spec, g, on_step=broken)
    assert outcome(episode.evaluate(spec, g)) == outcome(compiled)  # the world is fine afterwards


def test_compiled_loop_on_an_unstable_episode(make_spec, oracle_world):
    """The unstable stop (the simulation blows up) and its zero fitness, found by tests/test_episode.py's search."""
    from tests.test_episode import LAUNCH, ZERO_G_VIOLENT
    spec = make_spec(**ZERO_G_VIOLENT)
    compiled = episode.evaluate(spec, np.array(LAUNCH), record=True)
    assert compiled.stop_name == "unstable" and compiled.fitness == 0.0
    reference = loop_oracle.evaluate(spec, np.array(LAUNCH), record=True, world=oracle_world)
    assert outcome(compiled) == outcome(reference)
    for name, values in reference.trajectory.items():  # a blown-up state may hold NaN
        assert np.array_equal(compiled.trajectory[name], values, equal_nan=True), name


def test_zero_steps(make_spec):
    r = episode.evaluate(make_spec(), standing(), record=True, steps=0)
    assert (r.steps, r.fitness) == (0, 0.0) and all(len(v) == 0 for v in r.trajectory.values())


def test_committed_champions_replay_through_the_compiled_loop():
    """Every committed champion file of results/ (every .h5 but the evolution files) gives its stored figures again."""
    files = sorted(p for p in REPO.glob("results/**/*.h5") if p.name != "evolution.h5")
    assert any(p.name == "walker.h5" for p in files)  # the shipped existence walker at least
    for path in files:
        champ = read_champion(path, with_trajectory=False)
        spec = spec_from_text(champ.spec_text, source=str(path))
        r = episode.evaluate(spec, champ.genome)
        assert outcome(r) == (champ.fitness, champ.steps, champ.stop_reason), path


def test_the_compiled_loop_and_python_agree_on_their_conventions():
    """_loop.c exports what it assumes (stop-reason order, record row, input layouts); episode checks them at import."""
    loop = sim.native_loop()
    assert tuple(loop.STOP_REASONS) == episode.STOP_REASONS
    assert sum(int(np.prod(s)) for s in episode.TRAJECTORY_FIELDS.values()) == loop.RECORD_FIELDS
    assert dict(loop.INPUT_LAYOUTS) == episode._LAYOUTS


@pytest.mark.parametrize("change", [{"STOP_REASONS": ("completed", "twist", "fall", "airborne", "unstable")},
                                    {"RECORD_FIELDS": 40}, {"INPUT_LAYOUTS": {"legs": 1, "global": 0}}])
def test_a_loop_that_disagrees_with_python_is_refused_by_name(change):
    from types import SimpleNamespace

    loop = sim.native_loop()
    other = SimpleNamespace(**{"STOP_REASONS": loop.STOP_REASONS, "RECORD_FIELDS": loop.RECORD_FIELDS,
                               "INPUT_LAYOUTS": loop.INPUT_LAYOUTS, **change})
    with pytest.raises(ImportError, match="disagree on the"):
        native.check_conventions(other, episode.STOP_REASONS, loop.RECORD_FIELDS, episode._LAYOUTS)
