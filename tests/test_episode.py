"""One evaluation in PyBullet: the control loop, mirror symmetry, every stop condition, fitness sign, determinism."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import numpy as np
import pytest

from bipedga import controller as ctl
from bipedga import episode, sim
from bipedga import reference as loop_reference
from bipedga.body import build_urdf, joint_ranges, morphology_from_genes
from bipedga.errors import BipedgaError
from bipedga.executor import LocalExecutor

STAND = [0.0, 0.0, 1.0]  # initial commands per leg: roll and pitch centred, knee straight
CROUCH = [0.0, 0.0, -1.0]  # knees fully flexed
#: A genome that, with ZERO_G_VIOLENT below, flings the body upward at Bullet's velocity cap (found by search).
LAUNCH = [-0.49, -0.05, -0.42, 0.11, -0.64, 0.56, 0.17, 0.29, 0.95, -0.66, -0.07, -0.69, -0.4, 0.01, 0.52, -0.63,
          0.62, 0.46, -0.05, 0.75, -0.15, 0.96, 0.93, -0.16, 0.91, 0.54, 0.06, 0.23, 0.6, 0.92, 0.81, 0.91, -0.2,
          -0.98, -0.73, -0.24, -0.81, 0.09, -0.76, -0.39, -0.39, 0.82, -0.06, -0.77, 0.51, 0.87, 0.43, -0.99, 0.69,
          -0.57, 0.64, 0.64, 0.37, -0.85, -0.26, -0.75, 0.56, -0.86, -0.11, 0.49]
#: No gravity, no damping, the largest allowed time step and absurdly strong actuators; every other stop check off.
ZERO_G_VIOLENT = {"episode": {"steps": 400, "airborne_check_from": 10**9, "max_yaw": 100, "fall_height": -1e9},
                  "physics": {"gravity": 0, "linear_damping": 0, "angular_damping": 0, "time_step": 0.05},
                  "actuator": {"kp": 1e6, "max_torque": 1e6}}


def heading(q: np.ndarray) -> np.ndarray:
    """Heading of the waist's hip axis in the ground plane (well defined however far the waist pitches)."""
    x, y, z, w = np.asarray(q).T
    return np.arctan2(-2 * (x * y - w * z), 1 - 2 * (x * x + z * z))


def same_trajectory(a: dict, b: dict) -> bool:
    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)


def sig(a):
    return 2 / (1 + np.exp(-a)) - 1


# -- the control loop ---------------------------------------------------------------


@pytest.mark.parametrize("controller", ["decoupled", "global_sensing", "monolithic", "both_sides", "coupled"])
def test_control_loop_replayed_from_the_trajectory(make_spec, random_genome, controller):
    """Networks see the state after the previous step, scaled to [-1, 1], touch as +-1, and command to_range(output)."""
    spec = make_spec(controller=controller, episode={"steps": 120})
    g = random_genome(controller, seed=12)  # one that stays up for every architecture (seed 11 hops off at 10 solver iterations)
    r = episode.evaluate(spec, g, record=True)
    tr = r.trajectory
    assert r.steps > 30
    assert all(len(v) == r.steps for v in tr.values())
    a = ctl.architecture(controller)
    parts = ctl.split_genome(g, controller)
    ranges = joint_ranges(spec.body)
    k0 = spec.episode.initial_command_steps
    # The initial commands are held for the first steps, the networks silent.
    np.testing.assert_array_equal(tr["motor_output"][:k0], np.tile(parts.initial, (k0, 1)))
    np.testing.assert_allclose(tr["joint_target"][:k0], np.tile(ctl.to_range(parts.initial, ranges), (k0, 1)))
    assert not tr["hidden"][:k0].any()
    # From step k0 on, a fresh network fed the recorded sensors reproduces every output.
    ref = loop_reference.SteppingNetwork(a, parts.weights * spec.network.weight_scale)
    for t in range(k0, r.steps):
        scaled = np.clip(ctl.from_range(tr["joint_angle"][t - 1], ranges), -1, 1)
        touch = np.where(tr["foot_contact"][t - 1] > 0, 1.0, -1.0)
        feet_x = tr["foot_position"][t - 1][:, 0] - np.array([0.0, 0.0])  # feet start at x = 0
        wo = min(abs(tr["yaw"][t - 1]), spec.episode.max_yaw)
        pos = spec.network.position_input_scale
        x = loop_reference.network_inputs(a, scaled, touch, wo, pos * tr["waist_position"][t - 1][0], pos * feet_x)
        out = ref.step(x)
        np.testing.assert_allclose(tr["motor_output"][t], out, atol=1e-12, err_msg=f"step {t}")
        np.testing.assert_allclose(tr["hidden"][t], ref.hidden.reshape(-1), atol=1e-12)
    np.testing.assert_allclose(tr["joint_target"], ctl.to_range(tr["motor_output"], ranges), atol=1e-12)
    assert np.all(np.abs(tr["motor_output"]) <= 1)
    assert np.all((tr["joint_target"] >= ranges[:, 0] - 1e-12) & (tr["joint_target"] <= ranges[:, 1] + 1e-12))


def test_touch_and_angle_sensors_seen_by_the_network(make_spec, make_genome):
    """One input weight per hidden neuron: the hidden outputs show the raw sensor values."""
    names = ctl.gene_names("decoupled")
    w = np.zeros(51)
    for i, src in enumerate(("touch", "knee", "hip_roll", "hip_pitch")):
        w[names.index(f"w_in[h{i}<-{src}]")] = 1.0
    spec = make_spec(episode={"steps": 150})
    r = episode.evaluate(spec, make_genome(weights=w, initial=[0.5, -0.5, -0.3]), record=True)
    tr = r.trajectory
    ranges = joint_ranges(spec.body)
    h = tr["hidden"][10:].reshape(-1, 2, 4)
    prev_contact = tr["foot_contact"][9:-1]
    prev_angle = tr["joint_angle"][9:-1]
    np.testing.assert_allclose(np.abs(h[:, :, 0]), sig(1.0), rtol=0, atol=1e-15)  # touch is exactly +-1
    np.testing.assert_array_equal(np.sign(h[:, :, 0]), np.where(prev_contact > 0, 1, -1))
    for n in range(2):
        for i, joint in ((1, 2), (2, 0), (3, 1)):
            expected = ctl.from_range(prev_angle[:, [3 * n + joint]], ranges[[joint]])[:, 0]
            np.testing.assert_allclose(h[:, n, i], sig(expected), atol=1e-12)
    assert set(np.unique(tr["foot_contact"])) <= {0.0, 1.0}
    # The sensors did see something change: contact lost and regained, angles across a good part of the range.
    assert np.ptp(prev_angle[:, 2]) > 0.3


class StaleTouch(Exception):
    pass


def test_first_touch_input_sees_the_feet_on_the_ground(make_spec, make_genome):
    names = ctl.gene_names("decoupled")
    w = np.zeros(51)
    w[names.index("w_in[h0<-touch]")] = 1.0
    spec = make_spec(episode={"steps": 5, "initial_command_steps": 0})
    tr = episode.evaluate(spec, make_genome(weights=w, initial=STAND), record=True).trajectory
    assert tr["foot_contact"].all(), "precondition: the standing feet touch the ground"
    np.testing.assert_allclose(tr["hidden"][1:, [0, 4]], sig(1.0), atol=1e-15)  # from step 1 on touch is right
    if not np.allclose(tr["hidden"][0, [0, 4]], sig(1.0)):
        raise StaleTouch(f"step 0 hidden {tr['hidden'][0, [0, 4]]}")


# -- mirror symmetry ----------------------------------------------------------------


# Bullet solves contacts in sequence, so a symmetric body is symmetric to about 1e-5 after one step, not bit
# for bit; some symmetric motions are unstable and amplify that (e.g. coupled, seed 4: y grows 3x every 10
# steps from step 50 on). These seeds are ones that do not.
@pytest.mark.parametrize("controller, seed", [("decoupled", 0), ("decoupled", 1), ("global_sensing", 2),
                                              ("both_sides", 3), ("coupled", 6)])
def test_symmetric_genome_moves_mirror_symmetrically(make_spec, random_genome, controller, seed):
    spec = make_spec(controller=controller, episode={"steps": 250, "max_yaw": 10.0})
    g = random_genome(controller, seed)
    g[-3:] = g[-6:-3]  # right initial commands = left ones (the networks share their weights)
    tr = episode.evaluate(spec, g, record=True).trajectory
    ang = tr["joint_angle"]
    assert np.abs(tr["waist_position"][:, 1]).max() < 5e-3
    assert np.abs(tr["yaw"]).max() < 5e-3
    assert np.abs(ang[:, :3] - ang[:, 3:]).max() < 5e-3
    assert np.array_equal(tr["motor_output"][:10, :3], tr["motor_output"][:10, 3:])
    # The same genome with one asymmetric initial command breaks all three (so the checks can fail).
    g[-1], g[-4] = 1.0, 0.3
    g[-2], g[-5] = -1.0, 1.0
    tr = episode.evaluate(spec, g, record=True).trajectory
    ang = tr["joint_angle"]
    assert np.abs(ang[:, :3] - ang[:, 3:]).max() > 0.1
    assert np.abs(tr["waist_position"][:, 1]).max() > 5e-3 or np.abs(tr["yaw"]).max() > 5e-3


def test_standing_body_keeps_still_and_symmetric(make_spec, make_genome):
    spec = make_spec(episode={"steps": 300, "initial_command_steps": 300})
    r = episode.evaluate(spec, make_genome(initial=STAND), record=True)
    assert r.stop_name == "completed" and r.steps == 300
    tr = r.trajectory
    assert np.abs(tr["waist_position"][:, :2]).max() < 1e-3
    assert np.abs(tr["waist_position"][:, 2] - 3.4).max() < 0.01
    assert np.abs(tr["yaw"]).max() < 1e-3
    assert tr["foot_contact"].all()


def test_symmetric_fall_is_a_fall_not_a_twist(make_spec, make_genome):
    """Regression: an Euler-angle yaw jumped by pi when the waist pitched past 90 degrees in a backward fall."""
    spec = make_spec(episode={"steps": 300})
    r = episode.evaluate(spec, make_genome(), record=True)  # all genes 0: knees to mid-range, sits back and falls
    assert np.abs(heading(r.trajectory["waist_orientation"])).max() < 1e-2  # it really does not turn
    assert r.stop_name == "fall"
    assert np.abs(r.trajectory["yaw"]).max() < 1e-2


def test_angle_sensors_are_the_linear_map_of_the_true_angle_past_the_joint_limits(make_spec, make_genome):
    """Chosen behaviour (docs/decisions.md, smaller choices): a joint overrunning its soft stop reports its true angle, slightly beyond +-1."""
    names = ctl.gene_names("decoupled")
    w = np.zeros(51)
    for i, src in enumerate(("hip_roll", "hip_pitch", "knee")):
        w[names.index(f"w_in[h{i}<-{src}]")] = 1.0
    spec = make_spec(episode={"steps": 300})
    push = episode.Disturbance(pushes={15: (2000.0, 0.0, 0.0)})  # knocks the body over: the knees overextend
    tr = episode.evaluate(spec, make_genome(weights=w, initial=STAND), record=True, disturbance=push).trajectory
    raw = ctl.from_range(tr["joint_angle"], joint_ranges(spec.body))
    assert np.abs(raw).max() > 1.005, "precondition: some joint went past its limit"
    # Hidden neuron i of leg n sees only joint i's sensor; row t was computed from the state of row t - 1.
    seen = 2 * np.arctanh(tr["hidden"].reshape(-1, 2, 4)[10:, :, :3])
    expected = raw[9:-1].reshape(-1, 2, 3)
    assert np.abs(expected).max() > 1.005, "precondition: the network ran while a joint was past its limit"
    np.testing.assert_allclose(seen, expected, atol=1e-9)


# -- stop conditions ----------------------------------------------------------------


def test_completed(make_spec, make_genome):
    spec = make_spec(episode={"steps": 200, "initial_command_steps": 200})
    r = episode.evaluate(spec, make_genome(initial=STAND))
    assert (r.stop_name, r.steps) == ("completed", 200)
    assert abs(r.fitness) < 1e-3


def test_fall_genuine(make_spec, make_genome):
    spec = make_spec(episode={"steps": 400, "initial_command_steps": 400})
    r = episode.evaluate(spec, make_genome(initial=CROUCH), record=True)
    z = r.trajectory["waist_position"][:, 2]
    assert r.stop_name == "fall" and 20 < r.steps < 400
    assert z[-1] < spec.body.knee_height <= z[:-1].min()  # stopped at the first step below the knee height
    assert r.fitness < -0.5  # it sat back


def test_fall_height_above_the_start_stops_at_once(make_spec, make_genome):
    spec = make_spec(episode={"fall_height": 3.5})
    r = episode.evaluate(spec, make_genome(initial=STAND))
    assert (r.stop_name, r.steps) == ("fall", 1)
    assert episode.evaluate(make_spec(episode={"fall_height": 3.3, "steps": 50, "initial_command_steps": 50}),
                            make_genome(initial=STAND)).stop_name == "completed"


def test_twist(make_spec, make_genome):
    scissor = [0.0, 1.0, 1.0, 0.0, -1.0, 1.0]  # left hip flexed, right extended, knees straight: the body spins
    spec = make_spec(episode={"steps": 300, "initial_command_steps": 300})
    assert spec.episode.max_yaw == 0.9
    r = episode.evaluate(spec, make_genome(initial=scissor), record=True)
    yaw = r.trajectory["yaw"]
    assert r.stop_name == "twist" and r.steps > 50
    assert abs(yaw[-1]) > 0.9 >= np.abs(yaw[:-1]).max()  # stopped at the first step past max_yaw
    np.testing.assert_allclose(yaw, heading(r.trajectory["waist_orientation"]), atol=1e-12)
    assert r.trajectory["waist_position"][:, 2].min() > 3.3  # upright all along: a turn, not a fall
    tight = episode.evaluate(spec.with_overrides(episode={"max_yaw": 0.05}), make_genome(initial=scissor))
    assert tight.stop_name == "twist" and 10 < tight.steps < r.steps
    still = episode.evaluate(make_spec(episode={"steps": 20, "max_yaw": 1e-9}), make_genome(initial=STAND))
    assert still.stop_name == "twist"  # even a standing body's 1e-6 rad of solver noise exceeds that


def test_airborne(make_spec, make_genome):
    spec = make_spec(physics={"gravity": 0.0}, episode={"steps": 300, "initial_command_steps": 300})
    r = episode.evaluate(spec, make_genome(initial=CROUCH), record=True)
    contact = r.trajectory["foot_contact"]
    assert r.stop_name == "airborne"
    assert r.steps > spec.episode.airborne_check_from
    assert not contact[-1].any() and contact[0].all()
    assert r.trajectory["waist_position"][-1, 2] > 3.0  # floated, did not fall
    late = episode.evaluate(spec.with_overrides(episode={"airborne_check_from": 10**6}), make_genome(initial=CROUCH))
    assert (late.stop_name, late.steps) == ("completed", 300)


def test_airborne_is_not_checked_before_its_step(make_spec, make_genome):
    spec = make_spec(physics={"gravity": 0.0}, episode={"steps": 300, "initial_command_steps": 300})
    first = episode.evaluate(spec, make_genome(initial=CROUCH)).steps
    r = episode.evaluate(spec.with_overrides(episode={"airborne_check_from": first + 20}), make_genome(initial=CROUCH))
    assert r.stop_name == "airborne" and r.steps == first + 21


def test_unstable_runaway_scores_zero(make_spec):
    spec = make_spec(**ZERO_G_VIOLENT)
    r = episode.evaluate(spec, np.array(LAUNCH), record=True)
    pos = r.trajectory["waist_position"]
    assert r.stop_name == "unstable" and r.stop_reason == episode.UNSTABLE
    assert abs(pos[-1, 2]) > 1e3 >= np.abs(pos[:-1, 2]).max()
    assert pos[-1, 0] != 0.0 and r.fitness == 0.0  # the waist moved, but an unstable run scores nothing


def test_absurd_body_sizes_are_refused_by_the_spec(make_spec):
    # Sizes so large that the URDF numbers overflow are stopped at the spec, naming the field.
    with pytest.raises(BipedgaError, match=r"body\.knee_height"):
        make_spec(body={"knee_height": 2000.0})
    with pytest.raises(BipedgaError, match=r"body\.socket_radius"):
        make_spec(body={"socket_radius": 1e200})


# -- fitness ------------------------------------------------------------------------


@pytest.mark.parametrize("force, sign", [(1000.0, +1), (-1000.0, -1), (300.0, +1), (-300.0, -1)])
def test_fitness_is_forward_waist_displacement(make_spec, make_genome, force, sign):
    spec = make_spec(episode={"steps": 200, "initial_command_steps": 200})
    push = episode.Disturbance(pushes={20: (force, 0.0, 0.0)})
    r = episode.evaluate(spec, make_genome(initial=STAND), record=True, disturbance=push)
    x = r.trajectory["waist_position"][:, 0]
    assert r.fitness == x[-1] - 0.0  # the waist starts at x = 0
    assert np.sign(r.fitness) == sign and abs(r.fitness) > 0.005


def test_falling_backwards_is_negative(make_spec, make_genome):
    r = episode.evaluate(make_spec(episode={"steps": 300}), make_genome(initial=CROUCH), record=True)
    assert r.fitness < -1.0 and r.fitness == r.trajectory["waist_position"][-1, 0]
    assert np.all(np.diff(r.trajectory["waist_position"][20:, 0]) <= 0)


@pytest.mark.parametrize("measure", ["rear_foot", "feet", "rearmost"])
def test_feet_fitness_does_not_pay_a_fall(make_spec, make_genome, measure):
    """A hard forward shove topples the body: the waist travels about its height, the feet stay
    behind. 'rear_foot' scores the foot further back at the end, 'feet' the feet's mean, so the
    fall pays (almost) nothing. (The airborne stop is off: the shove lifts the feet as it topples.)"""
    push = episode.Disturbance(pushes={20: (3000.0, 0.0, 0.0)})
    kw = dict(episode={"steps": 600, "initial_command_steps": 600, "airborne_check_from": 600})
    waist = episode.evaluate(make_spec(**kw), make_genome(initial=STAND), record=True, disturbance=push)
    foot = episode.evaluate(make_spec(episode={**kw["episode"], "fitness": measure}), make_genome(initial=STAND),
                            record=True, disturbance=push)
    assert waist.stop_name == foot.stop_name == "fall" and waist.steps == foot.steps
    assert waist.fitness > 1.5 and abs(foot.fitness) < 0.5 * waist.fitness
    start = episode.evaluate(make_spec(episode={"steps": 1}), make_genome(initial=STAND), record=True).trajectory
    moved = foot.trajectory["foot_position"][-1, :, 0] - start["foot_position"][0, :, 0]
    expected = {"rear_foot": min(moved), "feet": moved.mean(), "rearmost": min(waist.fitness, *moved)}[measure]
    assert foot.fitness == pytest.approx(expected, abs=1e-3)


# -- bad genomes --------------------------------------------------------------------


@pytest.mark.parametrize("mutate, pattern", [
    (lambda g: g[:-1], "must have length 60"),
    (lambda g: np.r_[g, 0.0], "must have length 60"),
    (lambda g: np.r_[g[:5], 1.5, g[6:]], "index 5 .*must lie in"),
    (lambda g: np.r_[g[:40], -1.01, g[41:]], "index 40 .*must lie in"),
    (lambda g: np.r_[g[:7], np.nan, g[8:]], "index 7 .*must be finite"),
    (lambda g: np.r_[g[:59], np.inf], "index 59 .*must be finite"),
    (lambda g: np.r_[-np.inf, g[1:]], "index 0 .*must be finite"),
])
def test_bad_genomes_are_refused(make_spec, random_genome, mutate, pattern):
    with pytest.raises(BipedgaError, match=pattern):
        episode.evaluate(make_spec(), mutate(random_genome()))


def test_genome_of_another_controller_is_refused(make_spec, random_genome):
    with pytest.raises(BipedgaError, match="'global_sensing' must have length 72"):
        episode.evaluate(make_spec(controller="global_sensing"), random_genome("decoupled"))


# -- determinism --------------------------------------------------------------------


@pytest.fixture(scope="module")
def reference(make_spec, random_genome):
    spec = make_spec(controller="global_sensing", episode={"steps": 200})
    g = random_genome("global_sensing", seed=5)
    return spec, g, episode.evaluate(spec, g, record=True)


def test_recording_does_not_change_the_result(reference):
    spec, g, ref = reference
    plain = episode.evaluate(spec, g)
    assert (plain.fitness, plain.steps, plain.stop_reason) == (ref.fitness, ref.steps, ref.stop_reason)
    assert plain.trajectory is None
    np.testing.assert_array_equal(episode.evaluate_chunk(spec, np.array([g, g])), [[ref.fitness, ref.steps, ref.stop_reason]] * 2)


def test_same_genome_twice_is_bit_identical(reference):
    spec, g, ref = reference
    again = episode.evaluate(spec, g, record=True)
    assert again.fitness == ref.fitness and again.steps == ref.steps
    assert same_trajectory(again.trajectory, ref.trajectory)


def test_bit_identical_after_many_other_evaluations(reference, make_spec, random_genome):
    spec, g, ref = reference
    others = [make_spec(controller=c, episode={"steps": 60}, physics={"time_step": ts})
              for c, ts in (("decoupled", 0.008), ("monolithic", 0.01), ("coupled", 0.004), ("global_sensing", 0.008))]
    for i in range(200):
        s = others[i % len(others)]
        episode.evaluate(s, random_genome(s.controller.value, seed=1000 + i), record=i % 10 == 0)
    again = episode.evaluate(spec, g, record=True)
    assert again.fitness == ref.fitness
    assert same_trajectory(again.trajectory, ref.trajectory)


def test_bit_identical_in_a_fresh_process(reference, tmp_path):
    spec, g, ref = reference
    np.save(tmp_path / "genome.npy", g)
    (tmp_path / "spec.json").write_text(spec.model_dump_json())
    script = textwrap.dedent(f"""
        import numpy as np
        from bipedga import episode
        from bipedga.spec import Spec
        spec = Spec.model_validate_json(open({str(tmp_path / 'spec.json')!r}).read())
        r = episode.evaluate(spec, np.load({str(tmp_path / 'genome.npy')!r}), record=True)
        np.savez({str(tmp_path / 'out.npz')!r}, fitness=r.fitness, steps=r.steps, **r.trajectory)
    """)
    subprocess.run([sys.executable, "-c", script], check=True, capture_output=True, timeout=120)
    out = np.load(tmp_path / "out.npz")
    assert float(out["fitness"]) == ref.fitness and int(out["steps"]) == ref.steps
    assert same_trajectory({k: out[k] for k in ref.trajectory}, ref.trajectory)


def test_bit_identical_in_a_worker_process(reference, random_genome):
    spec, g, ref = reference
    genomes = np.array([random_genome("global_sensing", seed=s) for s in range(4)] + [g])
    ex = LocalExecutor(1)
    try:
        remote = ex.map(episode.record_champion, [(spec, g)])[0]
        chunks = ex.map(episode.evaluate_chunk, [(spec, genomes[:2]), (spec, genomes[2:])])
    finally:
        ex.close()
    assert remote.fitness == ref.fitness and same_trajectory(remote.trajectory, ref.trajectory)
    np.testing.assert_array_equal(np.concatenate(chunks), episode.evaluate_chunk(spec, genomes))


def test_a_reused_world_gives_a_fresh_worlds_results(reference, monkeypatch):
    """A world keeps its plane and only swaps the biped between episodes, resetting fully every
    RESET_EVERY builds and after a decorated (video) build; every path must give exactly the
    result of a fresh world, also right after an episode on a slope (gravity tilted)."""
    spec, g, ref = reference
    monkeypatch.setattr(sim, "RESET_EVERY", 3)
    world = sim.World()
    try:
        paths = []
        for i in range(8):  # crosses the reset boundary twice
            if i == 2:
                episode.evaluate(spec, g, world=world, disturbance=episode.Disturbance(slope=0.05))
            if i == 5:
                world.build(spec, build_urdf(spec.body, morphology_from_genes(np.zeros(3), spec.body), 30.0), visual_ground=True)
                world.add_video_scenery((-2.0, 2.0), (-2.0, 2.0))
            paths.append("reset" if world.ground < 0 or world._removed >= sim.RESET_EVERY or world._decorated else "swap")
            r = episode.evaluate(spec, g, record=True, world=world)
            assert (r.fitness, r.steps, r.stop_reason) == (ref.fitness, ref.steps, ref.stop_reason), f"build {i} ({paths[-1]})"
            assert same_trajectory(r.trajectory, ref.trajectory), f"build {i} ({paths[-1]})"
    finally:
        world.close()
    assert "reset" in paths and paths.count("swap") >= 4


def test_chunk_recording_records_exactly_the_genomes_above_the_threshold(reference, random_genome):
    spec, g, ref = reference
    genomes = np.array([random_genome("global_sensing", seed=s) for s in range(4)] + [g])
    plain = episode.evaluate_chunk(spec, genomes)
    threshold = float(np.sort(plain[:, 0])[2])
    out, recorded = episode.evaluate_chunk_recording(spec, genomes, threshold)
    np.testing.assert_array_equal(out, plain)
    assert sorted(recorded) == list(np.flatnonzero(plain[:, 0] > threshold)) and len(recorded) >= 2
    for i, r in recorded.items():
        again = episode.record_champion(spec, genomes[i])
        assert r.fitness == plain[i, 0] and same_trajectory(r.trajectory, again.trajectory)


def test_a_rerun_that_differs_in_any_figure_is_refused(reference):
    spec, g, ref = reference
    assert episode.check_rerun(ref, ref.fitness, ref.steps, ref.stop_reason) is ref
    for figures in [(ref.fitness + 1e-12, ref.steps, ref.stop_reason), (ref.fitness, ref.steps - 1, ref.stop_reason),
                    (ref.fitness, ref.steps, (ref.stop_reason + 1) % len(episode.STOP_REASONS))]:
        with pytest.raises(BipedgaError, match="determinism broken"):
            episode.check_rerun(ref, *figures)
