"""PyBullet client handling: one headless client per process, the world built afresh for every episode.

This is the only module that imports pybullet. The world is rebuilt (resetSimulation and a
fresh load) for every evaluation, because PyBullet's saveState/restoreState does not restore
every cache and breaks bit-for-bit determinism.
"""

from __future__ import annotations

import contextlib
import ctypes
import math
import os
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

_LIBC = ctypes.CDLL(None)


@contextlib.contextmanager
def _silenced(fd: int):
    """Discard what C code writes to file descriptor `fd` meanwhile (PyBullet prints with printf,
    past Python's sys.stdout and sys.stderr)."""
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (AttributeError, OSError, ValueError):
            pass
    try:
        saved = os.dup(fd)
    except OSError:  # no such descriptor: nothing to silence
        yield
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, fd)
        yield
        _LIBC.fflush(None)  # in case C's stdio buffered it
    finally:
        os.dup2(saved, fd)
        os.close(saved)
        os.close(devnull)


with _silenced(2):  # its 'pybullet build time' banner on stderr, once per worker
    import pybullet as pb

from bipedga import native  # noqa: E402 - after pybullet, imported quietly above
from bipedga.body import FOOT_LINKS, JOINT_NAMES, foot_drop, start_height  # noqa: E402
from bipedga.errors import BipedgaError  # noqa: E402
from bipedga.spec import Spec  # noqa: E402

CONSTRAINT_SOLVERS = {"si": pb.CONSTRAINT_SOLVER_LCP_SI, "mlcp_pgs": pb.CONSTRAINT_SOLVER_LCP_PGS,
                      "mlcp_dantzig": pb.CONSTRAINT_SOLVER_LCP_DANTZIG}  # physics.constraint_solver
URDF_FILES_KEPT = 64  # bodies whose URDF file a world keeps
# A removed body leaves about 11 KB behind in PyBullet, freed only by resetSimulation: every
# this many builds the world is reset and its plane made anew (measured: 6000 builds add 65 MB
# without, nothing with).
RESET_EVERY = 200


@dataclass(slots=True)
class BodyState:
    """What the sensors and stop checks read after a step."""

    angles: np.ndarray  # (6,)
    velocities: list[float] | None  # (6,), None unless read asked for them
    position: tuple[float, float, float]  # waist centre of mass
    orientation: tuple[float, float, float, float]  # waist quaternion (x, y, z, w)
    contact: tuple[bool, bool]  # left, right foot on the ground


class World:
    """A headless PyBullet client that builds one biped on a plane per episode."""

    def __init__(self, gui: bool = False) -> None:
        self.client = pb.connect(pb.GUI if gui else pb.DIRECT)
        if self.client < 0:
            raise RuntimeError("could not connect to PyBullet")
        self._urdf_dir = tempfile.mkdtemp(prefix="bipedga-urdf-")
        self._urdf_cache: dict[str, str] = {}  # URDF text -> its file, least recently used first
        self._urdf_count = 0
        self.robot = -1
        self.ground = -1
        self._decorated = False
        self._removed = 0  # bodies removed since the last reset
        self._solver = "si"  # the engine's constraint solver: its default, at connect and after every reset
        self._forces = [0.0] * 6  # the torque ceilings last sent, reused while unchanged
        self._native: int | None = None  # C API handle, not looked up yet
        self.touch_tolerance = math.inf  # set from the spec by build()
        # With merged fixed links the foot's centre is not the foot link's centre of mass: it lies
        # this far along the link's z axis from it (set by build(); None for a separate foot link).
        self.foot_offset: float | None = None

    # -- building -----------------------------------------------------------------
    def _urdf_file(self, urdf_text: str) -> str:
        # PyBullet loads URDF from files only, and caches what it read by file name: a name must
        # never be reused for other content, or a later body would silently load an earlier one.
        # Recent bodies keep their file (an elite genome is evaluated again); older files are
        # deleted, because in evolution nearly every genome has a body of its own.
        path = self._urdf_cache.pop(urdf_text, None)
        if path is None:
            if len(self._urdf_cache) >= URDF_FILES_KEPT:
                os.unlink(self._urdf_cache.pop(next(iter(self._urdf_cache))))
            self._urdf_count += 1
            path = os.path.join(self._urdf_dir, f"biped-{self._urdf_count}.urdf")
            Path(path).write_text(urdf_text)
        self._urdf_cache[urdf_text] = path  # most recently used last
        return path

    def build(self, spec: Spec, urdf_text: str, visual_ground: bool = False, slope: float = 0.0) -> None:
        """A fresh world: plane and biped at the start pose, every joint at 0 and at rest.

        A slope (rad, positive uphill along +x) tilts gravity instead of the ground, so the
        ground stays the plane z = 0 and distances stay measured along it.
        """
        c = self.client
        ph = spec.physics
        tol = spec.episode.touch_tolerance
        self.touch_tolerance = math.inf if tol is None else tol
        if self.ground >= 0 and not visual_ground and not self._decorated and self._removed < RESET_EVERY:
            # The last episode's biped is removed and the plane kept: resetSimulation and a new
            # plane cost 1.2 ms, three times the loading of the biped. A removed body leaves no
            # contact manifold or constraint behind, and overlapping pairs are sorted
            # (deterministicOverlappingPairs), so the new biped sees the same world as after a
            # reset; tests check this bit for bit.
            pb.removeBody(self.robot, physicsClientId=c)
            self._removed += 1
        else:
            pb.resetSimulation(physicsClientId=c)
            self._solver = "si"
            plane = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=c)
            visual = -1
            if visual_ground:
                visual = pb.createVisualShape(pb.GEOM_BOX, halfExtents=[500, 500, 0.001], rgbaColor=[0.55, 0.6, 0.55, 1],
                                              visualFramePosition=[0, 0, -0.001], physicsClientId=c)
            self.ground = pb.createMultiBody(0, plane, visual, physicsClientId=c)
            # A decorated world (visual ground, video scenery) is rebuilt from scratch next time.
            self._decorated = visual_ground
            self._removed = 0
        pb.setGravity(-ph.gravity * math.sin(slope), 0, -ph.gravity * math.cos(slope), physicsClientId=c)
        # Every engine setting is set at every build: a kept world would otherwise carry the last episode's.
        pb.setPhysicsEngineParameter(fixedTimeStep=ph.time_step, numSolverIterations=ph.solver_iterations,
                                     deterministicOverlappingPairs=1, enableConeFriction=int(ph.cone_friction),
                                     solverResidualThreshold=ph.solver_residual_threshold, physicsClientId=c)
        if ph.constraint_solver != self._solver:  # a switch prints two lines on stdout
            with _silenced(1):
                pb.setPhysicsEngineParameter(constraintSolverType=CONSTRAINT_SOLVERS[ph.constraint_solver], physicsClientId=c)
            self._solver = ph.constraint_solver
        # Bullet combines spinning friction as s_a * f_b + f_a * s_b; the body's links have lateral
        # friction 1 and spinning friction 0, so a foot's contact gets the ground's value as it is.
        pb.changeDynamics(self.ground, -1, lateralFriction=ph.friction, restitution=ph.restitution,
                          spinningFriction=ph.spinning_friction, physicsClientId=c)

        # Implicit cylinders: true round feet (by default PyBullet turns a URDF cylinder into a
        # polygonal hull, which rolls in bumps and costs more per contact). Visual shapes are
        # only loaded when rendering; they have no effect on the physics.
        flags = pb.URDF_USE_INERTIA_FROM_FILE | pb.URDF_USE_IMPLICIT_CYLINDER
        if not visual_ground:
            flags |= pb.URDF_IGNORE_VISUAL_SHAPES
        if spec.body.self_collision:
            flags |= pb.URDF_USE_SELF_COLLISION | pb.URDF_USE_SELF_COLLISION_EXCLUDE_ALL_PARENTS
        # TinyRenderer would mesh and hull every collision shape as a stand-in visual (visual
        # shapes are ignored), 80 % of loadURDF's time; evaluation worlds never render.
        pb.configureDebugVisualizer(pb.COV_ENABLE_TINY_RENDERER, int(visual_ground), physicsClientId=c)
        self.robot = pb.loadURDF(self._urdf_file(urdf_text), [0, 0, start_height(spec.body)], [0, 0, 0, 1],
                                 flags=flags, physicsClientId=c)
        names, positions, dofs = {}, {}, {}
        for j in range(pb.getNumJoints(self.robot, physicsClientId=c)):
            info = pb.getJointInfo(self.robot, j, physicsClientId=c)
            names[info[1].decode()] = j
            names[info[12].decode()] = j  # child link name -> its index
            positions[j] = info[3]  # position (q) index: where the actual state holds its angle
            dofs[j] = info[4]  # velocity (u) index: what the C API's motor commands address
        self.joints = [names[n] for n in JOINT_NAMES]
        self.positions = [positions[j] for j in self.joints]
        self.dofs = [dofs[j] for j in self.joints]
        self.feet = [names[n] for n in FOOT_LINKS]
        # A merged leg (body.build_urdf(merge=True)) has no lower-leg link; its foot link starts at the knee.
        # Measured from the centre of mass: PyBullet reports a link's frame (getLinkState's 4, 5) in
        # single precision, its centre of mass (0, 1) in double. The link's inertial frame is not rotated.
        self.foot_offset = None
        if "left_lower_leg" not in names:
            com_z = pb.getDynamicsInfo(self.robot, self.feet[0], physicsClientId=c)[3][2]
            self.foot_offset = -foot_drop(spec.body) - com_z
        for link in [-1] + list(range(pb.getNumJoints(self.robot, physicsClientId=c))):
            # Friction combines as a product in Bullet: the body's 1.0 leaves the ground's value.
            pb.changeDynamics(self.robot, link, lateralFriction=1.0, restitution=ph.restitution,
                              linearDamping=ph.linear_damping, angularDamping=ph.angular_damping,
                              jointDamping=0.0, physicsClientId=c)
        # Turn off PyBullet's default velocity motors; bipedga drives every joint itself each step.
        pb.setJointMotorControlArray(self.robot, self.joints, pb.VELOCITY_CONTROL, targetVelocities=[0.0] * 6,
                                     forces=[0.0] * 6, physicsClientId=c)
        # Find the start pose's contacts now, so the first reading has both feet on the ground
        # (the paper: "both haptic sensors are 1"); later steps are unchanged by it.
        pb.performCollisionDetection(physicsClientId=c)

    # -- stepping -----------------------------------------------------------------
    # Episodes step in the compiled loop (bipedga/_loop.c), which sends these same commands through
    # PyBullet's C API; the methods below serve open-loop scripts, benchmarks and the tests' oracle.
    def drive(self, target_velocities: list[float], max_torque: float) -> None:
        """Eq. (1): each joint moves at its commanded velocity unless that needs more than max_torque."""
        if self._forces[0] != max_torque:
            self._forces = [max_torque] * 6
        pb.setJointMotorControlArray(self.robot, self.joints, pb.VELOCITY_CONTROL,
                                     targetVelocities=target_velocities, forces=self._forces,
                                     physicsClientId=self.client)

    def step(self) -> None:
        pb.stepSimulation(physicsClientId=self.client)

    def read(self, velocities: bool = True) -> BodyState:
        """The state after the last step; joint velocities only if asked (evaluation needs none)."""
        c = self.client
        js = pb.getJointStates(self.robot, self.joints, physicsClientId=c)
        pos, orn = pb.getBasePositionAndOrientation(self.robot, physicsClientId=c)
        left = right = False
        fl, fr = self.feet
        tol = self.touch_tolerance
        for cp in pb.getContactPoints(self.robot, self.ground, physicsClientId=c):
            if cp[8] > tol:  # contactDistance: a point of the contact margin, not touching
                continue
            if cp[3] == fl:
                left = True
            elif cp[3] == fr:
                right = True
        return BodyState(np.array([s[0] for s in js]), [s[1] for s in js] if velocities else None, pos, orn, (left, right))

    def native_client(self) -> int:
        """This client's b3PhysicsClientHandle for the compiled step loop, or a BipedgaError naming PyBullet's version.

        The loop (bipedga/_loop.c) drives this very client through the C API that the pybullet
        module exports. pybullet keeps its handles in a static array, sPhysicsClients1, indexed by
        client id; its place is read from the module's own symbol table, and a handle is used only
        if it sees this world's biped with its joints. There is no slower fallback: a PyBullet
        whose library no longer fits must fail every evaluation (and `make test`) at once.
        """
        if self._native is None:
            self._native = native.client_handle(native_loop(), _client_handles(), self.client, self.robot,
                                                pb.getNumJoints(self.robot, physicsClientId=self.client),
                                                f"{PYBULLET_VERSION} ({pb.__file__})")
        return self._native

    def foot_positions(self) -> np.ndarray:
        """(2, 3) world positions of the feet's centres (the foot cylinders' centres).

        A separate foot link's centre of mass is its centre. A merged leg's centre of mass is not:
        there it is moved by the foot's offset d along the link's z axis, p + R(q) (0, 0, d), with
        the operations of _loop.c's read_state in the same order.
        """
        ls = pb.getLinkStates(self.robot, self.feet, physicsClientId=self.client)
        d = self.foot_offset
        if d is None:
            return np.array([s[0] for s in ls])
        out = []
        for s in ls:
            (px, py, pz), (x, y, z, w) = s[0], s[1]
            out.append((px + 2.0 * (x * z + w * y) * d, py + 2.0 * (y * z - w * x) * d, pz + (1.0 - 2.0 * (x * x + y * y)) * d))
        return np.array(out)

    def apply_push(self, force: tuple[float, float, float]) -> None:
        """A force on the waist's centre of mass for the next step only."""
        pos, _ = pb.getBasePositionAndOrientation(self.robot, physicsClientId=self.client)
        pb.applyExternalForce(self.robot, -1, force, pos, pb.WORLD_FRAME, physicsClientId=self.client)

    def render(self, target: tuple[float, float, float], width: int, height: int,
               distance: float = 9.0, yaw: float = 60.0, pitch: float = -20.0) -> np.ndarray:
        """An RGB frame from a camera looking at `target` (TinyRenderer, works headless)."""
        c = self.client
        view = pb.computeViewMatrixFromYawPitchRoll(target, distance, yaw, pitch, 0, 2, physicsClientId=c)
        proj = pb.computeProjectionMatrixFOV(50, width / height, 0.1, 100, physicsClientId=c)
        img = pb.getCameraImage(width, height, view, proj, renderer=pb.ER_TINY_RENDERER, physicsClientId=c)
        return np.reshape(np.asarray(img[2], dtype=np.uint8), (height, width, 4))[:, :, :3]

    def add_video_scenery(self, x_range: tuple[float, float] = (-20.0, 60.0),
                          y_range: tuple[float, float] = (-40.0, 40.0), tile: float = 1.0) -> None:
        """Visual-only decoration for videos: a checkered ground, so a following camera shows motion, and the
        left leg blue, the right orange. Tiles have no collision shape, so the dynamics do not change."""
        c = self.client
        nx, ny = round((x_range[1] - x_range[0]) / tile), round((y_range[1] - y_range[0]) / tile)
        centres = [[x_range[0] + (i + 0.5) * tile, y_range[0] + (j + 0.5) * tile, 0.001]
                   for i in range(nx) for j in range(ny) if (i + j) % 2 == 0]
        # One batch of bodies sharing one shape: TinyRenderer draws small tiles fast, huge boxes slowly.
        self._decorated = True
        shape = pb.createVisualShape(pb.GEOM_BOX, halfExtents=[tile / 2, tile / 2, 0.001], rgbaColor=[0.45, 0.5, 0.45, 1],
                                     physicsClientId=c)
        pb.createMultiBody(0, -1, shape, batchPositions=centres, physicsClientId=c)
        colours = {"left": [0.2, 0.4, 0.85, 1], "right": [0.9, 0.5, 0.15, 1]}
        for j in range(pb.getNumJoints(self.robot, physicsClientId=c)):
            side = pb.getJointInfo(self.robot, j, physicsClientId=c)[12].decode().split("_")[0]
            if side in colours:
                pb.changeVisualShape(self.robot, j, rgbaColor=colours[side], physicsClientId=c)

    def aim_gui_camera(self, target: tuple[float, float, float], distance: float = 9.0,
                       yaw: float = 60.0, pitch: float = -20.0) -> None:
        """Point the GUI window's camera at `target` (`render` has its own camera)."""
        pb.resetDebugVisualizerCamera(distance, yaw, pitch, target, physicsClientId=self.client)

    def close(self) -> None:
        if self.client >= 0:
            pb.disconnect(physicsClientId=self.client)
            self.client = -1


def _pybullet_version() -> str:
    try:
        from importlib.metadata import version

        return version("pybullet")
    except Exception:  # a source build without metadata: its C API's date stamp at least
        return f"(API {pb.getAPIVersion()})"


#: PyBullet's installed version, for the messages that name it.
PYBULLET_VERSION = _pybullet_version()
#: The compiled step loop (bipedga/_loop.c) that runs every episode, or None with LOOP_MISSING saying why.
LOOP, LOOP_MISSING = native.load_loop(pb.__file__, PYBULLET_VERSION)
#: pybullet.applyExternalForce's frame for a push given in world coordinates (World.apply_push).
WORLD_FRAME = pb.WORLD_FRAME


def native_loop():
    """The compiled step loop, or a one-line BipedgaError naming the fix."""
    if LOOP is None:
        raise BipedgaError(LOOP_MISSING)
    return LOOP


def _client_handles() -> tuple[int, int] | None:
    """Where this process's pybullet keeps its client handles (native.client_handles), or None."""
    return native.client_handles(pb.__file__)


_WORLD: World | None = None


def process_world() -> World:
    """This process's world, connected on first use and reused for every later episode."""
    global _WORLD
    if _WORLD is None:
        _WORLD = World()
    return _WORLD
