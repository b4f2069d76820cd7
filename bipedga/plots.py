"""The paper's figures (Figs 4-17) for a run directory, drawn with matplotlib's Agg backend (no display)."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Patch, Rectangle
from matplotlib.ticker import MaxNLocator

from bipedga import controller as ctl
from bipedga.analysis import STEADY_FRACTION, debounce
from bipedga.body import JOINT_NAMES, SIDES, morphology_from_genes
from bipedga.errors import BipedgaError
from bipedga.replay import fmt
from bipedga.rundir import ReplicateRun, best_replicate, load_run
from bipedga.spec import BodySpec

FORMATS = ("png", "svg", "pdf")
#: Figure file stems, in the paper's order, with the paper's figure numbers (decoupled, global sensing).
FIGURES: dict[str, str] = {
    "fitness": "Figs 4, 11", "trajectories": "Figs 5, 12", "body": "Figs 6, 13", "footprints": "Figs 7, 14",
    "footsteps": "Figs 8, 15", "phase": "Figs 9, 16", "motor": "Figs 10, 17",
}
SIDE_COLOURS = {"left": "tab:blue", "right": "tab:orange"}  # as in the videos
PHASE_MIN_SPAN = (0.02, 0.2)  # rad, rad/s: the least extent of a phase plot's axes
WINDOW = 5.0  # s of steady state shown in the time plots (gait diagram, motor outputs)
DPI = 150


def _figure(width: float, height: float) -> Figure:
    fig = Figure(figsize=(width, height), layout="constrained")
    return fig


def _window(traj: dict[str, np.ndarray]) -> slice:
    """The last WINDOW seconds (or the steady state, if shorter) of a trajectory."""
    time = traj["time"]
    n = len(time)
    start = max(int(n * (1 - STEADY_FRACTION)) if n > 1 else 0, int(np.searchsorted(time, time[-1] - WINDOW)))
    return slice(min(start, n - 1), n)


def _replicate_colour(i: int, n: int):
    from matplotlib import colormaps

    # Ten distinct colours are enough for the paper's six replicates; beyond that, a continuous map.
    return colormaps["tab10"](i) if n <= 10 else colormaps["viridis"](i / (n - 1))


# -- figures ----------------------------------------------------------------------------------
def fitness_figure(runs: list[ReplicateRun], title: str) -> Figure:
    """Best fitness in each generation, one line per replicate, and their mean with its spread (Figs 4, 11)."""
    fig = _figure(7.5, 4.5)
    ax = fig.add_subplot()
    curves = [r.evolution.champion_fitness for r in runs]
    for i, (r, y) in enumerate(zip(runs, curves)):
        ax.plot(np.arange(len(y)), y, lw=1.2, color=_replicate_colour(i, len(runs)), label=f"replicate {r.replicate}")
    g = min(len(y) for y in curves)
    if len(runs) > 1 and g > 0:
        stack = np.array([y[:g] for y in curves])
        mean, sd = stack.mean(axis=0), stack.std(axis=0)
        x = np.arange(g)
        ax.fill_between(x, mean - sd, mean + sd, color="0.5", alpha=0.25, lw=0, label="mean \u00b1 1 s.d.")
        ax.plot(x, mean, color="black", lw=2.2, label=f"mean of {len(runs)}")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("generation")
    ax.set_ylabel("best fitness: forward distance (ul)")
    ax.set_title(f"{title}: best fitness in each generation ({FIGURES['fitness']})")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=2 if len(runs) > 6 else 1, loc="best")
    return fig


def trajectories_figure(runs: list[ReplicateRun], title: str) -> Figure:
    """Top view of each replicate's champion's waist path (Figs 5, 12)."""
    fig = _figure(7.5, 5.0)
    ax = fig.add_subplot()
    for i, r in enumerate(runs):
        p = r.trajectory["waist_position"]
        colour = _replicate_colour(i, len(runs))
        ax.plot(p[:, 0], p[:, 1], color=colour, lw=1.5,
                label=f"replicate {r.replicate}: {r.distance:.2f} ul, {r.steps} steps, {r.stop_reason}")
        ax.plot(p[-1, 0], p[-1, 1], "o" if r.stop_reason == "completed" else "X", color=colour, ms=7, mec="black", mew=0.5)
    ax.plot(0, 0, "k+", ms=10, mew=1.5, label="start")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x: forward, along the start heading (ul)")
    ax.set_ylabel("y: sideways, left positive (ul)")
    ax.set_title(f"{title}: champions' waist paths seen from above ({FIGURES['trajectories']})\n"
                 "o completed, X stopped early", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    return fig


def _draw_body(ax, body: BodySpec, radii: dict[str, float], view: str) -> None:
    """One view of the start pose to scale: 'front' seen from ahead (y across, the left leg on the right),
    'side' seen from the biped's right (x, forward, to the right; the right leg in front)."""
    seg, hip_z = body.segment_length, body.knee_height + body.segment_length
    knee_z, foot_z = body.knee_height, body.foot_radius
    half = body.hip_separation / 2
    sides = [("right", -half), ("left", half)] if view == "front" else [("left", 0.0), ("right", 0.0)]
    for side, u in sides:
        c = SIDE_COLOURS[side]
        alpha = 1.0 if view == "front" or side == "right" else 0.45  # side view: the left leg is behind
        for part, top in (("upper_leg", hip_z), ("lower_leg", knee_z)):
            r = radii[part]
            ax.add_patch(Rectangle((u - r, top - seg), 2 * r, seg, color=c, alpha=alpha, lw=0))
        for z in (hip_z, knee_z):
            ax.add_patch(Circle((u, z), body.socket_radius, fc="0.75", ec="0.3", lw=0.8, alpha=alpha))
        if view == "front":  # the foot's axis points along x: a disc seen end on
            ax.add_patch(Circle((u, foot_z), body.foot_radius, fc=c, ec="0.2", lw=0.8, alpha=0.6))
        else:
            ax.add_patch(Rectangle((u - body.foot_length / 2, 0), body.foot_length, 2 * body.foot_radius,
                                   fc=c, ec="0.2", lw=0.8, alpha=0.6 * alpha))
    rw = radii["waist"]
    if view == "front":
        ax.add_patch(Rectangle((-half, hip_z - rw), body.hip_separation, 2 * rw, color="0.35", lw=0))
    else:
        ax.add_patch(Circle((0, hip_z), rw, color="0.35", lw=0, zorder=5))
    ax.axhline(0, color="saddlebrown", lw=2)
    ax.set_aspect("equal")
    ax.set_xlim(-half - 1.0, half + 1.0)  # the same scale in both views
    ax.set_ylim(-0.2, hip_z + 1.0)  # room above the waist for the legend
    ax.set_xlabel("y: sideways, left positive (ul)" if view == "front" else "x: forward (ul)")
    ax.set_ylabel("z: height (ul)")
    ax.set_title("front view" if view == "front" else "side view from the right (right leg in front)", fontsize=10)
    ax.grid(alpha=0.2)


def body_figure(r: ReplicateRun, title: str) -> Figure:
    """The best champion's body in its start pose, front and side view to scale, with its evolved widths (Figs 6, 13)."""
    arch = ctl.architecture(r.spec.controller)
    genes = r.champion.genome[arch.n_weights: arch.n_weights + ctl.N_MORPHOLOGY]
    morph = morphology_from_genes(genes, r.spec.body)
    radii = {part: morph.radius(part) for part in ("lower_leg", "upper_leg", "waist")}
    fig = _figure(9.0, 6.4)
    front, side = fig.subplots(1, 2)
    _draw_body(front, r.spec.body, radii, "front")
    _draw_body(side, r.spec.body, radii, "side")
    front.legend(handles=[Patch(color=SIDE_COLOURS["left"], label="left leg"), Patch(color=SIDE_COLOURS["right"], label="right leg"),
                          Patch(color="0.35", label="waist"), Patch(fc="0.75", ec="0.3", label="hip, knee sockets")],
                 fontsize=8, loc="upper center", ncol=2, bbox_to_anchor=(0.5, 1.0))
    lines = [f"{part.replace('_', ' ')}: radius {morph.radius(part):.3f} ul, mass {morph.mass(part):.3f} um"
             for part in ("lower_leg", "upper_leg", "waist")]
    fig.suptitle(f"{title}: best body, replicate {r.replicate}, fitness {r.champion.fitness:.2f} ul "
                 f"({FIGURES['body']})\n" + "; ".join(lines[:2]) + "\n" + lines[2], fontsize=10)
    return fig


def footprints_figure(r: ReplicateRun, title: str) -> Figure:
    """Where each foot touched down, one marker per footprint, over the waist's path (Figs 7, 14)."""
    g = r.analysis
    fig = _figure(8.0, 5.0)
    ax = fig.add_subplot()
    p = r.trajectory["waist_position"]
    ax.plot(p[:, 0] - p[0, 0], p[:, 1] - p[0, 1], color="0.6", lw=1, label="waist path", zorder=1)
    for side, marker in zip(SIDES, ("^", "v")):
        steps = [f for f in g.footsteps if f.foot == side]
        if steps:
            ax.scatter([f.x for f in steps], [f.y for f in steps], marker=marker, s=28, color=SIDE_COLOURS[side],
                       edgecolors="black", linewidths=0.3, zorder=2, label=f"{side} foot ({len(steps)} footprint{'s' if len(steps) != 1 else ''})")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x: forward (ul)")
    ax.set_ylabel("y: sideways, left positive (ul)")
    ax.set_title(f"{title}: foot placement of the best champion, {r.steps} steps ({FIGURES['footprints']})", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    return fig


def footsteps_figure(r: ReplicateRun, title: str) -> Figure:
    """Gait diagram (bars while a foot is down) over the steady state, and every stance's duration (Figs 8, 15)."""
    traj, g = r.trajectory, r.analysis
    time = traj["time"]
    fig = _figure(8.0, 5.6)
    top, bottom = fig.subplots(2, 1)
    w = _window(traj)
    dt = float(np.median(np.diff(time))) if len(time) > 1 else float(time[0])
    for k, side in enumerate(SIDES):
        down = debounce(traj["foot_contact"][w, k])
        edges = np.diff(np.r_[0, down.astype(np.int8), 0])
        starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
        t0 = time[w][0] - dt
        bars = [(t0 + s * dt, (e - s) * dt) for s, e in zip(starts, ends)]
        top.broken_barh(bars, (1 - k - 0.3, 0.6), color=SIDE_COLOURS[side])
    top.set_yticks([1, 0], [f"left (duty {g.duty_factor[0]:.2f})", f"right (duty {g.duty_factor[1]:.2f})"])
    top.set_ylim(-0.6, 1.6)
    top.set_xlim(time[w][0] - dt, time[w][-1])
    top.set_xlabel("time (s)")
    top.set_title(f"contact with the ground, last {time[w][-1] - time[w][0] + dt:.1f} s", fontsize=10)
    top.grid(axis="x", alpha=0.3)
    for side, marker in zip(SIDES, ("^", "v")):
        steps = [f for f in g.footsteps if f.foot == side and not math.isnan(f.duration)]
        top_label = f"{side}: median {np.median([f.duration for f in steps]):.3f} s" if steps else f"{side}: none"
        bottom.plot([f.touchdown_time for f in steps], [f.duration for f in steps], marker, ls="-", lw=0.6, ms=4,
                    color=SIDE_COLOURS[side], label=top_label)
    bottom.ticklabel_format(axis="y", useOffset=False)
    durations = [f.duration for f in g.footsteps if not math.isnan(f.duration)]
    bottom.set_ylim(0, 1.2 * max(durations) if durations else 1.0)  # room above the longest stance
    bottom.set_xlabel("touch-down time (s)")
    bottom.set_ylabel("stance duration (s)")
    bottom.set_xlim(0, time[-1])
    bottom.set_title("duration of each footstep", fontsize=10)
    bottom.grid(alpha=0.3)
    bottom.legend(fontsize=8, loc="best")
    fig.suptitle(f"{title}: footsteps of the best champion ({FIGURES['footsteps']}); "
                 f"step period {fmt(g.step_period, '.3f', 's')}", fontsize=10)
    return fig


def _at_least(ax, x: np.ndarray, y: np.ndarray, span: tuple[float, float]) -> None:
    """Axis limits spanning at least `span`, plain tick labels: a joint that barely moves reads as still, not as noise."""
    for values, minimum, setter, axis, bins in ((x, span[0], ax.set_xlim, ax.xaxis, 4), (y, span[1], ax.set_ylim, ax.yaxis, 5)):
        lo, hi = float(np.min(values)), float(np.max(values))
        if hi - lo < minimum:
            mid = (lo + hi) / 2
            setter(mid - minimum / 2, mid + minimum / 2)
        axis.set_major_locator(MaxNLocator(bins))
    ax.ticklabel_format(useOffset=False, style="plain")


def phase_figure(r: ReplicateRun, title: str) -> Figure:
    """Steady-state phase plots, joint angle against angular velocity, for every joint (Figs 9, 16)."""
    traj, g = r.trajectory, r.analysis
    n = len(traj["time"])
    s = slice(min(n - 1, int(n * (1 - STEADY_FRACTION))), n)
    fig = _figure(10.0, 6.2)
    axes = fig.subplots(2, 3)
    for j, name in enumerate(JOINT_NAMES):
        ax = axes[j // 3, j % 3]
        side = name.split("_")[0]
        theta, omega = traj["joint_angle"][s, j], traj["joint_velocity"][s, j]
        ax.plot(theta, omega, lw=0.6, color=SIDE_COLOURS[side])
        ax.plot(theta[-1:], omega[-1:], "o", ms=4, color=SIDE_COLOURS[side], mec="black", mew=0.4)  # the final state
        _at_least(ax, theta, omega, PHASE_MIN_SPAN)
        ax.set_title(f"{name.replace('_', ' ')}: orbit spread {fmt(g.limit_cycles[name].orbit_spread, '.2f')}", fontsize=9)
        ax.set_xlabel("\u03b8 (rad)")
        ax.set_ylabel("d\u03b8/dt (rad/s)")
        ax.grid(alpha=0.3)
    fig.suptitle(f"{title}: steady-state phase plots of the best champion (dot: final state), t = {traj['time'][s][0]:.1f}-"
                 f"{traj['time'][-1]:.1f} s ({FIGURES['phase']}); hip pitch phase difference "
                 f"{fmt(g.phase_difference, '.3f', 'rad')}", fontsize=10)
    return fig


def motor_figure(r: ReplicateRun, title: str) -> Figure:
    """Motor neuron outputs of the right leg's hip pitch, hip roll and knee over the steady state (Figs 10, 17)."""
    traj = r.trajectory
    w = _window(traj)
    fig = _figure(8.0, 6.0)
    axes = fig.subplots(3, 1, sharex=True)
    for ax, name in zip(axes, ("right_hip_pitch", "right_hip_roll", "right_knee")):
        j = JOINT_NAMES.index(name)
        ax.plot(traj["time"][w], traj["motor_output"][w, j], color=SIDE_COLOURS["right"], lw=1.2)
        ax.set_ylim(-1.1, 1.1)
        ax.set_ylabel("output (-1 to 1)")
        ax.set_title(name.replace("_", " "), fontsize=9)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(f"{title}: motor neuron activations of the best champion's right leg ({FIGURES['motor']})", fontsize=10)
    return fig


_RUN_FIGURES: dict[str, Callable[[list[ReplicateRun], str], Figure]] = {
    "fitness": fitness_figure, "trajectories": trajectories_figure,
}
_BEST_FIGURES: dict[str, Callable[[ReplicateRun, str], Figure]] = {
    "body": body_figure, "footprints": footprints_figure, "footsteps": footsteps_figure,
    "phase": phase_figure, "motor": motor_figure,
}


def plot_run(run_dir: Path, out_dir: Path | None = None, fmt: str = "png", steps: int | None = None,
             progress: Callable[[Path], None] | None = None) -> list[Path]:
    """Write every figure for the run in `run_dir` into `out_dir` (default RUN_DIR/figures); returns the files.

    With `steps`, the champions are replayed (and checked) for that many steps first, as the paper did for 5000.
    A directory of champion files alone (results/ keeps finished runs so) gets every figure but the
    fitness curves, which need the evolution files.
    """
    if fmt not in FORMATS:
        raise BipedgaError(f"--format must be one of {', '.join(FORMATS)}, got {fmt!r}")
    run_dir = Path(run_dir)
    runs = load_run(run_dir, steps=steps, progress=progress, champions_only=True)
    out_dir = Path(out_dir) if out_dir is not None else run_dir / "figures"
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise BipedgaError(f"{out_dir}: cannot create the figure directory: {exc.strerror or exc}") from None
    best = best_replicate(runs)
    title = f"{best.spec.name} ({best.spec.controller.value})"
    evolved = all(r.evolution is not None for r in runs)
    figures = [(name, fn(runs, title)) for name, fn in _RUN_FIGURES.items() if evolved or name != "fitness"]
    figures += [(name, fn(best, title)) for name, fn in _BEST_FIGURES.items()]
    written = []
    for name, fig in figures:
        path = out_dir / f"{name}.{fmt}"
        try:
            fig.savefig(path, dpi=DPI, bbox_inches="tight")  # equal-aspect panels can defeat the layout engine
        except OSError as exc:
            raise BipedgaError(f"{path}: cannot write the figure: {exc.strerror or exc}") from None
        written.append(path)
    return written


# -- beyond the paper: conditions compared, robustness ------------------------------------------
def save_figure(fig: Figure, path: Path) -> Path:
    try:
        fig.savefig(path, dpi=DPI, bbox_inches="tight")
    except OSError as exc:
        raise BipedgaError(f"{path}: cannot write the figure: {exc.strerror or exc}") from None
    return path


def compare_figure(conditions, metrics: dict[str, tuple[str, object]]) -> Figure:
    """One panel per metric: a box per condition with every replicate's champion as a point."""
    fig = _figure(3.2 * len(metrics), 4.0)
    axes = fig.subplots(1, len(metrics), squeeze=False)[0]
    rng = np.random.default_rng(0)  # jitter only: the points' x offsets carry no information
    for ax, (metric, (label, _)) in zip(axes, metrics.items()):
        data = [c.values[metric][np.isfinite(c.values[metric])] for c in conditions]
        ax.boxplot([d if len(d) else [np.nan] for d in data], widths=0.5, showfliers=False)
        for i, d in enumerate(data):
            ax.scatter(i + 1 + rng.uniform(-0.12, 0.12, len(d)), d, s=18, zorder=3,
                       color=_replicate_colour(i, max(len(data), 2)), edgecolor="k", linewidth=0.4)
        ax.set_xticks(range(1, len(conditions) + 1), [c.name for c in conditions], rotation=30, ha="right")
        ax.set_title(label, fontsize=9)
        ax.grid(axis="y", alpha=0.3)
    walkers = any(c.walkers_only for c in conditions)
    fig.suptitle("stable walkers among the replicates' champions, by condition" if walkers
                 else "champions of each replicate, by condition")
    return fig


def robustness_figure(rows, title: str, units: dict[str, str]) -> Figure:
    """Fractions surviving and still walking against disturbance level, one panel per test."""
    tests = list(dict.fromkeys(r.test for r in rows))
    fig = _figure(3.3 * len(tests), 3.6)
    axes = fig.subplots(1, len(tests), squeeze=False)[0]
    for ax, test in zip(axes, tests):
        rs = [r for r in rows if r.test == test]
        ax.plot([r.level for r in rs], [r.fraction for r in rs], "o-", color="tab:blue", label="survived")
        ax.plot([r.level for r in rs], [r.walking / r.trials for r in rs], "s--", color="tab:green", label="still walking")
        for r in rs:
            ax.annotate(f"{r.survived}/{r.trials}", (r.level, r.fraction), textcoords="offset points",
                        xytext=(0, 6), ha="center", fontsize=7)
        ax.set_ylim(-0.05, 1.15)
        ax.set_xlabel(units.get(test, "level"))
        ax.set_title(test.replace("_", " "))
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("fraction of trials")
    axes[0].legend(fontsize=7, loc="lower left")
    fig.suptitle(title)
    return fig


#: One colour per outcome class (analysis.OUTCOMES), the walkers green and the failures warm.
OUTCOME_COLOURS = {"walker": "tab:green", "stepper": "yellowgreen", "faller": "tab:red", "stander": "tab:gray",
                   "twister": "tab:purple", "airborne": "tab:orange", "unstable": "black"}


def sweep_figure(fields: list[str], labels: list[list[str]], counts: list[dict[str, int]], title: str) -> Figure:
    """The outcome classes per sweep point: a heat map of the walker fraction for a 2-D grid (each cell
    also listing its classes), else stacked bars of the classes per point.

    `labels[i]` are point i's values as text, in the order of `fields`; `counts[i]` its replicates per class.
    """
    if len(fields) == 2 and len({lab[0] for lab in labels}) > 1 and len({lab[1] for lab in labels}) > 1:
        rows = list(dict.fromkeys(lab[0] for lab in labels))
        cols = list(dict.fromkeys(lab[1] for lab in labels))
        frac = np.full((len(rows), len(cols)), np.nan)
        fig = _figure(1.6 * len(cols) + 3.0, 1.0 * len(rows) + 2.0)
        ax = fig.subplots()
        for lab, c in zip(labels, counts):
            i, j = rows.index(lab[0]), cols.index(lab[1])
            n = sum(c.values())
            frac[i, j] = c.get("walker", 0) / n if n else np.nan
            text = "\n".join(f"{v} {k}" for k, v in c.items() if v)
            ax.text(j, i, text, ha="center", va="center", fontsize=7,
                    color="black" if np.isfinite(frac[i, j]) and frac[i, j] > 0.5 else "white")
        image = ax.imshow(frac, vmin=0, vmax=1, cmap="viridis", aspect="auto")
        ax.set_xticks(range(len(cols)), cols)
        ax.set_yticks(range(len(rows)), rows)
        ax.set_xlabel(fields[1])
        ax.set_ylabel(fields[0])
        fig.colorbar(image, ax=ax, label="walker fraction")
    else:
        longest = max((len(line) for lab in labels for line in lab), default=1)
        slot = max(0.9, 0.075 * longest)  # inches per bar: wide enough for its label at fontsize 8
        fig = _figure(max(4.0, slot * len(labels) + 2.5), 4.0)
        ax = fig.subplots()
        x = np.arange(len(labels))
        bottom = np.zeros(len(labels))
        for name, colour in OUTCOME_COLOURS.items():
            heights = np.array([c.get(name, 0) for c in counts], dtype=float)
            ax.bar(x, heights, bottom=bottom, color=colour, label=name, edgecolor="white", linewidth=0.5)
            bottom += heights
        ax.set_xticks(x, ["\n".join(lab) for lab in labels], rotation=0 if len(labels) <= 6 else 45,
                      ha="center" if len(labels) <= 6 else "right", fontsize=8)
        ax.set_xlabel(", ".join(fields))
        ax.set_ylabel("replicates")
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_ylim(0, max(1.0, float(bottom.max())) * 1.05)
        ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8, title="re-run outcome")
    ax.set_title(title, fontsize=10)
    return fig
