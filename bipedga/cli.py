"""The `bipedga` command line: thin commands that hand off to the library and print with Rich."""

from __future__ import annotations

import faulthandler
import signal
import sys
import threading
import time
from collections import deque
from pathlib import Path
from typing import Optional

import typer
from rich.console import Console
from rich.markup import escape
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn
from rich.table import Table

from bipedga import __version__
from bipedga.errors import BipedgaError

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False,
                  help="Evolve neural rhythm generators for a 5-link, 6-DOF biped (Paul's bilateral decoupling).")
console = Console()
err_console = Console(stderr=True)


def _fail(message: str, code: int = 1) -> None:
    # escaped: a message quotes values from files, and "[/]" read as Rich markup would end in a traceback
    err_console.print(f"[bold red]error:[/] {escape(message)}", highlight=False, soft_wrap=True)
    raise typer.Exit(code)


def _version(value: bool) -> None:
    if value:
        console.print(f"bipedga {__version__}")
        raise typer.Exit()


@app.callback()
def main(version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                      help="Print the version and exit.")) -> None:
    """bipedga: rerun, inspect and extend the bilaterally decoupled biped experiment."""


#: Upper bound of `robustness --trials` (trials per level; 1000 already gives a fraction to 0.1 %).
MAX_TRIALS = 1000


def _check_count(option: str, value: int | None, low: int, field: str | None = None, high: int | None = None) -> None:
    """Refuse a count option outside [low, high], naming the option and the bound (high: a spec field's bound)."""
    from bipedga.spec import upper_bound

    high = upper_bound(field) if field is not None else high
    if value is not None and not low <= value <= high:
        raise BipedgaError(f"{option} must be between {low} and {high}, got {value}")


def _check_options(**values: int | None) -> None:
    """evolve's and resume's count options, refused by option name before any file is read."""
    fields = {"workers": (0, "run.workers"), "seed": (0, "run.seed"), "replicates": (1, "run.replicates"),
              "generations": (1, "ga.generations")}
    for name, value in values.items():
        _check_count(f"--{name}", value, *fields[name])


def _spec_with(spec_path: Path, **run_overrides):
    """The spec file's spec, read under the rules for files handed to bipedga, with the command line's options.

    Only here may where evaluations run (executor, scheduler) be set: the file itself cannot set it.
    """
    from bipedga.spec import load_spec

    spec = load_spec(spec_path, origin="file")
    run = {k: v for k, v in run_overrides.items() if k in ("seed", "replicates", "workers", "executor", "scheduler") and v is not None}
    ga = {"generations": run_overrides.get("generations")} if run_overrides.get("generations") is not None else {}
    if run or ga:
        spec = spec.with_overrides(run=run, ga=ga)
    return spec


@app.command()
def validate(spec_path: Path = typer.Argument(..., metavar="SPEC", help="Experiment spec (YAML).")) -> None:
    """Check a spec and print every resolved value."""
    from bipedga.controller import architecture
    from bipedga.spec import dump_spec

    spec = _spec_with(spec_path)
    console.print(dump_spec(spec), highlight=False, markup=False, end="")
    a = architecture(spec.controller)
    console.print(f"[green]ok[/]: {spec_path} ({a.controller.value}: {a.n_weights} weights, genome length {a.genome_length})")


@app.command()
def evolve(
    spec_path: Path = typer.Argument(..., metavar="SPEC", help="Experiment spec (YAML)."),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="Run directory (default: runs/<spec name>)."),
    workers: Optional[int] = typer.Option(None, "--workers", "-w", help="Worker processes (overrides run.workers)."),
    seed: Optional[int] = typer.Option(None, "--seed", help="Run seed (overrides run.seed)."),
    replicates: Optional[int] = typer.Option(None, "--replicates", help="Replicates (overrides run.replicates)."),
    generations: Optional[int] = typer.Option(None, "--generations", help="Generations (overrides ga.generations)."),
    executor: Optional[str] = typer.Option(None, "--executor", help="'local' or 'dask' (overrides run.executor)."),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", help="Dask scheduler address tcp://HOST:PORT."),
    overwrite: bool = typer.Option(False, "--overwrite", help="Replace an existing run directory."),
    resume: bool = typer.Option(False, "--resume", help="Continue the unfinished replicates in --out."),
    replicate: Optional[list[int]] = typer.Option(None, "--replicate",
                                                  help="Evolve only this replicate (0-based; repeatable), bit for bit as in the whole run."),
) -> None:
    """Evolve controllers as the spec says; every generation goes to RUN_DIR as HDF5.

    With --resume, SPEC and the options must match the run's spec.yaml (only where evaluations
    run may change); the first difference is named. --replicate K runs replicate K alone, as an
    array job or a later session would: replicate K draws only from (seed, K, generation).
    """
    _check_options(workers=workers, seed=seed, replicates=replicates, generations=generations)
    spec = _spec_with(spec_path, seed=seed, replicates=replicates, workers=workers, generations=generations,
                      executor=executor or ("dask" if scheduler else None), scheduler=scheduler)
    # The file's name is an identifier (spec.NAME_PATTERN, checked as it was read): one directory inside runs/.
    for r in replicate or []:
        if not 0 <= r < spec.run.replicates:
            _fail(f"--replicate {r}: the spec has replicates 0-{spec.run.replicates - 1} (run.replicates {spec.run.replicates})")
    _run_evolution(spec, out or Path("runs") / spec.name, overwrite=overwrite, resume=resume, only=replicate or None)


@app.command()
def resume(
    run_dir: Path = typer.Argument(..., metavar="RUN_DIR", help="Run directory of an unfinished run."),
    workers: Optional[int] = typer.Option(None, "--workers", "-w", help="Worker processes."),
    executor: Optional[str] = typer.Option(None, "--executor", help="'local' or 'dask'."),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", help="Dask scheduler address."),
    generations: Optional[int] = typer.Option(None, "--generations",
                                              help="Go on to this many generations (extends a finished run, as if asked for from the start)."),
    replicates: Optional[int] = typer.Option(None, "--replicates", help="Add replicates up to this many (as if asked for from the start)."),
) -> None:
    """Continue every unfinished replicate of RUN_DIR from its last complete generation (or extend it)."""
    from bipedga.spec import load_spec

    _check_options(workers=workers, replicates=replicates, generations=generations)
    if not (run_dir / "spec.yaml").is_file():
        _fail(f"{run_dir}: no run to resume (spec.yaml missing)")
    spec = load_spec(run_dir / "spec.yaml", origin="stored")  # where it ran before is not followed: only the options say
    executor = executor or ("dask" if scheduler else None)
    over = {k: v for k, v in dict(workers=workers, executor=executor, scheduler=scheduler).items() if v is not None}
    if replicates is not None:
        over["replicates"] = replicates
    if over or generations is not None:
        spec = spec.with_overrides(run=over, ga={"generations": generations})
    _run_evolution(spec, run_dir, overwrite=False, resume=True)


#: Seconds over which `evolve` shows its rate of evaluations.
RATE_WINDOW = 20.0


def _run_evolution(spec, run_dir: Path, overwrite: bool, resume: bool, only: list[int] | None = None) -> None:
    from bipedga.evolve import GenerationStatus, prepare_run_dir
    from bipedga.evolve import evolve as run_evolve
    from bipedga.executor import make_executor, replicates_at_once
    from bipedga.limits import check_resources

    # Before anything starts or is written: a run too big for this machine's memory or disk.
    check_resources(spec, run_dir)
    # The executor first: a Dask scheduler that cannot be reached leaves no run directory behind.
    executor = make_executor(spec.run)
    try:
        prepare_run_dir(run_dir, spec, overwrite=overwrite, resume=resume)
    except BaseException:
        executor.close()
        raise
    console.print(f"[bold]bipedga {__version__}[/] evolving [cyan]{escape(spec.name)}[/] ({spec.controller.value}) "
                  f"into {escape(str(run_dir))} on a {executor.description}", highlight=False)
    chosen = sorted(set(only)) if only else list(range(spec.run.replicates))
    total = len(chosen) * spec.ga.generations
    stats = {"evals": 0, "t0": time.perf_counter()}
    progress = Progress(TextColumn("[bold]{task.fields[rep]}[/] gen {task.fields[gen]}"), BarColumn(),
                        TextColumn("best {task.fields[best]}  mean {task.fields[mean]}  {task.fields[rate]} evals/s"),
                        TimeElapsedColumn(), TextColumn("ETA"), TimeRemainingColumn(), console=console,
                        disable=not console.is_terminal)
    task = progress.add_task("evolve", total=total, rep="-", gen="-", best="-", mean="-", rate="-")

    done: dict[int, int] = {}  # generations finished per replicate (several may evolve at once)
    recent: deque = deque()  # (time, evaluations) of the generations finished in the last RATE_WINDOW s
    lock = threading.Lock()

    def report(s: GenerationStatus) -> None:
        now = time.perf_counter()
        with lock:
            stats["evals"] += s.evaluations
            done[s.replicate] = s.generation + 1
            completed = sum(done.values())
            # The run's rate over every replicate evolving at once, not one generation's own.
            recent.append((now, s.evaluations))
            while recent[0][0] < now - RATE_WINDOW:
                recent.popleft()
            span = max(now - recent[0][0] + s.seconds, 1e-9)
            rate = sum(n for _, n in recent) / span
        progress.update(task, completed=completed,
                        rep=f"replicate {s.replicate + 1}/{s.replicates}", gen=f"{s.generation + 1}/{s.generations}",
                        best=f"{s.best:7.3f}", mean=f"{s.mean:7.3f}", rate=f"{rate:6.1f}")
        if not console.is_terminal and (s.generation % 10 == 0 or s.generation + 1 == s.generations):
            console.print(f"replicate {s.replicate + 1}/{s.replicates} generation {s.generation + 1}/{s.generations}: "
                          f"best {s.best:.3f} ul, mean {s.mean:.3f} ul, {rate:.1f} evals/s", highlight=False)

    try:
        with progress:
            summaries = run_evolve(spec, run_dir, executor, report, resume=resume, only=only,
                                   threads=replicates_at_once(spec.run))
    except KeyboardInterrupt:
        _fail(f"interrupted; finished generations are saved. Continue with: bipedga resume {run_dir}", 130)
    finally:
        executor.close()
    elapsed = time.perf_counter() - stats["t0"]
    table = Table(title=escape(f"{spec.name}: {spec.controller.value}"))
    for col in ("replicate", "generations", "best fitness (ul)", "found in generation", "status"):
        table.add_column(col, justify="right")
    for s in summaries:
        table.add_row(str(s.replicate), str(s.generations), f"{s.best_fitness:.3f}", str(s.best_generation), s.status)
    console.print(table)
    console.print(f"{stats['evals']} evaluations in {elapsed:.1f} s ({stats['evals'] / max(elapsed, 1e-9):.1f} evals/s); "
                  f"best champion: {run_dir / 'best.h5'}", highlight=False)


@app.command()
def sweep(
    sweep_path: Path = typer.Argument(..., metavar="SWEEP.yaml", help="Sweep file: base spec, grid (or points), overrides, rerun_steps."),
    out: Path = typer.Option(..., "--out", "-o", help="Sweep directory: one run directory per grid point, and the tables."),
    sets: list[str] = typer.Option([], "--set", help="Add or replace a grid axis: FIELD=V1,V2,... (repeatable)."),
    workers: Optional[int] = typer.Option(None, "--workers", "-w", help="Worker processes (overrides run.workers)."),
    executor: Optional[str] = typer.Option(None, "--executor", help="'local' or 'dask' (overrides run.executor)."),
    scheduler: Optional[str] = typer.Option(None, "--scheduler", help="Dask scheduler address tcp://HOST:PORT."),
    resume: bool = typer.Option(False, "--resume", help="Finish the missing work of the sweep in --out."),
    overwrite: bool = typer.Option(False, "--overwrite", help="Replace an existing sweep directory."),
    todays_defaults: bool = typer.Option(False, "--todays-defaults",
                                         help="Run the points as today's defaults resolve them, even where they differ "
                                              "from the stored specs the sweep file names (specs:)."),
) -> None:
    """Evolve the spec at every point of a grid (same seeds everywhere), class each replicate's re-run champion,
    and write DIR/sweep.csv, sweep.md, sweep-replicates.csv and sweep.png."""
    from bipedga import sweep as sw
    from bipedga import sweepfile
    from bipedga.executor import make_executor, replicates_at_once

    plan = sweepfile.load_sweep(sweep_path, sets, dict(workers=workers, executor=executor or ("dask" if scheduler else None),
                                                scheduler=scheduler), todays_defaults=todays_defaults)
    if plan.specs is None and not plan.pinned:  # what it runs moves with the defaults: say so, never silently
        console.print(f"[yellow]note:[/] {sweep_path} pins nothing (no pinned: base, no specs: folder): it runs under "
                      "today's defaults", highlight=False)
    elif plan.specs is not None and todays_defaults:
        console.print(f"[yellow]note:[/] --todays-defaults: the points are not checked against {plan.specs}", highlight=False)
    sw.check_out_dir(plan, out, overwrite=overwrite, resume=resume)
    run = plan.points[0].spec.run
    pool = make_executor(run)  # before the directory: a Dask scheduler that cannot be reached leaves none behind
    total = sum(p.spec.run.replicates for p in plan.points)
    console.print(f"[bold]bipedga {__version__}[/] sweeping {', '.join(plan.fields)} over {len(plan.points)} points "
                  f"({total} replicates) into {out} on a {pool.description}", highlight=False)
    progress = Progress(TextColumn("points {task.fields[points]}  replicates {task.fields[reps]}"), BarColumn(),
                        TextColumn("generations {task.completed:.0f}/{task.total:.0f}"), TimeElapsedColumn(),
                        TextColumn("ETA"), TimeRemainingColumn(), console=console, disable=not console.is_terminal)
    task = progress.add_task("sweep", total=1, points="-", reps="-")

    def report(s: sw.SweepStatus) -> None:
        progress.update(task, total=s.generations, completed=s.generations_done, points=f"{s.points_done}/{s.points}",
                        reps=f"{s.replicates_done}/{s.replicates}")
        if s.last and not console.is_terminal:
            console.print(f"[{s.replicates_done}/{s.replicates} replicates, {s.points_done}/{s.points} points] {s.last}",
                          highlight=False)

    try:
        sw.prepare_out_dir(plan, out, overwrite=overwrite, resume=resume)
        with progress:
            sw.run_sweep(plan, out, pool, report, resume=resume, threads=replicates_at_once(run))
    except KeyboardInterrupt:
        _fail(f"interrupted; finished generations are saved. Continue with: bipedga sweep {sweep_path} --out {out} --resume", 130)
    finally:
        pool.close()
    _sweep_outputs(out, write=True)


def _sweep_outputs(out: Path, write: bool) -> None:
    from bipedga import sweep_report as sw

    manifest, outcomes, missing = sw.load_outcomes(out)
    console.print(sw.rich_table(manifest, outcomes, f"{out}: champions re-run for {manifest['rerun_steps']} steps"))
    if missing:
        console.print(f"[yellow]{missing} replicates not finished yet[/] (bipedga sweep SWEEP.yaml --out {out} --resume)",
                      highlight=False)
    if write:
        for path in sw.write_tables(out, manifest, outcomes) + [sw.write_figure(out, manifest, outcomes)]:
            console.print(f"wrote {path}", highlight=False)


@app.command()
def status(
    run_dir: Path = typer.Argument(..., metavar="RUN_DIR",
                                   help="A run directory, a sweep directory, or a folder of them (runs/, say), running or not."),
) -> None:
    """How far a run has got: each replicate's state, generations, best fitness so far and last write; what to run next."""
    from bipedga import sweep as sw
    from bipedga.rundir import run_state

    dirs = _status_dirs(run_dir)
    label = "point" if sw.is_sweep_dir(run_dir) else "run"
    rows, states, unfinished = [], [], []
    for name, d, again in dirs:
        spec, mine = run_state(d)
        rows += [(name, s) for s in mine]
        states += mine
        if again not in unfinished and not any(s.status == "running" for s in mine) and any(s.status != "complete" for s in mine):
            unfinished.append(again)
    several = len(dirs) > 1 or dirs[0][0] != ""
    what = f"sweep of {len(dirs)} points" if label == "point" else f"{len(dirs)} run{'s' if len(dirs) > 1 else ''}"
    table = Table(title=f"{run_dir}: {spec.name if not several else what}")
    for h in ([label] if several else []) + ["replicate", "state", "generations", "best fitness (ul)", "last written"]:
        table.add_column(h, justify="left" if h in (label, "state") else "right")
    colour = {"complete": "green", "running": "cyan", "failed": "red", "not started": "dim"}
    for name, s in rows:
        when = "" if s.age is None else f"{_duration(s.age)} ago"
        best = "" if s.best_fitness is None else f"{s.best_fitness:.3f}"
        state = f"[{colour.get(s.status, 'yellow')}]{s.status}[/]"
        table.add_row(*([escape(name)] if several else []), str(s.replicate), state, f"{s.generations} / {s.planned}", best, when)
    console.print(table)
    done, planned = sum(s.generations for s in states), sum(s.planned for s in states)
    console.print(f"{done} of {planned} generations ({100 * done / planned:.0f} %); "
                  f"{sum(s.status == 'complete' for s in states)} of {len(states)} replicates complete", highlight=False)
    if any(s.status == "running" for s in states):
        console.print("an evolve is writing " + ("this run now" if not several else "some of these runs now"), highlight=False)
    for again in unfinished:
        console.print(f"continue with: {escape(again)}", highlight=False)


def _status_dirs(path: Path) -> list[tuple[str, Path, str]]:
    """The run directories `status` reads under PATH, each with the name it is shown by and the
    command that continues it: PATH itself, the points of a sweep, or every run and sweep one level
    below a folder of them."""
    from bipedga import sweep as sw

    def of(d: Path, name: str) -> list[tuple[str, Path, str]]:
        if sw.is_sweep_dir(d):
            manifest = sw.read_manifest(d)
            again = f"bipedga sweep SWEEP.yaml --out {d} --resume"
            return [(f"{name}/{p['name']}" if name else p["name"], d / p["name"], again) for p in manifest["points"]]
        return [(name, d, f"bipedga resume {d}")]

    if sw.is_sweep_dir(path) or (path / "spec.yaml").is_file() or not path.is_dir():
        return of(path, "")  # run_state names what is missing
    children = sorted(p for p in path.iterdir() if p.is_dir() and (sw.is_sweep_dir(p) or (p / "spec.yaml").is_file()))
    if not children:
        raise BipedgaError(f"{path}: not a run directory (no spec.yaml, as `bipedga evolve` writes), "
                           "and no run or sweep directory in it")
    return [row for p in children for row in of(p, p.name)]


def _duration(seconds: float) -> str:
    """A short age: 45 s, 12 min, 3.4 h, 2.0 d."""
    if seconds < 90:
        return f"{max(0, seconds):.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h" if seconds < 172800 else f"{seconds / 86400:.1f} d"


@app.command()
def replay(
    champion: Path = typer.Argument(..., metavar="CHAMPION.h5", help="A champion file (best.h5, or a replay's --out file)."),
    steps: Optional[int] = typer.Option(None, "--steps", "-n", help="Steps to re-run (default: as evaluated; the paper used 5000)."),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="Write the re-run's trajectory here (champion-file layout)."),
    video: Optional[Path] = typer.Option(None, "--video", help="Render a headless video, FILE.mp4 or FILE.gif."),
    fps: float = typer.Option(30.0, "--fps", help="Video frame rate (frames are taken every round(speed/(fps*dt)) steps)."),
    speed: float = typer.Option(1.0, "--speed", help="Video playback speed; 1 is real time."),
    size: str = typer.Option("640x480", "--size", help="Video WIDTHxHEIGHT in pixels (even numbers)."),
    gui: bool = typer.Option(False, "--gui", help="Watch in PyBullet's GUI window, at real time (needs a display)."),
) -> None:
    """Re-simulate a champion: check it reproduces its stored fitness bit for bit, then re-run, analyse, film."""
    from bipedga import replay as rp

    _check_count("--steps", steps, 1, "episode.steps")
    options = rp.VideoOptions(video, fps, speed, *_size(size)) if video is not None else None
    rep = rp.replay(champion, steps=steps, video=options, gui=gui)
    if out is not None:
        rp.write_trajectory(rep, out)
    table = Table(title=f"{champion}: replicate {rep.champion.replicate}, generation {rep.champion.generation}, "
                        f"{rep.champion.controller}", show_header=False)
    table.add_column(style="bold")
    table.add_column()
    for label, value in rp.summary(rep):
        table.add_row(label, value)
    console.print(table)
    if out is not None:
        console.print(f"trajectory written to {out}", highlight=False)


def _loading(rep_dir: Path) -> None:
    console.print(f"[dim]loading {rep_dir}[/]", highlight=False)


@app.command()
def plot(
    run_dir: Path = typer.Argument(..., metavar="RUN_DIR", help="Run directory written by `bipedga evolve`."),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="Figure directory (default: RUN_DIR/figures)."),
    fmt: str = typer.Option("png", "--format", "-f", help="png, svg or pdf."),
    steps: Optional[int] = typer.Option(None, "--steps", "-n",
                                        help="Re-run the champions for N steps first (default: their stored trajectories)."),
) -> None:
    """Draw the paper's figures (Figs 4-17) for every replicate in RUN_DIR."""
    from bipedga.plots import plot_run

    _check_count("--steps", steps, 1, "episode.steps")
    written = plot_run(run_dir, out, fmt, steps=steps, progress=_loading)
    for path in written:
        console.print(f"wrote {path}", highlight=False)
    if "fitness" not in {p.stem for p in written}:
        console.print(f"no fitness.{fmt}: {run_dir} keeps champion files only (no evolution.h5)", highlight=False)


@app.command()
def report(
    run_dirs: list[Path] = typer.Argument(..., metavar="RUN_DIR...", help="One or more run directories."),
    steps: int = typer.Option(5000, "--steps", "-n", help="Steps to re-run each champion (the paper used 5000)."),
    out: Optional[Path] = typer.Option(None, "--out", "-o",
                                       help="Where report.md and the CSVs go (default: RUN_DIR, or the common parent of several)."),
    paper: bool = typer.Option(False, "--paper", help="Show the paper's numbers beside each run, matched by controller."),
) -> None:
    """The paper's results table: stable walkers, fitness, 5000-step re-runs, heading and phase, per run directory."""
    from bipedga import report as rp
    from bipedga.sweep import is_sweep_dir

    _check_count("--steps", steps, 1, "episode.steps")
    if len(run_dirs) == 1 and is_sweep_dir(run_dirs[0]):  # a sweep's table, from its stored re-runs
        _sweep_outputs(run_dirs[0], write=False)
        return
    reports = rp.build_report(run_dirs, steps=steps, progress=_loading)
    console.print(rp.rich_table(reports, paper=paper))
    for path in rp.write_report(reports, out if out is not None else rp.default_out(run_dirs), paper=paper):
        console.print(f"wrote {path}", highlight=False)


@app.command()
def compare(
    run_dirs: list[Path] = typer.Argument(..., metavar="RUN_DIR...", help="Two or more run directories, one per condition."),
    steps: int = typer.Option(5000, "--steps", "-n", help="Steps to re-run each champion (the paper used 5000)."),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="Where compare.md, compare.csv and compare.png go."),
    walkers_only: bool = typer.Option(False, "--walkers-only",
                                      help="Measure only the champions that are stable walkers in the re-run (a fall's "
                                           "heading and phase measure the fall); the stable count still covers every replicate."),
    labels: Optional[list[str]] = typer.Option(None, "--label", "-l",
                                               help="Name of a condition in the tables and figure, once per RUN_DIR "
                                                    "in order (default: the spec's name)."),
) -> None:
    """Statistics across conditions: Mann-Whitney U and effect size on each metric of the replicates' champions."""
    from bipedga import compare as cp
    from bipedga.plots import compare_figure, save_figure
    from bipedga.report import default_out

    _check_count("--steps", steps, 1, "episode.steps")
    if len(run_dirs) < 2:
        raise BipedgaError("compare needs at least two run directories")
    if labels and len(labels) != len(run_dirs):
        raise BipedgaError(f"--label given {len(labels)} times for {len(run_dirs)} run directories; give one per RUN_DIR")
    conditions = [cp.load_condition(d, steps=steps, progress=_loading, walkers_only=walkers_only) for d in run_dirs]
    for c, label in zip(conditions, labels or []):
        c.name = label
    names = [c.name for c in conditions]
    for c in conditions:  # two runs of one spec name are told apart by their folders
        if names.count(c.name) > 1:
            c.name = f"{c.name} ({c.run_dir.name})"
    tests = cp.compare(conditions)
    summary = Table(title="conditions")
    for col in ["condition", "replicates", "stable walkers"] + [f"median {m}" for m in cp.METRICS]:
        summary.add_column(col, justify="right")
    for row in cp.summary_rows(conditions):
        summary.add_row(*row)
    console.print(summary)
    table = Table(title=f"Mann-Whitney U, champions re-run for {steps} steps")
    for col in cp.HEADER:
        table.add_column(col, justify="right")
    for row in cp.table_rows(tests):
        table.add_row(*row)
    console.print(table)
    out_dir = out if out is not None else default_out(run_dirs)
    paths = cp.write_outputs(conditions, tests, out_dir)
    paths.append(save_figure(compare_figure(conditions, cp.METRICS), out_dir / "compare.png"))
    for path in paths:
        console.print(f"wrote {path}", highlight=False)


@app.command()
def page(
    dirs: list[Path] = typer.Argument(..., metavar="DIR...",
                                      help="A run directory, a sweep directory, several run directories (compared), or a folder of runs (a study)."),
    out: Optional[Path] = typer.Option(None, "--out", "-o",
                                       help="The page, PAGE.html (default: DIR/page.html, or page.html in the common parent of several)."),
    steps: Optional[int] = typer.Option(None, "--steps", "-n",
                                        help="Steps to re-run each champion (default: the paper's 5000; a sweep's own rerun_steps)."),
    video_steps: int = typer.Option(1250, "--video-steps", help="Steps of each champion's looping gait video (0: no videos)."),
    video_size: str = typer.Option("320x240", "--video-size", help="Video WIDTHxHEIGHT in pixels (even numbers, at most 1280)."),
    speed: float = typer.Option(2.0, "--speed", help="Video playback speed; 1 is real time."),
    media: bool = typer.Option(False, "--media", help="Put the videos in PAGE_media/ beside the page instead of inside it."),
    workers: int = typer.Option(2, "--workers", "-w", help="Worker processes filming the champions (0: this process)."),
    cache: Optional[Path] = typer.Option(None, "--cache", help="Cache of videos and figures (default: $BIPEDGA_CACHE, else ~/.cache/bipedga)."),
    max_mb: float = typer.Option(100.0, "--max-mb", help="Refuse to write a page (with its media) larger than this."),
) -> None:
    """One HTML page that opens from disk: report table, outcome classes, figures, each champion's gait video, provenance."""
    from bipedga import page as pg

    _check_count("--steps", steps, 1, "episode.steps")
    _check_count("--video-steps", video_steps, 0, "episode.steps")
    _check_count("--workers", workers, 0, "run.workers")
    options = pg.PageOptions(steps, video_steps, *_size(video_size, "--video-size"), speed, media, workers, cache, max_mb)
    progress = Progress(TextColumn("{task.description}"), BarColumn(), TextColumn("{task.completed:.0f}/{task.total:.0f}"),
                        TimeElapsedColumn(), TextColumn("ETA"), TimeRemainingColumn(), console=console, disable=not console.is_terminal)
    task = progress.add_task("reading", total=1)

    def report(s: pg.PageStatus) -> None:
        progress.update(task, total=s.total, completed=s.done, description=s.what)
        if s.line and not console.is_terminal:
            console.print(s.line, highlight=False)

    try:
        with progress:
            result = pg.write_page(dirs, out, options, report)
    except KeyboardInterrupt:
        _fail("interrupted; the videos and figures made so far are cached, so the same command goes on from them", 130)
    console.print(pg.summary(result), highlight=False)


@app.command()
def robustness(
    champion: Path = typer.Argument(..., metavar="CHAMPION.h5", help="A champion file (best.h5)."),
    steps: int = typer.Option(5000, "--steps", "-n", help="Steps of each trial (the paper's re-run length)."),
    trials: int = typer.Option(10, "--trials", help="Trials per level for pushes and noise (a slope needs one)."),
    seed: int = typer.Option(0, "--seed", help="Seed of every push time, direction and noise stream."),
    workers: int = typer.Option(2, "--workers", "-w", help="Worker processes (0: this process)."),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="Where robustness.csv and robustness.png go (default: beside the champion)."),
) -> None:
    """Pushes (lateral, frontal), sensor noise and slopes of increasing level: the fraction of trials survived."""
    import csv

    from bipedga import robustness as rb
    from bipedga.executor import make_executor
    from bipedga.plots import robustness_figure, save_figure
    from bipedga.replay import load_champion

    _check_count("--steps", steps, 1, "episode.steps")
    _check_count("--trials", trials, 1, high=MAX_TRIALS)
    _check_count("--seed", seed, 0, "run.seed")
    _check_count("--workers", workers, 0, "run.workers")
    champ, spec = load_champion(champion)
    executor = make_executor(spec.run.model_copy(update={"workers": workers, "executor": "local"}))
    try:
        rows = rb.robustness(spec, champ.genome, executor, steps=steps, trials=trials, seed=seed)
    finally:
        executor.close()
    table = Table(title=f"{champion}: robustness over {steps} steps (seed {seed})")
    for col in ("test", "level", "survived", "fraction", "still walking", "mean distance (ul)"):
        table.add_column(col, justify="right")
    for r in rows:
        table.add_row(r.test, f"{r.level:g}", f"{r.survived}/{r.trials}", f"{r.fraction:.2f}", f"{r.walking}/{r.trials}",
                      f"{r.mean_distance:.3f}")
    console.print(table)
    out_dir = out if out is not None else champion.parent
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        csv_path = out_dir / "robustness.csv"
        with open(csv_path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["test", "level", "trials", "survived", "fraction", "mean_distance_ul", "walking"])
            for r in rows:
                w.writerow([r.test, r.level, r.trials, r.survived, r.fraction, r.mean_distance, r.walking])
    except OSError as exc:
        raise BipedgaError(f"{out_dir}: cannot write robustness results: {exc.strerror or exc}") from None
    png = save_figure(robustness_figure(rows, f"{champ.controller}: {champion}", rb.UNITS), out_dir / "robustness.png")
    console.print(f"wrote {csv_path}\nwrote {png}", highlight=False)


def _size(text: str, option: str = "--size") -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise BipedgaError(f"{option} must be WIDTHxHEIGHT, e.g. 640x480, got {text!r}") from None
    return w, h


def run() -> None:
    """Console-script entry point: BipedgaError becomes one line on stderr and exit code 1."""
    # `kill -USR1 PID` prints every thread's stack to stderr: to see where a run that seems stuck is.
    faulthandler.register(signal.SIGUSR1, all_threads=True)
    # SIGTERM (`kill PID`, a batch system's stop) stops a run as Ctrl-C does: the run is marked
    # interrupted and resumable. A job started in the background with `&` ignores SIGINT, so
    # this is how such a run is stopped cleanly.
    signal.signal(signal.SIGTERM, signal.default_int_handler)
    try:
        app()
    except BipedgaError as exc:
        # escaped: an error quotes values from files, which Rich would otherwise read as markup
        err_console.print(f"[bold red]error:[/] {escape(str(exc))}", highlight=False, soft_wrap=True)
        sys.exit(1)
    finally:
        # The command is over and its exit code decided: a signal from here on could only break
        # into the interpreter's own clean-up (and print an "Exception ignored" traceback).
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
        signal.signal(signal.SIGINT, signal.SIG_IGN)


if __name__ == "__main__":
    run()
