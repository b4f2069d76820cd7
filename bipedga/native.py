"""The native boundary: the compiled step loop (bipedga/_loop.c), pybullet's C library it drives, and the loop's arguments.

Everything that crosses into C lives here: finding pybullet's client handles in its symbol table,
binding the loop to pybullet's C API, checking at load time that the loop and the Python side
agree on their shared conventions, and the one structured argument object every episode passes.
pybullet itself is imported by `bipedga.sim`; this module only needs its library's path.
"""

from __future__ import annotations

import ctypes
import math
import os
import struct
from collections.abc import Callable
from dataclasses import dataclass, fields
from types import ModuleType
from typing import Any

import numpy as np

from bipedga.errors import BipedgaError


def elf_symbols(path: str, names: list[str]) -> dict[str, tuple[int, int]]:
    """{name: (value, size)} of the named symbols in a 64-bit little-endian ELF file's symbol table (.symtab)."""
    with open(path, "rb") as f:
        head = f.read(64)
        if head[:6] != b"\x7fELF\x02\x01":
            return {}
        shoff, = struct.unpack_from("<Q", head, 0x28)
        shentsize, shnum = struct.unpack_from("<HH", head, 0x3A)
        f.seek(shoff)
        sections = [struct.unpack_from("<IIQQQQIIQQ", f.read(shentsize)) for _ in range(shnum)]
        found: dict[str, tuple[int, int]] = {}
        for sh in sections:
            if sh[1] != 2:  # SHT_SYMTAB
                continue
            strtab = sections[sh[6]]
            f.seek(strtab[4])
            strings = f.read(strtab[5])
            f.seek(sh[4])
            symbols = np.frombuffer(f.read(sh[5]), dtype=np.dtype([("name", "<u4"), ("info", "u1"), ("other", "u1"),
                                                                   ("shndx", "<u2"), ("value", "<u8"), ("size", "<u8")]))
            for name in names:
                at = strings.find(b"\0" + name.encode() + b"\0")
                hit = symbols[symbols["name"] == at + 1] if at >= 0 else symbols[:0]
                if len(hit) == 1:
                    found[name] = (int(hit["value"][0]), int(hit["size"][0]))
        return found


def load_loop(library: str, pybullet_version: str) -> tuple[ModuleType | None, str | None]:
    """bipedga._loop bound to the pybullet C library at `library`, or (None, the message saying why it is not)."""
    try:
        from bipedga import _loop
    except ImportError as exc:
        return None, (f"bipedga's compiled step loop (bipedga/_loop.c) is not built ({exc}); "
                      "rebuild it with a C compiler: make install (or pip install -e .)")
    try:
        _loop.bind(library)
    except RuntimeError as exc:
        return None, f"PyBullet {pybullet_version}: {exc}; bipedga's compiled step loop needs a PyBullet 3.2.x (3.2.7 is tested)"
    return _loop, None


_HANDLES: dict[str, tuple[int, int] | None] = {}


def client_handles(library: str) -> tuple[int, int] | None:
    """(address, length) of pybullet's array of client handles (sPhysicsClients1) in this process, or None if not found."""
    if library not in _HANDLES:
        _HANDLES[library] = None
        try:
            syms = elf_symbols(library, ["b3ConnectPhysicsDirect", "sPhysicsClients1"])
            lib = ctypes.CDLL(library, mode=os.RTLD_NOLOAD | os.RTLD_NOW)
            connect = ctypes.cast(lib.b3ConnectPhysicsDirect, ctypes.c_void_p).value
        except (OSError, AttributeError, ValueError, struct.error):
            return None
        if len(syms) == 2 and connect:
            value, size = syms["sPhysicsClients1"]
            _HANDLES[library] = (connect - syms["b3ConnectPhysicsDirect"][0] + value, size // 8)
    return _HANDLES[library]


def client_handle(loop: ModuleType, handles: tuple[int, int] | None, client: int, body: int, joints: int,
                  pybullet: str) -> int:
    """Client `client`'s b3PhysicsClientHandle, used only if through it the loop sees `body` with its `joints` joints.

    pybullet keeps its handles in a static array indexed by client id; `handles` is where that array
    is (client_handles). There is no slower fallback: a PyBullet whose library no longer fits must
    fail every evaluation (and `make test`) at once, naming itself (`pybullet`: its version and path).
    """
    address = None
    if handles is not None and 0 <= client < handles[1] and body >= 0:
        address = ctypes.c_void_p.from_address(handles[0] + 8 * client).value
    if not address or loop.num_joints(address, body) != joints:
        found = "no client handle array (sPhysicsClients1) in its symbol table" if handles is None else \
            f"client {client}'s handle does not see its biped"
        raise BipedgaError(f"PyBullet {pybullet}: {found}, so bipedga's compiled "
                           f"step loop cannot drive it; install a PyBullet it was written for (3.2.x; 3.2.7 is tested)")
    return address


def check_conventions(loop: ModuleType, stop_reasons: tuple[str, ...], record_fields: int, layouts: dict[str, int]) -> None:
    """Refuse a loop whose stop reasons, record row or input layouts are not the Python side's (a C or Python edit made alone)."""
    theirs = (tuple(loop.STOP_REASONS), int(loop.RECORD_FIELDS), dict(loop.INPUT_LAYOUTS))
    ours = (tuple(stop_reasons), record_fields, dict(layouts))
    for what, a, b in zip(("stop reasons", "record columns", "input layouts"), theirs, ours):
        if a != b:
            raise ImportError(f"bipedga/_loop.c and bipedga/episode.py disagree on the {what}: {a!r} in C, {b!r} in Python; "
                              "rebuild the extension (make install) or make the two agree")


@dataclass(frozen=True)
class LoopArgs:
    """Everything one episode's compiled loop takes, in _loop.c's order (see the comment above its run())."""

    client: int  # b3PhysicsClientHandle (client_handle)
    body: int
    ground: int
    positions: tuple[int, ...]  # the six joints' position-vector (q) indices, JOINT_NAMES order
    dofs: tuple[int, ...]  # their velocity-vector (u) indices
    feet: tuple[int, int]  # the links whose contacts with the ground are the touch sensors
    input_layout: int  # INPUT_LAYOUTS value: how the inputs are filled
    n_nets: int
    n_inputs: int
    n_hidden: int
    cross: int  # contralateral hidden inputs per net (the coupled control)
    w_hidden: np.ndarray
    w_output: np.ndarray
    initial_targets: np.ndarray  # desired angles of the initial-command steps, rad
    initial_outputs: np.ndarray  # the genome's initial commands, as motor outputs
    sense_gain: np.ndarray  # angle sensor = gain * angle + offset
    sense_offset: np.ndarray
    motor_gain: np.ndarray  # desired angle = gain * output + offset
    motor_offset: np.ndarray
    kp: float
    max_torque: float
    fall_height: float
    max_yaw: float
    steps: int
    initial_command_steps: int
    airborne_check_from: int
    read_feet: bool  # feet positions each step (global sensing, or a fitness that measures the feet)
    position_input_scale: float
    touch_tolerance: float
    merged_feet: bool  # the foot is merged into its leg: its centre is offset from the link's
    foot_offset: float
    time_step: float
    record: np.ndarray | None  # writable (steps, RECORD_FIELDS + hidden) array, or None
    noise: np.ndarray | None  # (rows, 6) sensor noise, or None
    pushes: np.ndarray | None  # (k, 4): step, force x, y, z
    on_step: Callable[..., Any] | None
    world_frame: int  # pybullet.WORLD_FRAME
    mirrored_heading: bool


def run(loop: ModuleType, args: LoopArgs) -> tuple[int, int, float, float, tuple[float, float], tuple[float, float]]:
    """One episode: (steps run, stop reason, waist x at start and end, feet x at start and end)."""
    # Not dataclasses.astuple: it deep-copies, and `record` must be the very array the loop fills.
    values = [getattr(args, f.name) for f in fields(args)]
    return loop.run(*values)


#: A touch tolerance of None (every contact point counts) as the loop takes it.
NO_TOLERANCE = math.inf
