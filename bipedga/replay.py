"""Re-simulating a stored champion: the bit-for-bit fitness check, longer re-runs, trajectory files, video and the GUI."""

from __future__ import annotations

import math
import os
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from bipedga import store
from bipedga.analysis import GaitAnalysis, analyse
from bipedga.body import start_height
from bipedga.episode import STOP_REASONS, EpisodeResult, evaluate
from bipedga.errors import BipedgaError
from bipedga.sim import World
from bipedga.spec import Spec, dump_spec, spec_from_text

VIDEO_SUFFIXES = (".mp4", ".gif")
CAMERA_LAG = 0.5  # s; the camera follows the waist through this low-pass, so the sideways rocking does not shake it


#: Largest video width or height, pixels (8K); a frame is width x height x 3 bytes in memory.
MAX_VIDEO_SIDE = 8192


@dataclass(frozen=True)
class VideoOptions:
    """How a replay is filmed: `speed` 1 is real time; frames are taken every round(speed / (fps * dt)) steps."""

    path: Path
    fps: float = 30.0
    speed: float = 1.0
    width: int = 640
    height: int = 480


@dataclass
class Replay:
    """A champion re-run: its file, the spec it ran under (episode.steps = the re-run's length), result and gait."""

    champion: store.Champion
    spec: Spec
    result: EpisodeResult
    analysis: GaitAnalysis
    checked_steps: int  # the stored evaluation length over which the stored fitness was reproduced exactly
    video: Path | None = None
    frames: int = 0


def load_champion(path: Path) -> tuple[store.Champion, Spec]:
    """A champion file and the spec embedded in it."""
    champ = store.read_champion(Path(path))
    return champ, spec_from_text(champ.spec_text, source=f"{path} (embedded spec)")


def check_reproduces(champ: store.Champion, spec: Spec) -> EpisodeResult:
    """Re-run the stored evaluation; BipedgaError unless fitness, steps, stop reason and stored trajectory match exactly."""
    result = evaluate(spec, champ.genome, record=True)
    where = f"{champ.path}: replay of {spec.episode.steps} steps"
    if result.fitness != champ.fitness:
        raise BipedgaError(f"{where} gave fitness {result.fitness!r}, the file stores {champ.fitness!r} "
                           "(not bit-for-bit: the simulator, bipedga or the platform differs from the one that evolved it)")
    if (result.steps, result.stop_reason) != (champ.steps, champ.stop_reason):
        raise BipedgaError(f"{where} stopped after {result.steps} steps ({result.stop_name}), the file stores "
                           f"{champ.steps} steps ({STOP_REASONS[champ.stop_reason]})")
    for name, stored in (champ.trajectory or {}).items():
        if name in result.trajectory and not np.array_equal(result.trajectory[name], stored, equal_nan=True):
            raise BipedgaError(f"{where} reproduces the fitness but not the stored trajectory '{name}'")
    return result


def _camera_height(spec: Spec) -> float:
    # Fixed at half the standing height: following the waist's bobbing would shake the picture.
    return start_height(spec.body) / 2


class _Filmer:
    """An on_step callback that streams frames from a camera following the waist into an mp4 or gif."""

    def __init__(self, spec: Spec, video: VideoOptions) -> None:
        import imageio_ffmpeg

        self.every = max(1, round(video.speed / (video.fps * spec.physics.time_step)))
        self.dt = spec.physics.time_step
        self.options = video
        self.height_target = _camera_height(spec)
        self.target: np.ndarray | None = None
        self.frames = 0
        fps = video.speed / (self.every * self.dt)  # exactly `speed` times real time
        if video.path.suffix.lower() == ".gif":
            # A palette per frame, computed as frames stream in (a whole-clip palette would buffer every frame).
            kw = {"codec": "gif", "pix_fmt_out": "pal8",
                  "output_params": ["-filter_complex", "split[a][b];[a]palettegen=stats_mode=single[p];[b][p]paletteuse=new=1"]}
        else:
            kw = {"codec": "libx264", "pix_fmt_out": "yuv420p", "quality": None, "output_params": ["-crf", "23"]}
        try:
            self.writer = imageio_ffmpeg.write_frames(str(video.path), (video.width, video.height), fps=fps,
                                                      macro_block_size=1, ffmpeg_log_level="error", **kw)
            self.writer.send(None)
        except (OSError, RuntimeError) as exc:
            raise BipedgaError(f"{video.path}: cannot start the video writer: {exc}") from None

    def __call__(self, world: World, t: int, state) -> None:
        if t == 0:
            world.add_video_scenery()
        if t % self.every:
            return
        here = np.array(state.position[:2], dtype=float)
        if self.target is None:
            self.target = here
        else:
            self.target += (1.0 - math.exp(-self.every * self.dt / CAMERA_LAG)) * (here - self.target)
        frame = world.render((float(self.target[0]), float(self.target[1]), self.height_target),
                             self.options.width, self.options.height)
        self.writer.send(_caption(frame, f"t = {(t + 1) * self.dt:6.2f} s   x = {state.position[0]:6.2f} ul"))
        self.frames += 1

    def close(self) -> None:
        try:
            self.writer.close()
        except (OSError, RuntimeError) as exc:
            raise BipedgaError(f"{self.options.path}: video writer failed: {exc}") from None


def _caption(frame: np.ndarray, text: str) -> np.ndarray:
    """The frame with a line of text in its top-left corner."""
    from PIL import Image, ImageDraw, ImageFont

    img = Image.fromarray(np.ascontiguousarray(frame))
    size = max(10, frame.shape[0] // 28)
    try:
        font = ImageFont.load_default(size=size)
    except TypeError:  # Pillow < 10.1 has one fixed-size bitmap font
        font = ImageFont.load_default()
    ImageDraw.Draw(img).text((size // 2, size // 3), text, fill=(20, 20, 20), font=font)
    return np.asarray(img)


class _GuiPacer:
    """An on_step callback for the GUI: the camera follows the waist and the run is slowed to real time."""

    def __init__(self, spec: Spec, speed: float) -> None:
        self.dt = spec.physics.time_step / speed
        self.height = _camera_height(spec)
        self.t0 = time.perf_counter()

    def __call__(self, world: World, t: int, state) -> None:
        if t % 4 == 0:
            world.aim_gui_camera((state.position[0], state.position[1], self.height))
        wait = self.t0 + (t + 1) * self.dt - time.perf_counter()
        if wait > 0:
            time.sleep(wait)


def gui_world() -> World:
    """A PyBullet GUI window, or a one-line BipedgaError when there is no display to open it on."""
    if sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
        raise BipedgaError("--gui needs a display, but DISPLAY is not set (no X server here); "
                           "use --video FILE.mp4 to render headless instead")
    try:
        return World(gui=True)
    except RuntimeError as exc:
        raise BipedgaError(f"cannot open the PyBullet GUI on DISPLAY={os.environ.get('DISPLAY', '')}: {exc}") from None


def _check_video(video: VideoOptions) -> None:
    if video.path.suffix.lower() not in VIDEO_SUFFIXES:
        raise BipedgaError(f"{video.path}: a video file must end in .mp4 or .gif")
    if not (16 <= video.width <= MAX_VIDEO_SIDE and 16 <= video.height <= MAX_VIDEO_SIDE) or video.width % 2 or video.height % 2:
        raise BipedgaError(f"video size {video.width}x{video.height}: width and height must be even, "
                           f"at least 16 and at most {MAX_VIDEO_SIDE}")
    if not (video.fps > 0 and video.speed > 0):
        raise BipedgaError("video fps and speed must be positive")
    if not video.path.parent.is_dir():
        raise BipedgaError(f"{video.path}: directory {video.path.parent} does not exist")


def replay(path: Path, steps: int | None = None, video: VideoOptions | None = None, gui: bool = False) -> Replay:
    """Check the champion at `path` reproduces its stored fitness, then re-run it for `steps` (default: as stored)."""
    champ, spec = load_champion(path)
    n = spec.episode.steps if steps is None else steps
    if n < 1:
        raise BipedgaError(f"steps must be at least 1, got {n}")
    if video is not None:
        _check_video(video)
    run_spec = spec.with_overrides(episode={"steps": n}) if n != spec.episode.steps else spec
    world = gui_world() if gui else None  # before the check, so a missing display fails at once
    try:
        checked = check_reproduces(champ, spec)
        if video is None and world is None and n == spec.episode.steps:
            result, frames = checked, 0
        else:
            result, frames = _watch(run_spec, champ.genome, video, world)
    finally:
        if world is not None:
            world.close()
    return Replay(champ, run_spec, result, analyse(result.trajectory, result.stop_name), spec.episode.steps,
                  video.path if video else None, frames)


def _watch(spec: Spec, genome: np.ndarray, video: VideoOptions | None, gui: World | None) -> tuple[EpisodeResult, int]:
    """One recorded run, filmed and/or shown in the GUI; returns the result and the number of video frames."""
    filmer = _Filmer(spec, video) if video is not None else None
    callbacks = [cb for cb in (filmer, _GuiPacer(spec, video.speed if video else 1.0) if gui else None) if cb is not None]

    def on_step(world: World, t: int, state) -> None:
        for cb in callbacks:
            cb(world, t, state)

    try:
        result = evaluate(spec, genome, record=True, world=gui, on_step=on_step)
    finally:
        if filmer is not None:
            filmer.close()
    return result, filmer.frames if filmer else 0


def write_trajectory(rep: Replay, out: Path) -> None:
    """The re-run as a champion file whose embedded spec has the re-run's length, so replaying it checks itself."""
    champ = replace(rep.champion, spec_text=dump_spec(rep.spec), fitness=rep.result.fitness, steps=rep.result.steps,
                    stop_reason=rep.result.stop_reason, trajectory=rep.result.trajectory, path=Path(out))
    store.write_champion(Path(out), champ)


def fmt(value: float, spec: str = ".3f", unit: str = "") -> str:
    """A number for people: 'n/a' when it is undefined (NaN), else formatted, with its unit."""
    if value is None or not math.isfinite(value):
        return "n/a"
    return f"{value:{spec}}" + (f" {unit}" if unit else "")


def summary(rep: Replay) -> list[tuple[str, str]]:
    """(label, value) lines describing a replay, for the CLI."""
    g, r = rep.analysis, rep.result
    left, right = g.touchdowns
    rows = [
        ("check", f"reproduces the stored fitness {rep.champion.fitness:.6f} ul exactly over {rep.checked_steps} steps"),
        ("distance", f"{r.fitness:.3f} ul forward in {r.steps} of {rep.spec.episode.steps} steps ({g.duration:.1f} s)"),
        ("stopped", "completed (no early stop)" if r.stop_name == "completed" else f"early: {r.stop_name} at step {r.steps}"),
        ("footsteps", (f"{left} left, {right} right touch-downs; step period {fmt(g.step_period, '.3f', 's')}, "
                       f"step length {fmt(g.step_length, '.3f', 'ul')}, "
                       f"duty factor L/R {fmt(g.duty_factor[0], '.2f')}/{fmt(g.duty_factor[1], '.2f')}")),
        ("heading", f"final yaw {g.final_yaw:+.3f} rad, max |yaw| {g.max_abs_yaw:.3f} rad, lateral drift {g.lateral_drift:+.3f} ul"),
        ("hip phase", f"{fmt(g.phase_difference, '.3f', 'rad')} left/right (pi = anti-phase)"
                      + (f" at {g.frequency:.2f} Hz" if math.isfinite(g.phase_difference) else "")
                      + f"; orbit spread {fmt(g.hip_orbit_spread)}"),
        ("stable walker", "yes" if g.stable else "no: " + "; ".join(g.unstable_because)),
    ]
    if rep.video is not None:
        rows.append(("video", f"{rep.video} ({rep.frames} frames)"))
    return rows
