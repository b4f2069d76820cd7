"""The confirmatory study's two figures, from its committed champions and classes.csv files.

    .venv/bin/python -m studies.confirmatory.figures [results/confirmatory]

- figures/walkers.png: every arm's walker count (re-run A) as a share with its exact 95 % interval, the
  paper's 5 of 6 and 6 of 6 beside arms 1 and 2, and claim 3's control (arm 1 at generation 150)
  beside arms 6-9.
- figures/veering.png: claim 2 seen from above, the waist path of re-run A (5000 steps, re-made
  here from each final champion) of every replicate of arms 3, 4 and 5, and the heading error H
  of each arm's gait-formers, the protocol's primary measure.

Run it after `studies.confirmatory.report` (which makes the classes.csv files); it re-runs only the
24 champions of arms 3-5 (about 1 s each).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from scipy.stats import binomtest

from bipedga import episode
from bipedga.plots import save_figure
from bipedga.replay import load_champion
from studies.confirmatory.classify import STEPS_A
from studies.confirmatory.report import ARMS, PAPER, read_rows

VEERING_ARMS = {3: "decoupled", 4: "the paper's global sensing (positions x 1)", 5: "shipped global sensing (x 0.001)"}


def _share(x: int, n: int) -> tuple[float, float, float]:
    c = binomtest(x, n).proportion_ci(method="exact")
    return x / n, c.low, c.high


def walkers_figure(root: Path) -> Figure:
    fig = Figure(figsize=(8.0, 5.2), layout="constrained")
    ax = fig.add_subplot()
    labels = []
    for i, (k, (name, planned)) in enumerate(ARMS.items()):
        rows = read_rows(root / name / "classes.csv")
        labels.append(f"{k} {name}" + ("" if len(rows) == planned else f" ({len(rows)} of {planned} done)"))
        if rows:
            x = sum(bool(r["walker_5000"]) for r in rows)
            p, lo, hi = _share(x, len(rows))
            ax.errorbar(p, i, xerr=[[p - lo], [hi - p]], fmt="o", color="tab:blue", capsize=3,
                        label="this study (95 % interval)" if i == 0 else None)
            ax.annotate(f"{x}/{len(rows)}", (p, i), xytext=(0, 7), textcoords="offset points", ha="center", fontsize=8)
        if k in PAPER:
            pw, pn = PAPER[k]
            ax.plot(pw / pn, i - 0.25, "D", color="tab:red", ms=6, label="the paper" if k == 1 else None)
    control = read_rows(root / ARMS[1][0] / "control_generation150.csv")
    if control:
        cx = sum(bool(r["walker_5000"]) for r in control)
        for i in range(5, 9):
            ax.plot(cx / len(control), i + 0.25, "s", color="tab:grey", ms=5,
                    label=f"claim 3's control: arm 1 at generation 150 ({cx}/{len(control)})" if i == 5 else None)
    ax.set_yticks(range(len(labels)), labels, fontsize=8)
    ax.invert_yaxis()
    ax.set_xlim(-0.03, 1.05)
    ax.set_xlabel("final champions that walk 5000 steps (walker test), share of replicates")
    ax.set_title("Confirmatory study: walkers per arm (arms 1-5 at 300 generations, 6-9 at 150)", fontsize=10)
    ax.grid(axis="x", alpha=0.3)
    # Below the axes: inside, every corner covers some arm's marker (arm 9's 0 of 6 at bottom left).
    fig.legend(fontsize=8, loc="outside lower center", ncols=3)
    return fig


def rerun_path(path: Path) -> tuple[np.ndarray, str]:
    """The waist path (x, y) of a champion's re-run A, and how it stopped."""
    champ, spec = load_champion(path)
    r = episode.evaluate(spec, champ.genome, record=True, steps=STEPS_A)
    return np.asarray(r.trajectory["waist_position"])[:, :2], r.stop_name


def veering_figure(root: Path) -> Figure:
    fig = Figure(figsize=(12.0, 6.2), layout="constrained")
    axes = fig.subplot_mosaic([[3, 4, 5], ["H", "H", "H"]], height_ratios=[1.5, 1])
    for k in (4, 5):  # one scale for the three worlds' paths, so that veering compares by eye
        axes[k].sharex(axes[3])
        axes[k].sharey(axes[3])
    headings, reach = {}, [1.0, 1.0]  # the furthest forward and sideways any path goes
    for k, label in VEERING_ARMS.items():
        ax = axes[k]
        rows = {str(Path(r["champion"]).parent.name): r for r in read_rows(root / ARMS[k][0] / "classes.csv")}
        for path in sorted((root / ARMS[k][0]).glob("replicate-*/best.h5")):
            row = rows.get(path.parent.name)
            xy, stop = rerun_path(path)
            former = bool(row and row["gait_former"])
            reach = [max(reach[0], float(xy[:, 0].max())), max(reach[1], float(np.abs(xy[:, 1]).max()))]
            line, = ax.plot(xy[:, 0], xy[:, 1], lw=1.3 if former else 0.8, alpha=1.0 if former else 0.35)
            ax.plot(xy[-1, 0], xy[-1, 1], "o" if stop == "completed" else "X", color=line.get_color(), ms=5,
                    mec="black", mew=0.4)
        formers = [r for r in rows.values() if r["gait_former"]]
        headings[k] = [r["heading_error"] for r in formers]
        ax.plot(0, 0, "k+", ms=9, mew=1.5)
        if not rows:
            ax.text(0.5, 0.5, "not run yet", transform=ax.transAxes, ha="center", va="center", color="grey")
        ax.set_aspect("equal", adjustable="box")
        done = (f"{len(formers)} of {len(rows)} form a gait (faint: the others)" if rows else "no replicate yet")
        ax.set_title(f"arm {k}: {label}\n{done}", fontsize=9)
        ax.set_xlabel("forward (ul)")
        ax.grid(alpha=0.3)
    axes[3].set_ylabel("sideways, left positive (ul)")
    # Symmetric about the start heading, and tall enough (a third of the forward reach) to read an angle by eye.
    half = max(1.15 * reach[1], reach[0] / 3)
    axes[3].set_xlim(-0.05 * reach[0], 1.05 * reach[0])
    axes[3].set_ylim(-half, half)
    ax = axes["H"]
    for i, k in enumerate(VEERING_ARMS):
        h = headings[k]
        if h:
            jitter = np.linspace(-0.12, 0.12, len(h)) if len(h) > 1 else np.zeros(1)
            ax.plot(h, i + jitter, "o", ms=5, alpha=0.8, color=f"C{i}")
            ax.plot([np.median(h)] * 2, [i - 0.3, i + 0.3], "k-", lw=2)
    ax.axvline(0.4, color="tab:red", ls="--", lw=1, label="manipulation check: arm 3's median at least 0.4")
    ax.axvline(0.9, color="grey", ls=":", lw=1, label="twist stop (0.9 rad)")
    ax.set_xlim(0, 1.0)
    ax.set_ylim(2.5, -0.5)
    ax.set_yticks(range(3), [f"arm {k} ({len(headings[k])})" for k in VEERING_ARMS])
    ax.set_xlabel("heading error H of gait-formers: max |yaw - yaw0| over re-run A (rad); bar: median")
    ax.grid(axis="x", alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.suptitle("Claim 2 in the veering world (spinning friction 0): re-run A's waist paths seen from above, "
                 "o completed, X stopped early", fontsize=10)
    return fig


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("root", nargs="?", type=Path, default=Path("results/confirmatory"))
    args = ap.parse_args()
    out = args.root / "figures"
    out.mkdir(exist_ok=True)
    for name, fig in (("walkers", walkers_figure(args.root)), ("veering", veering_figure(args.root))):
        print(f"wrote {save_figure(fig, out / f'{name}.png')}")


if __name__ == "__main__":
    main()
