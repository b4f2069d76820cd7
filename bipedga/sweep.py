"""Parameter sweeps: one experiment over a grid of spec settings (or a list of points), each point an
ordinary run directory, every replicate's champion re-run and classed (analysis.outcome), one table per sweep.

A sweep directory holds `sweep.json` (the resolved grid: what a resume must match), one run
directory per point, named from its values (`actuator.max_torque=30__run.replicates=2`), and in
each replicate directory a `rerun.json` with the champion's re-run outcome. `sweep.csv`,
`sweep.md`, `sweep-replicates.csv` and `sweep.png` are made from those files alone (bipedga.sweep_report),
so a resumed sweep writes them exactly as an uninterrupted one.

`run_sweep` never prints: it reports progress to a callback.
"""

from __future__ import annotations

import json
import os
import shutil
import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from bipedga import analysis, episode, ga, store
from bipedga.errors import BipedgaError
from bipedga.evolve import (
    ReplicateSummary,
    completed_replicate,
    prepare_run_dir,
    replicate_dir,
    run_replicate,
    spec_difference,
    write_run_best,
)
from bipedga.executor import Executor, run_together
from bipedga.limits import check_resources
from bipedga.spec import Spec, spec_from_text, upper_bound
from bipedga.sweepfile import FORMAT, MAX_POINTS, Point, Sweep, check_point_dir

MANIFEST = "sweep.json"
RERUN_FILE = "rerun.json"
def _write_json(path: Path, data: Any) -> None:
    """Written whole or not at all: a kill mid-write leaves the previous file (or none)."""
    tmp = path.with_name(path.name + ".tmp")
    try:
        tmp.write_text(json.dumps(data, indent=1) + "\n")
        os.replace(tmp, path)
    except OSError as exc:
        raise BipedgaError(f"{path}: cannot write: {exc.strerror or exc}") from None


def read_json(path: Path, what: str) -> Any:
    try:
        return json.loads(path.read_text())
    except FileNotFoundError:
        raise BipedgaError(f"{path}: missing ({what})") from None
    except (OSError, ValueError) as exc:
        raise BipedgaError(f"{path}: unreadable {what} ({exc})") from None


def read_manifest(out: Path) -> dict:
    """A sweep directory's manifest (sweep.json), its points checked (_check_manifest_points)."""
    manifest = read_json(Path(out) / MANIFEST, "sweep manifest")
    _check_manifest_points(manifest, Path(out) / MANIFEST)
    return manifest


def _check_manifest_points(manifest: Any, path: Path) -> None:
    """Refuse a manifest whose points are not directories inside the sweep or claim more replicates than a run
    can have: a sweep.json is a file like any other, and its names become paths that are read."""
    points = manifest.get("points") if isinstance(manifest, dict) else None
    if not isinstance(points, list) or len(points) > MAX_POINTS or not all(isinstance(p, dict) for p in points):
        raise BipedgaError(f"{path}: not a bipedga sweep manifest (points must be a list of at most {MAX_POINTS} points)")
    most = upper_bound("run.replicates")
    for p in points:
        check_point_dir(p.get("name"), f"{path}: point")
        n = p.get("replicates")
        if not isinstance(n, int) or isinstance(n, bool) or not 1 <= n <= most:
            raise BipedgaError(f"{path}: point {p['name']!r} claims {_short_repr(n)} replicates (1 to {most})")


def _short_repr(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:30] + "..."


def is_sweep_dir(path: Path) -> bool:
    return (Path(path) / MANIFEST).is_file()


def check_out_dir(sweep: Sweep, out: Path, overwrite: bool, resume: bool) -> None:
    """Refuse an existing directory without --resume/--overwrite, a changed sweep on --resume, and
    --overwrite of anything but a sweep; writes nothing."""
    out = Path(out)
    if resume and overwrite:
        raise BipedgaError("--resume continues a sweep and --overwrite replaces it: choose one")
    if out.exists() and not out.is_dir():
        raise BipedgaError(f"{out}: exists and is not a directory")
    occupied = out.is_dir() and any(out.iterdir())
    if resume:
        if not is_sweep_dir(out):
            raise BipedgaError(f"{out}: no sweep to resume ({MANIFEST} missing)")
        _check_same_sweep(sweep, out, read_manifest(out))
    elif occupied:
        if not overwrite:
            raise BipedgaError(f"{out}: sweep directory exists; pass --overwrite to replace it or --resume to continue it")
        if not is_sweep_dir(out):
            raise BipedgaError(f"{out}: not a bipedga sweep directory (no {MANIFEST}); --overwrite deletes only sweeps")
        for path in sorted(out.glob("*/replicate-*/evolution.h5")):
            if store.in_use(path):
                raise BipedgaError(f"{path}: in use by another process (is a bipedga sweep still running on it?); not overwriting")


def _check_same_sweep(sweep: Sweep, out: Path, stored: dict) -> None:
    new = sweep.manifest()
    if stored.get("format") != FORMAT:
        raise BipedgaError(f"{out / MANIFEST}: not a bipedga sweep manifest")
    if stored.get("fields") != new["fields"] or [p["name"] for p in stored.get("points", [])] != [p["name"] for p in new["points"]]:
        raise BipedgaError(f"{out}: cannot resume with a changed grid (it was {', '.join(stored.get('fields', []))} over "
                           f"{len(stored.get('points', []))} points, now {', '.join(new['fields'])} over {len(new['points'])})")
    if stored.get("rerun_steps") != new["rerun_steps"]:
        raise BipedgaError(f"{out}: cannot resume with a changed sweep (rerun_steps was {stored.get('rerun_steps')}, now {new['rerun_steps']})")
    for old, p, point in zip(stored["points"], new["points"], sweep.points):
        if old != p:
            diff = None
            stored_file = out / p["name"] / "spec.yaml"
            if stored_file.is_file():
                # A field added since the sweep started changes every hash; at its legacy value (the
                # value the stored spec ran with, which spec_from_text fills in) it changes nothing.
                diff = spec_difference(spec_from_text(stored_file.read_text(), source=str(stored_file)), point.spec)
                if diff is None and old.get("replicates") == p["replicates"] and old.get("values") == p["values"]:
                    continue
            raise BipedgaError(f"{out}: cannot resume with a changed spec at point {p['name']} ({diff or 'its settings changed'}); "
                               "resume with the sweep file it was started with")


def prepare_out_dir(sweep: Sweep, out: Path, overwrite: bool, resume: bool) -> None:
    """Create (or reopen) the sweep directory, its manifest and every point's run directory."""
    out = Path(out)
    check_out_dir(sweep, out, overwrite, resume)
    for p in sweep.points:  # before anything is written: a point too big for this machine
        check_resources(p.spec, out / p.name)
    try:
        if overwrite and out.is_dir() and any(out.iterdir()):
            shutil.rmtree(out)
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise BipedgaError(f"{out}: cannot write the sweep directory: {exc.strerror or exc}") from None
    if not resume:
        _write_json(out / MANIFEST, sweep.manifest())
    for p in sweep.points:
        # A sweep killed while creating the point directories has some without spec.yaml yet.
        prepare_run_dir(out / p.name, p.spec, resume=resume and (out / p.name / "spec.yaml").is_file())


# -- running it -------------------------------------------------------------------------------------
@dataclass
class ReplicateOutcome:
    """One replicate of one point: how its evolution ended and its champion's re-run, classed."""

    point: str
    replicate: int
    outcome: str
    best_fitness: float
    rerun_distance: float
    rerun_steps: int  # steps the re-run lasted (fewer than asked when it stopped early)
    stop_reason: str
    touchdowns_left: int
    touchdowns_right: int
    alternations: int
    first_walker_generation: int | None


def rerun_outcome(spec: Spec, genome: np.ndarray, steps: int) -> dict[str, Any]:
    """Re-run a champion for `steps` steps, recorded, and class it (a picklable task for the workers)."""
    return outcome_of(episode.evaluate(spec, genome, record=True, steps=steps))


def outcome_of(result: episode.EpisodeResult) -> dict[str, Any]:
    """A recorded re-run's class and the figures the sweep's tables show of it."""
    gait = analysis.analyse(result.trajectory, result.stop_name)
    return {"outcome": analysis.outcome(gait), "rerun_distance": float(result.fitness), "rerun_steps": int(result.steps),
            "stop_reason": result.stop_name, "touchdowns_left": int(gait.touchdowns[0]),
            "touchdowns_right": int(gait.touchdowns[1]), "alternations": analysis.alternations(gait.footsteps)}


def first_walker_generation(evolution_path: Path) -> int | None:
    """The first generation whose stored champion trajectory passes the stable-walker test (None if none does).

    Only generations whose champion changed store a trajectory (record.champion_trajectories:
    changed), and an unchanged champion passes or fails as it did, so those are all there is to test.
    """
    ev = store.read_evolution(evolution_path)
    for g in ev.trajectory_generations:
        champ = int(ga.rank(ev.fitness[g])[0])
        traj = store.read_trajectory(evolution_path, g)
        if analysis.analyse(traj, episode.STOP_REASONS[int(ev.stop_reason[g, champ])]).stable:
            return g
    return None


@dataclass
class SweepStatus:
    """What `progress` receives: after every generation, replicate and point of the sweep."""

    points: int
    points_done: int
    replicates: int
    replicates_done: int
    generations: int  # over every replicate of every point
    generations_done: int
    last: str = ""  # what just finished, for a log line


@dataclass
class _Tally:
    status: SweepStatus
    lock: threading.Lock = field(default_factory=threading.Lock)
    generations: dict[tuple[str, int], int] = field(default_factory=dict)
    left: dict[str, int] = field(default_factory=dict)  # replicates of a point still to finish
    summaries: dict[str, list[ReplicateSummary]] = field(default_factory=dict)


def run_sweep(sweep: Sweep, out: Path, executor: Executor, progress: Callable[[SweepStatus], None] | None = None,
              resume: bool = False, threads: int = 2) -> list[ReplicateOutcome]:
    """Evolve every replicate of every point into `out` (prepared by `prepare_out_dir`) on one shared executor,
    `threads` replicates at a time, re-run and class each champion on a worker, and write each point's best.h5.

    Each replicate is evolved by evolve.run_replicate, so it is bit for bit what `bipedga evolve` would
    give, whatever ran alongside it; a resumed sweep continues unfinished replicates from their last
    complete generation and reuses finished re-runs (their rerun.json).
    """
    out = Path(out)
    jobs = [(p, r) for p in sweep.points for r in range(p.spec.run.replicates)]
    tally = _Tally(SweepStatus(len(sweep.points), 0, len(jobs), 0, sum(p.spec.run.replicates * p.spec.ga.generations
                                                                      for p in sweep.points), 0))
    tally.left = {p.name: p.spec.run.replicates for p in sweep.points}

    def report(last: str = "") -> None:
        if progress is not None:
            tally.status.last = last
            progress(tally.status)

    def on_generation(p: Point, r: int, done: int) -> None:
        with tally.lock:
            before = tally.generations.get((p.name, r), 0)
            tally.generations[(p.name, r)] = max(before, done)
            tally.status.generations_done += max(0, done - before)
            report()

    def job(p: Point, r: int, shared: Executor) -> ReplicateOutcome:
        point_dir = out / p.name
        rep_dir = replicate_dir(point_dir, r)
        summary = completed_replicate(p.spec, point_dir, r) if resume else None
        if summary is None:
            summary = run_replicate(p.spec, r, rep_dir, shared, lambda s: on_generation(p, r, s.generation + 1), resume=resume)
        on_generation(p, r, summary.generations)
        saved = rep_dir / RERUN_FILE
        if resume and saved.is_file():
            data = read_json(saved, "re-run outcome")
        else:
            champ = store.read_champion(rep_dir / "best.h5", with_trajectory=False)
            # Re-run in the world the champion was scored in (its file's spec: under
            # episode.sensor_noise_redraw, its generation's noise stream; otherwise the point's spec).
            world = spec_from_text(champ.spec_text, source=str(rep_dir / "best.h5"))
            pending = shared.submit(rerun_outcome, [(world, champ.genome, sweep.rerun_steps)])
            first = first_walker_generation(rep_dir / "evolution.h5")  # while the worker re-runs
            data = dict(pending.result()[0], best_fitness=summary.best_fitness, first_walker_generation=first)
            _write_json(saved, data)
        with tally.lock:
            tally.summaries.setdefault(p.name, []).append(summary)
            tally.left[p.name] -= 1
            tally.status.replicates_done += 1
            finished = tally.left[p.name] == 0
        if finished:
            write_run_best(point_dir, sorted(tally.summaries[p.name], key=lambda s: s.replicate))
        with tally.lock:
            tally.status.points_done += finished
            report(f"{p.name} replicate {r}: {data['outcome']}")
        return ReplicateOutcome(p.name, r, data["outcome"], data["best_fitness"], data["rerun_distance"], data["rerun_steps"],
                                data["stop_reason"], data["touchdowns_left"], data["touchdowns_right"], data["alternations"],
                                data["first_walker_generation"])

    return run_together([partial(job, p, r) for p, r in jobs], executor, threads)
