"""The body: the base URDF and every generated one parse, load in PyBullet, and carry the spec's numbers."""

from __future__ import annotations

import os
import shutil
import subprocess
import xml.etree.ElementTree as ET

import numpy as np
import pybullet as pb
import pytest

from bipedga import body
from bipedga.errors import BipedgaError
from bipedga.sim import World
from bipedga.spec import BodySpec, parse_spec

CHECK_URDF = shutil.which("check_urdf") or ("/usr/bin/check_urdf" if os.path.exists("/usr/bin/check_urdf") else None)

SEGMENT_PARTS = ("upper_leg", "lower_leg")


@pytest.fixture(scope="module")
def world():
    w = World()
    yield w
    w.close()


def _random_genes(seed: int) -> np.ndarray:
    return np.round(np.random.default_rng(seed).uniform(-1, 1, 3), 2)


def _built(spec, genes) -> str:
    return body.build_urdf(spec.body, body.morphology_from_genes(np.asarray(genes, float), spec.body), spec.actuator.max_torque)


def _rpy_matrix(rpy: str) -> np.ndarray:
    r, p, y = (float(v) for v in rpy.split())
    return np.array(pb.getMatrixFromQuaternion(pb.getQuaternionFromEuler([r, p, y]))).reshape(3, 3)


def _joint_table(w: World) -> list[tuple]:
    return [pb.getJointInfo(w.robot, j, physicsClientId=w.client) for j in range(pb.getNumJoints(w.robot, physicsClientId=w.client))]


# -- parsing and loading --------------------------------------------------------------


def test_base_file_parses_and_loads(world):
    text = body.base_urdf_path().read_text()
    root = ET.fromstring(text)
    assert root.tag == "robot"
    world.build(parse_spec({}), text)
    info = _joint_table(world)
    assert len(info) == 10  # 6 revolute + 2 shank + 2 ankle (fixed)
    revolute = [i[1].decode() for i in info if i[2] == pb.JOINT_REVOLUTE]
    assert tuple(revolute) == body.JOINT_NAMES
    assert [info[j][1].decode() for j in world.joints] == list(body.JOINT_NAMES)
    assert [info[j][12].decode() for j in world.feet] == list(body.FOOT_LINKS)


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_random_morphologies_parse_and_load(world, make_spec, seed):
    spec = make_spec()
    genes = _random_genes(seed)
    text = _built(spec, genes)
    ET.fromstring(text)
    world.build(spec, text)
    names = [i[1].decode() for i in _joint_table(world) if i[2] == pb.JOINT_REVOLUTE]
    assert tuple(names) == body.JOINT_NAMES
    state = world.read()
    assert np.array_equal(state.angles, np.zeros(6))
    world.step()  # contacts are known after the first collision pass
    assert world.read().contact == (True, True)


@pytest.mark.skipif(CHECK_URDF is None, reason="check_urdf not installed (Debian package liburdfdom-tools)")
@pytest.mark.parametrize("which", ["base", "zero", "random-0", "random-1", "extremes", "odd-spec"])
def test_check_urdf_accepts(tmp_path, which):
    if which == "base":
        path = body.base_urdf_path()
    else:
        spec = parse_spec({"body": {"hip_roll_range": [-0.3, 0.1], "segment_length": 1.1}} if which == "odd-spec" else {})
        genes = {"zero": [0, 0, 0], "extremes": [-1, 1, -1], "odd-spec": [0.5, -0.5, 0.25]}.get(which)
        genes = _random_genes(int(which[-1])) if genes is None else genes
        path = tmp_path / f"{which}.urdf"
        path.write_text(_built(spec, genes))
    res = subprocess.run([CHECK_URDF, str(path)], check=False, capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "Successfully Parsed XML" in res.stdout
    assert "root Link: waist has 2 child(ren)" in res.stdout


@pytest.mark.skipif(CHECK_URDF is None, reason="check_urdf not installed (Debian package liburdfdom-tools)")
def test_check_urdf_would_catch_a_broken_file(tmp_path):
    # The check above can fail: the same tool refuses the base file with a joint limit removed.
    root = ET.fromstring(body.base_urdf_path().read_text())
    joint = next(j for j in root.iter("joint") if j.get("name") == "left_knee")
    joint.remove(joint.find("limit"))
    path = tmp_path / "broken.urdf"
    path.write_text(ET.tostring(root, encoding="unicode"))
    assert subprocess.run([CHECK_URDF, str(path)], check=False, capture_output=True, timeout=60).returncode != 0


# -- numbers --------------------------------------------------------------------------


def _inertials(text: str) -> dict[str, tuple[float, np.ndarray, ET.Element]]:
    out = {}
    for link in ET.fromstring(text).iter("link"):
        i = link.find("inertial")
        mass = float(i.find("mass").get("value"))
        t = i.find("inertia")
        diag = np.array([float(t.get(k)) for k in ("ixx", "iyy", "izz")])
        for k in ("ixy", "ixz", "iyz"):
            assert float(t.get(k)) == 0.0
        out[link.get("name")] = (mass, diag, link)
    return out


def _shape(link: ET.Element) -> tuple[ET.Element, np.ndarray]:
    """The collision shape and the direction of its axis (z of the shape frame) in the link frame."""
    col = link.find("collision")
    shape = next(iter(col.find("geometry")))
    assert shape.attrib == next(iter(link.find("visual").find("geometry"))).attrib
    return shape, _rpy_matrix(col.find("origin").get("rpy", "0 0 0"))[:, 2]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_masses_and_inertias_follow_the_shapes(make_spec, seed):
    spec = make_spec(body={"foot_mass": 1.3, "socket_radius": 0.18})
    genes = _random_genes(seed)
    morph = body.morphology_from_genes(genes, spec.body)
    inertials = _inertials(_built(spec, genes))
    assert len(inertials) == 11
    for name, (mass, diag, link) in inertials.items():
        assert mass > 0 and (diag > 0).all(), name
        shape, axis = _shape(link)
        if shape.tag == "sphere":
            r = float(shape.get("radius"))
            assert r == pytest.approx(spec.body.socket_radius)
            assert mass == pytest.approx(spec.body.socket_mass)
            np.testing.assert_allclose(diag, 0.4 * mass * r**2, rtol=1e-8)
            continue
        assert shape.tag == "cylinder", name
        r, length = float(shape.get("radius")), float(shape.get("length"))
        axial, transverse = mass * r**2 / 2, mass * (3 * r**2 + length**2) / 12
        k = int(np.argmax(np.abs(axis)))
        assert abs(axis[k]) == pytest.approx(1.0), name  # the cylinder lies along a link axis
        expected = np.full(3, transverse)
        expected[k] = axial
        np.testing.assert_allclose(diag, expected, rtol=1e-8, err_msg=name)
        part = name.split("_", 1)[-1]
        if name == "waist":
            assert k == 1  # across the hips
            assert (r, mass, length) == pytest.approx((morph.waist_radius, morph.waist_mass, spec.body.hip_separation))
        elif part in SEGMENT_PARTS:
            assert k == 2  # along the leg
            assert (r, mass, length) == pytest.approx((morph.radius(part), morph.mass(part), spec.body.segment_length))
        else:
            assert part == "foot" and k == 0  # along the walking direction
            assert (r, mass, length) == pytest.approx((spec.body.foot_radius, spec.body.foot_mass, spec.body.foot_length))


def test_pybullet_uses_the_files_masses_and_inertias(world, make_spec):
    spec = make_spec()
    genes = np.array([-1.0, 0.3, 1.0])
    text = _built(spec, genes)
    inertials = _inertials(text)
    world.build(spec, text)
    c = world.client
    names = {-1: "waist"} | {i[0]: i[12].decode() for i in _joint_table(world)}
    total = 0.0
    for link, name in names.items():
        d = pb.getDynamicsInfo(world.robot, link, physicsClientId=c)
        mass, diag, _ = inertials[name]
        assert d[0] == pytest.approx(mass, rel=1e-9), name
        np.testing.assert_allclose(d[2], diag, rtol=1e-6, err_msg=name)
        total += d[0]
    m = body.morphology_from_genes(genes, spec.body)
    assert total == pytest.approx(4 * 1.0 + 2 * 1.0 + 2 * (m.lower_leg_mass + m.upper_leg_mass) + m.waist_mass)


def test_morphology_genes_map_linearly_onto_radius_and_mass():
    b = BodySpec()
    lo, mid, hi = (body.morphology_from_genes(np.full(3, g), b) for g in (-1.0, 0.0, 1.0))
    for part in body.EVOLVED_PARTS:
        assert (lo.radius(part), lo.mass(part)) == pytest.approx((0.04, 0.1))
        assert (mid.radius(part), mid.mass(part)) == pytest.approx((0.10, 0.25))
        assert (hi.radius(part), hi.mass(part)) == pytest.approx((0.16, 0.4))
    m = body.morphology_from_genes(np.array([-1.0, 0.0, 0.5]), b)
    assert (m.lower_leg_radius, m.upper_leg_radius, m.waist_radius) == pytest.approx((0.04, 0.10, 0.13))
    with pytest.raises(BipedgaError, match="3 genes"):
        body.morphology_from_genes(np.zeros(4), b)


# -- joints ---------------------------------------------------------------------------


def test_joint_ranges_follow_joint_names():
    b = BodySpec(hip_roll_range=(-0.1, 0.2), hip_pitch_range=(-0.3, 0.4), knee_range=(-1.0, 0.0))
    r = body.joint_ranges(b)
    assert r.shape == (6, 2)
    expected = {"hip_roll": (-0.1, 0.2), "hip_pitch": (-0.3, 0.4), "knee": (-1.0, 0.0)}
    for name, row in zip(body.JOINT_NAMES, r):
        assert tuple(row) == expected[name.split("_", 1)[1]]


@pytest.mark.parametrize("ranges", [{}, {"hip_roll_range": [-0.2, 0.35], "hip_pitch_range": [-0.7, 0.5], "knee_range": [-2.0, -0.1]}])
def test_joint_limits_in_pybullet_come_from_the_spec(world, make_spec, ranges):
    spec = make_spec(body=ranges, actuator={"max_torque": 4.5})
    world.build(spec, _built(spec, [0.1, 0.2, 0.3]))
    info = _joint_table(world)
    for j, name, (lo, hi) in zip(world.joints, body.JOINT_NAMES, body.joint_ranges(spec.body)):
        assert info[j][1].decode() == name
        assert (info[j][8], info[j][9]) == pytest.approx((lo, hi), abs=1e-8), name
        assert info[j][10] == pytest.approx(4.5)


def test_joint_axes_are_anatomical_and_mirrored(world, make_spec):
    """Positive roll moves the foot outward, positive pitch forward, negative knee backward, on both sides."""
    spec = make_spec()
    world.build(spec, _built(spec, [0, 0, 0]))
    c, robot = world.client, world.robot

    def feet_after(angles):
        for j, a in zip(world.joints, angles):
            pb.resetJointState(robot, j, a, physicsClientId=c)
        return world.foot_positions()

    rest = feet_after(np.zeros(6))
    # (joint, angle, world axis the foot moves along, expected sign of the move for left and right foot)
    for k, angle, axis, direction in ((0, +0.2, 1, [+1, -1]),   # roll: abduction, feet outward
                                      (1, +0.2, 0, [+1, +1]),   # pitch: flexion, feet forward
                                      (2, -0.2, 0, [-1, -1])):  # knee: flexion, feet backward
        q = np.zeros(6)
        q[k] = q[3 + k] = angle
        moved = feet_after(q) - rest
        assert (moved[:, axis] * direction > 0.05).all(), (body.JOINT_NAMES[k], moved)
        # Identical angles on both sides give mirror images: x and z equal, y opposite.
        np.testing.assert_allclose(moved[0] * [1, -1, 1], moved[1], atol=1e-12)

    rng = np.random.default_rng(0)
    q = np.tile(rng.uniform(-0.3, 0.0, 3), 2)
    feet = feet_after(q)
    np.testing.assert_allclose(feet[0] * [1, -1, 1], feet[1], atol=1e-12)


def test_start_pose(world, make_spec):
    spec = make_spec()
    world.build(spec, _built(spec, [0.2, -0.4, 0.6]))
    c = world.client
    info = _joint_table(world)
    link_z = {i[12].decode(): pb.getLinkState(world.robot, i[0], physicsClientId=c)[4][2] for i in info}
    state = world.read()
    assert state.position[2] == pytest.approx(body.start_height(spec.body)) == pytest.approx(3.4)
    assert link_z["left_hip_socket"] == pytest.approx(3.4) and link_z["right_hip_socket"] == pytest.approx(3.4)
    assert link_z["left_knee_socket"] == pytest.approx(1.8) and link_z["right_knee_socket"] == pytest.approx(1.8)
    # The cylindrical feet rest on the ground: their axis is one foot radius up.
    np.testing.assert_allclose(world.foot_positions()[:, 2], spec.body.foot_radius, atol=1e-9)
    np.testing.assert_allclose(world.foot_positions()[:, 1], [0.8, -0.8], atol=1e-9)
    assert np.array_equal(state.velocities, np.zeros(6))
    world.step()
    assert world.read().contact == (True, True)


# -- build_urdf reproduces the committed file ----------------------------------------


def _numbers(elem: ET.Element, path: str = "") -> list[tuple[str, str, object]]:
    out = []
    here = f"{path}/{elem.tag}[{elem.get('name', '')}]"
    for k, v in sorted(elem.attrib.items()):
        try:
            out.append((here, k, [float(x) for x in v.split()]))
        except ValueError:
            out.append((here, k, v))
    for child in elem:
        out.extend(_numbers(child, here))
    return out


def test_default_spec_and_zero_genes_equal_the_base_file():
    spec = parse_spec({})
    built = _numbers(ET.fromstring(_built(spec, [0, 0, 0])))
    base = _numbers(ET.fromstring(body.base_urdf_path().read_text()))
    assert [(p, k) for p, k, _ in built] == [(p, k) for p, k, _ in base]
    n_numbers = 0
    for (p, k, a), (_, _, b) in zip(built, base):
        if isinstance(a, list) and isinstance(b, list):
            # The base file is written with 6-7 significant digits.
            np.testing.assert_allclose(a, b, rtol=2e-6, atol=1e-9, err_msg=f"{p} {k}")
            n_numbers += len(a)
        else:
            assert a == b, f"{p} {k}"
    assert n_numbers > 200


def test_spec_changes_reach_the_urdf():
    spec = parse_spec({"body": {"segment_length": 1.2, "hip_separation": 2.0, "knee_height": 1.5}})
    root = ET.fromstring(_built(spec, [0, 0, 0]))
    joints = {j.get("name"): j for j in root.iter("joint")}
    assert joints["left_hip_roll"].find("origin").get("xyz") == "0 1 0"
    assert joints["right_hip_roll"].find("origin").get("xyz") == "0 -1 0"
    assert joints["left_knee"].find("origin").get("xyz") == "0 0 -1.2"
    assert [float(v) for v in joints["right_ankle"].find("origin").get("xyz").split()] == pytest.approx([0, 0, -1.1])
    assert body.start_height(spec.body) == pytest.approx(2.7)


# -- merged fixed links (spec.physics.merge_fixed_links) -------------------------------


def _tensor(inertia: ET.Element) -> np.ndarray:
    """The symmetric 3x3 tensor of a URDF <inertia> element."""
    return np.array([[float(inertia.get("i" + "".join(sorted(a + b)))) for b in "xyz"] for a in "xyz"])


def _part_tensors(text: str, side: str) -> list[tuple[float, np.ndarray, np.ndarray]]:
    """(mass, centre in the knee socket's frame, 3x3 inertia about that centre in the knee frame) of the
    knee socket, lower leg and foot of one leg of a URDF with separate links, from its numbers."""
    root = ET.fromstring(text)
    links = {link.get("name"): link for link in root.iter("link")}
    joints = {j.get("name"): j for j in root.iter("joint")}
    offset = np.zeros(3)
    out = []
    for part, joint in (("knee_socket", None), ("lower_leg", "shank"), ("foot", "ankle")):
        if joint is not None:
            origin = joints[f"{side}_{joint}"].find("origin")
            assert origin.get("rpy") in (None, "0 0 0")
            offset = offset + np.array([float(v) for v in origin.get("xyz").split()])
        inertial = links[f"{side}_{part}"].find("inertial")
        assert inertial.find("origin").get("rpy") in (None, "0 0 0")
        t = inertial.find("inertia")
        tensor = _tensor(t)
        com = offset + np.array([float(v) for v in inertial.find("origin").get("xyz").split()])
        out.append((float(inertial.find("mass").get("value")), com, tensor))
    return out


def _combined(parts) -> tuple[float, np.ndarray, np.ndarray]:
    """Mass, centre and inertia tensor about the centre of rigidly joined parts (parallel-axis theorem)."""
    m = sum(p[0] for p in parts)
    c = sum(p[0] * p[1] for p in parts) / m
    tensor = np.zeros((3, 3))
    for mi, ci, ti in parts:
        d = ci - c
        tensor += ti + mi * (d @ d * np.eye(3) - np.outer(d, d))
    return m, c, tensor


@pytest.mark.parametrize("genes", [[0, 0, 0], [-1, 1, -1], [0.37, -0.81, 0.05]])
def test_merged_leg_carries_the_parts_combined_mass_centre_and_inertia(world, make_spec, genes):
    spec = make_spec()
    m = body.morphology_from_genes(np.asarray(genes, float), spec.body)
    separate = body.build_urdf(spec.body, m, spec.actuator.max_torque, merge=False)
    merged = body.build_urdf(spec.body, m, spec.actuator.max_torque, merge=True)
    links = {link.get("name"): link for link in ET.fromstring(merged).iter("link")}
    assert sorted(links) == sorted({"waist", "left_hip_socket", "left_upper_leg", "left_foot",
                                    "right_hip_socket", "right_upper_leg", "right_foot"})
    world.build(spec, merged)
    c = world.client
    for side, link_index in zip(body.SIDES, world.feet):
        mass, centre, tensor = _combined(_part_tensors(separate, side))
        inertial = links[f"{side}_foot"].find("inertial")
        t = inertial.find("inertia")
        written = _tensor(t)
        assert float(inertial.find("mass").get("value")) == pytest.approx(mass, rel=1e-12, abs=0)
        np.testing.assert_allclose([float(v) for v in inertial.find("origin").get("xyz").split()], centre, rtol=0, atol=1e-12)
        np.testing.assert_allclose(written, tensor, rtol=1e-12, atol=1e-15)
        # What PyBullet loaded: the same mass, centre of mass and principal moments.
        d = pb.getDynamicsInfo(world.robot, link_index, physicsClientId=c)
        assert d[0] == pytest.approx(mass, rel=1e-12)
        np.testing.assert_allclose(d[3], centre, rtol=0, atol=1e-12)
        np.testing.assert_allclose(d[2], np.diag(tensor), rtol=1e-12)
        # All three collision shapes stay on the merged link, at their places.
        shapes = pb.getCollisionShapeData(world.robot, link_index, physicsClientId=c)
        assert sorted(s[2] for s in shapes) == sorted([pb.GEOM_SPHERE, pb.GEOM_CYLINDER, pb.GEOM_CYLINDER])


@pytest.mark.skipif(CHECK_URDF is None, reason="check_urdf not installed (Debian package liburdfdom-tools)")
@pytest.mark.parametrize("genes", [[0, 0, 0], [-1, 1, -1]])
def test_check_urdf_accepts_merged_legs(tmp_path, make_spec, genes):
    spec = make_spec()
    path = tmp_path / "merged.urdf"
    path.write_text(body.build_urdf(spec.body, body.morphology_from_genes(np.asarray(genes, float), spec.body),
                                    spec.actuator.max_torque, merge=True))
    res = subprocess.run([CHECK_URDF, str(path)], check=False, capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "root Link: waist has 2 child(ren)" in res.stdout


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_merged_and_separate_legs_put_the_feet_in_the_same_place(make_spec, seed):
    """The foot's centre of a merged leg is its cylinder's centre: the same point as a separate foot link's,
    in the start pose and in any pose of waist and joints."""
    spec = make_spec()
    rng = np.random.default_rng(seed)
    m = body.morphology_from_genes(_random_genes(seed), spec.body)
    base_pos, base_orn = rng.uniform(-1, 1, 3) + [0, 0, 3], pb.getQuaternionFromEuler(rng.uniform(-0.6, 0.6, 3))
    angles = rng.uniform(-0.4, 0.0, 6)
    feet = {}
    for merge in (False, True):
        w = World()
        try:
            w.build(spec, body.build_urdf(spec.body, m, spec.actuator.max_torque, merge=merge))
            assert (w.foot_offset is None) == (not merge)
            start = w.foot_positions()
            w.step()
            touching = w.read().contact
            pb.resetBasePositionAndOrientation(w.robot, base_pos, base_orn, physicsClientId=w.client)
            for j, a in zip(w.joints, angles):
                pb.resetJointState(w.robot, j, a, physicsClientId=w.client)
            feet[merge] = (start, w.foot_positions(), touching)
        finally:
            w.close()
    np.testing.assert_allclose(feet[True][0], feet[False][0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(feet[True][0][:, 2], spec.body.foot_radius, atol=1e-9)
    np.testing.assert_allclose(feet[True][1], feet[False][1], rtol=0, atol=1e-9)
    assert feet[True][2] == feet[False][2] == (True, True)


def test_spinning_friction_holds_a_standing_biped_against_a_turn(world, make_spec):
    """physics.spinning_friction is set on the ground (a kept world does not carry it to the next
    episode) and is what resists a torque about the vertical: 20 units on the waist for 100 steps
    turn the standing biped by over a radian at PyBullet's 0, and by almost nothing at 0.2."""
    turned = {}
    for spin in (0.0, 0.2, 0.0):
        spec = make_spec(physics={"spinning_friction": spin})
        world.build(spec, _built(spec, [0, 0, 0]))
        c = world.client
        assert pb.getDynamicsInfo(world.ground, -1, physicsClientId=c)[7] == spin
        for _ in range(100):
            pb.applyExternalTorque(world.robot, -1, [0, 0, 20.0], pb.WORLD_FRAME, physicsClientId=c)
            pb.stepSimulation(physicsClientId=c)
        yaw = pb.getEulerFromQuaternion(pb.getBasePositionAndOrientation(world.robot, physicsClientId=c)[1])[2]
        turned.setdefault(spin, []).append(abs(yaw))
    assert min(turned[0.0]) > 1.0 and turned[0.0][0] == turned[0.0][1]
    assert turned[0.2][0] < 0.01
