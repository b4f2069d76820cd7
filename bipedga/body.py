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


@lru_cache(maxsize=1024)
def build_urdf(body: BodySpec, morph: Morphology, max_torque: float) -> str:
    """URDF text of one individual: the base file with every number set from the spec and morphology.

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
    foot_drop = body.knee_height - body.foot_radius  # knee axis to foot axis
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
        joints[f"{side}_ankle"].find("origin").set("xyz", f"0 0 {_fmt(-foot_drop)}")
        for dof in ("hip_roll", "hip_pitch", "knee"):
            limit = joints[f"{side}_{dof}"].find("limit")
            lo, hi = ranges[f"{side}_{dof}"]
            limit.set("lower", _fmt(lo))
            limit.set("upper", _fmt(hi))
            limit.set("effort", _fmt(max_torque))
    return ET.tostring(root, encoding="unicode")


def start_height(body: BodySpec) -> float:
    """Height of the waist (the base link's origin) above the ground in the start pose."""
    return body.knee_height + body.segment_length

