"""The biped's body: joint names and ranges, morphology from genes, and each individual's URDF.

Pure: builds XML text from the base file `urdf/biped.urdf` with ElementTree; no physics here.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from bipedga.errors import BipedgaError
from bipedga.spec import BodySpec

#: Column order of every joint array in bipedga (a public contract).
JOINT_NAMES: tuple[str, ...] = (
    "left_hip_roll", "left_hip_pitch", "left_knee",
    "right_hip_roll", "right_hip_pitch", "right_knee",
)
FOOT_LINKS: tuple[str, str] = ("left_foot", "right_foot")
#: The links each leg's fixed joints (shank, ankle) join rigidly, knee to foot; with merged fixed
#: links they are one link named after the foot (FOOT_LINKS), whose frame is the knee's.
MERGED_PARTS: tuple[str, ...] = ("knee_socket", "lower_leg", "foot")
SIDES: tuple[str, str] = ("left", "right")
#: The three evolved parts, in the order of the genome's morphology genes.
EVOLVED_PARTS: tuple[str, ...] = ("lower_leg", "upper_leg", "waist")


def base_urdf_path() -> Path:
    """The base URDF, found beside the package (source tree) or inside it (installed wheel)."""
    here = Path(__file__).resolve().parent
    for candidate in (here / "urdf" / "biped.urdf", here.parent / "urdf" / "biped.urdf"):
        if candidate.is_file():
            return candidate
    raise BipedgaError(f"base URDF not found: looked for urdf/biped.urdf beside {here}")


@lru_cache(maxsize=1)
def _base_tree_text() -> str:
    return base_urdf_path().read_text()


def joint_ranges(body: BodySpec) -> np.ndarray:
    """(6, 2) array of [low, high] for each joint, in JOINT_NAMES order."""
    per_leg = [body.hip_roll_range, body.hip_pitch_range, body.knee_range]
    return np.array(per_leg + per_leg, dtype=float)


@dataclass(frozen=True)
class Morphology:
    """Radius (ul) and mass (um) of the three evolved parts, shared by both sides."""

    lower_leg_radius: float
    lower_leg_mass: float
    upper_leg_radius: float
    upper_leg_mass: float
    waist_radius: float
    waist_mass: float

    def radius(self, part: str) -> float:
        return getattr(self, f"{part}_radius")

    def mass(self, part: str) -> float:
        return getattr(self, f"{part}_mass")


def morphology_from_genes(genes: np.ndarray, body: BodySpec) -> Morphology:
    """Map the 3 morphology genes in [-1, 1] (lower leg, upper leg, waist) linearly onto radius and mass."""
    genes = np.asarray(genes, dtype=float)
    if genes.shape != (3,):
        raise BipedgaError(f"morphology needs 3 genes, got {genes.shape}")
    u = (genes + 1.0) / 2.0
    r_lo, r_hi = body.radius_range
    m_lo, m_hi = body.mass_range
    values: dict[str, float] = {}
    for part, ui in zip(EVOLVED_PARTS, u):
        values[f"{part}_radius"] = float(r_lo + (r_hi - r_lo) * ui)
        values[f"{part}_mass"] = float(m_lo + (m_hi - m_lo) * ui)
    return Morphology(**values)


def _cylinder_inertia(mass: float, radius: float, length: float) -> tuple[float, float]:
    """(axial, transverse) moments of a solid cylinder about its centre."""
    return mass * radius**2 / 2.0, mass * (3.0 * radius**2 + length**2) / 12.0


def _fmt(x: float) -> str:
    return f"{x:.9g}"


def _set_inertial(link: ET.Element, mass: float, diag: tuple[float, float, float], xyz: tuple[float, float, float]) -> None:
    inertial = link.find("inertial")
    inertial.find("origin").set("xyz", " ".join(_fmt(v) for v in xyz))
    inertial.find("mass").set("value", _fmt(mass))
    inertia = inertial.find("inertia")
    for key, v in zip(("ixx", "iyy", "izz"), diag):
        inertia.set(key, _fmt(v))


def _set_shape(link: ET.Element, xyz: tuple[float, float, float], **geometry: float) -> None:
    for tag in ("visual", "collision"):
        elem = link.find(tag)
        elem.find("origin").set("xyz", " ".join(_fmt(v) for v in xyz))
        shape = next(iter(elem.find("geometry")))
        for key, v in geometry.items():
            shape.set(key, _fmt(v))


def foot_drop(body: BodySpec) -> float:
    """Distance from the knee axis down the lower leg to the foot's axis (the foot's centre), ul."""
    return body.knee_height - body.foot_radius


def _merge_leg(root: ET.Element, links: dict[str, ET.Element], joints: dict[str, ET.Element], side: str) -> None:
    """Make the knee socket, lower leg and foot of one leg (joined by the fixed joints shank and
    ankle) one link named after the foot, in the knee socket's frame (the knee joint's child frame).

    The link carries the parts' combined mass, centre of mass and inertia tensor (parallel-axis
    theorem) and every part's collision and visual shape at its place. The parts' centres lie on
    the link's z axis and their principal axes along the link's axes (the foot's cylinder axis
    along x), so the combined tensor about the combined centre is diagonal. Numbers are written
    to 17 significant digits: they are computed, not read from the base file.
    """
    names = [f"{side}_{p}" for p in MERGED_PARTS]
    parts = [links[n] for n in names]
    shank, ankle = joints[f"{side}_shank"], joints[f"{side}_ankle"]
    # Offset of each part's frame from the knee socket's frame: the fixed joints' origins, along z.
    offsets = [0.0, float(shank.find("origin").get("xyz").split()[2])]
    offsets.append(offsets[1] + float(ankle.find("origin").get("xyz").split()[2]))
    masses, coms, diags = [], [], []
    for link, dz in zip(parts, offsets):
        inertial = link.find("inertial")
        masses.append(float(inertial.find("mass").get("value")))
        coms.append(dz + float(inertial.find("origin").get("xyz").split()[2]))
        tensor = inertial.find("inertia")
        diags.append([float(tensor.get(k)) for k in ("ixx", "iyy", "izz")])
    m = sum(masses)
    z = sum(mi * zi for mi, zi in zip(masses, coms)) / m
    ixx = sum(d[0] + mi * (zi - z) ** 2 for mi, zi, d in zip(masses, coms, diags))
    iyy = sum(d[1] + mi * (zi - z) ** 2 for mi, zi, d in zip(masses, coms, diags))
    izz = sum(d[2] for d in diags)  # every centre on the z axis: no shift about z

    merged = ET.Element("link", name=f"{side}_foot")
    inertial = ET.SubElement(merged, "inertial")
    ET.SubElement(inertial, "origin", xyz=f"0 0 {z!r}", rpy="0 0 0")
    ET.SubElement(inertial, "mass", value=repr(m))
    ET.SubElement(inertial, "inertia", ixx=repr(ixx), ixy="0", ixz="0", iyy=repr(iyy), iyz="0", izz=repr(izz))
    for tag in ("visual", "collision"):
        for link, dz in zip(parts, offsets):
            elem = link.find(tag)
            if elem is None:
                continue
            elem = ET.fromstring(ET.tostring(elem))
            origin = elem.find("origin")
            x, y, oz = (float(v) for v in origin.get("xyz").split())
            origin.set("xyz", f"{x!r} {y!r} {dz + oz!r}")
            merged.append(elem)
    # Replace the three links by the merged one (where the knee socket was) and drop the fixed joints.
    children = list(root)
    root.insert(children.index(parts[0]), merged)
    for link in parts:
        root.remove(link)
    root.remove(shank)
    root.remove(ankle)
    joints[f"{side}_knee"].find("child").set("link", merged.get("name"))


@lru_cache(maxsize=1024)
def build_urdf(body: BodySpec, morph: Morphology, max_torque: float, merge: bool = False) -> str:
    """URDF text of one individual: the base file with every number set from the spec and morphology.

    merge: each leg's knee socket, lower leg and foot become one link (spec.physics.merge_fixed_links,
    `_merge_leg`), the same rigid body for the physics with two links fewer to solve.
    Cached: a population shares few morphologies (3 genes of 201 values), and the XML work
    would otherwise be a noticeable part of setting up each evaluation.
    """
    root = ET.fromstring(_base_tree_text())
    links = {link.get("name"): link for link in root.iter("link")}
    joints = {joint.get("name"): joint for joint in root.iter("joint")}
    seg = body.segment_length

    # Waist: a cylinder across the hips (axis y in the link frame, set by the base file's rpy).
    axial, trans = _cylinder_inertia(morph.waist_mass, morph.waist_radius, body.hip_separation)
    _set_inertial(links["waist"], morph.waist_mass, (trans, axial, trans), (0, 0, 0))
    _set_shape(links["waist"], (0, 0, 0), radius=morph.waist_radius, length=body.hip_separation)

    sphere = 0.4 * body.socket_mass * body.socket_radius**2
    foot_axial, foot_trans = _cylinder_inertia(body.foot_mass, body.foot_radius, body.foot_length)
    drop = foot_drop(body)  # knee axis to foot axis
    ranges = dict(zip(JOINT_NAMES, joint_ranges(body)))
    for side in SIDES:
        for socket in ("hip_socket", "knee_socket"):
            link = links[f"{side}_{socket}"]
            _set_inertial(link, body.socket_mass, (sphere, sphere, sphere), (0, 0, 0))
            _set_shape(link, (0, 0, 0), radius=body.socket_radius)
        for part in ("upper_leg", "lower_leg"):
            m, r = morph.mass(part), morph.radius(part)
            axial, trans = _cylinder_inertia(m, r, seg)
            _set_inertial(links[f"{side}_{part}"], m, (trans, trans, axial), (0, 0, -seg / 2))
            _set_shape(links[f"{side}_{part}"], (0, 0, -seg / 2), radius=r, length=seg)
        # The foot's cylinder lies along x (rpy in the base file), so x is its axial direction.
        _set_inertial(links[f"{side}_foot"], body.foot_mass, (foot_axial, foot_trans, foot_trans), (0, 0, 0))
        _set_shape(links[f"{side}_foot"], (0, 0, 0), radius=body.foot_radius, length=body.foot_length)

        y = body.hip_separation / 2 * (1 if side == "left" else -1)
        joints[f"{side}_hip_roll"].find("origin").set("xyz", f"0 {_fmt(y)} 0")
        joints[f"{side}_knee"].find("origin").set("xyz", f"0 0 {_fmt(-seg)}")
        joints[f"{side}_ankle"].find("origin").set("xyz", f"0 0 {_fmt(-drop)}")
        for dof in ("hip_roll", "hip_pitch", "knee"):
            limit = joints[f"{side}_{dof}"].find("limit")
            lo, hi = ranges[f"{side}_{dof}"]
            limit.set("lower", _fmt(lo))
            limit.set("upper", _fmt(hi))
            limit.set("effort", _fmt(max_torque))
        if merge:
            _merge_leg(root, links, joints, side)
    return ET.tostring(root, encoding="unicode")


def start_height(body: BodySpec) -> float:
    """Height of the waist (the base link's origin) above the ground in the start pose."""
    return body.knee_height + body.segment_length

