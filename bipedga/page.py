"""`bipedga page`: one self-contained HTML page for a run, a sweep, a comparison or a study.

The page holds the report table (with the paper's column), each replicate's outcome class, every
figure `plot` draws (SVG), each champion's gait as a looping WebM video, and the provenance of
each run (resolved spec, science hash, seed, departures from the paper, versions). It opens from
disk with no server and no network: figures and, by default, videos are embedded as data: URIs;
with `media`, the videos go in a folder beside the page instead.

What is slow is cached by content, so that a second page is fast: a champion's video under the
hash of its file and the video settings, a run's figures under the hashes of its files and the
re-run length, each key with the versions of bipedga, PyBullet and matplotlib. The report's re-runs
are not cached: they are also the check that every champion still reproduces its stored fitness.

Run directories are read only through report, compare, plots, replay and sweep's public functions.
"""

from __future__ import annotations

import base64
import functools
import hashlib
import io
import json
import math
import os
import platform
import re
import shutil
import subprocess
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from datetime import datetime, timezone
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

from bipedga import __version__, analysis, sweep_report
from bipedga import compare as cp
from bipedga import sweep as sw
from bipedga.errors import BipedgaError
from bipedga.evolve import EXECUTION_FIELDS
from bipedga.plots import DPI, FIGURES, OUTCOME_COLOURS, compare_figure, plot_run
from bipedga.replay import VideoOptions, fmt, replay
from bipedga.report import PAPER, PAPER_STEPS, RunReport, build_report, default_out, last_fitness
from bipedga.rundir import ReplicateRun, best_replicate, find_replicates
from bipedga.spec import RunSpec, Spec, dump_spec, spec_from_text
from bipedga.sweepfile import show_value

#: The videos: WebM (VP9) plays in every Chromium build (H.264 needs codecs some builds lack) and in
#: Firefox, at about half the size of the replay's H.264 at the same look.
VIDEO_MIME = "video/webm"
VIDEO_FPS = 20.0  # frames per second of playback; at speed 2 a frame every 12 steps of 0.008 s
DEFAULT_VIDEO_STEPS = 1250  # 10 s of the walk, a 5 s loop at speed 2
DEFAULT_VIDEO_SIZE = (320, 240)
DEFAULT_SPEED = 2.0
MAX_VIDEO_SIDE = 1280  # a page shows a video in a card, not full screen
VP9 = ["-c:v", "libvpx-vp9", "-crf", "36", "-b:v", "0", "-deadline", "good", "-cpu-used", "4", "-row-mt", "1", "-an"]
#: Part of every cache key: a change to how a video or a figure is made must not reuse old ones.
CACHE_FORMAT = 1
#: The versions in every cache key (not the platform's: a re-run gives the same bits on any IEEE machine).
KEY_VERSIONS = ("bipedga", "PyBullet", "numpy", "matplotlib", "imageio-ffmpeg")
#: The page (with its media folder) may not grow past this by default: a 12-replicate study of
#: nine arms comes to about 25 MB at the default video settings.
DEFAULT_MAX_MB = 100.0
#: The paper's figure captions, by `plot`'s file stem (FIGURES gives the paper's figure numbers).
CAPTIONS = {
    "fitness": "Best fitness in each generation, one line per replicate, and their mean.",
    "trajectories": "Every champion's waist path seen from above (o completed, X stopped early).",
    "body": "The best champion's body in its start pose, front and side view to scale.",
    "footprints": "Where each foot of the best champion touched down.",
    "footsteps": "The best champion's gait diagram over the steady state and each stance's duration.",
    "phase": "Steady-state phase plots of every joint of the best champion.",
    "motor": "Motor neuron outputs of the best champion's right leg over the steady state.",
}
TAGS = {"P": "readable in the paper", "L": "from the same lab's code", "D": "decoded from garbled glyphs",
        "U": "not in the paper: chosen here"}
_TAG = re.compile(r"^\[([PLDU])\]\s*")


@dataclass(frozen=True)
class PageOptions:
    """How a page is made: the champions' re-run length (None: the paper's 5000, or a sweep's own),
    the videos (video_steps 0: none), where they go, the cache and the size limit."""

    steps: int | None = None
    video_steps: int = DEFAULT_VIDEO_STEPS
    width: int = DEFAULT_VIDEO_SIZE[0]
    height: int = DEFAULT_VIDEO_SIZE[1]
    speed: float = DEFAULT_SPEED
    media: bool = False
    workers: int = 2
    cache: Path | None = None
    max_mb: float = DEFAULT_MAX_MB


@dataclass
class PageStatus:
    """What `progress` receives: units of work done of all, what is being done, and a finished piece for a log."""

    done: int
    total: int
    what: str
    line: str = ""


@dataclass
class PageResult:
    path: Path
    bytes: int  # the page and its media folder
    media: Path | None
    videos: int
    videos_cached: int
    figures_cached: int
    runs: int
    seconds: float


# -- what the directories are ----------------------------------------------------------------------
def _is_run(path: Path) -> bool:
    try:
        find_replicates(path, champions_only=True)
    except BipedgaError:
        return False
    return True


@dataclass
class _Plan:
    kind: str  # "run", "sweep", "comparison" or "study"
    runs: list[Path]
    sweep: Path | None = None
    manifest: dict | None = None
    outcomes: list[sw.ReplicateOutcome] = field(default_factory=list)
    missing: int = 0


def plan(paths: Sequence[Path]) -> _Plan:
    """What the page shows: one run, one sweep (its finished points), or several runs compared (a study:
    a folder of run directories); BipedgaError naming any path that holds none of these."""
    if not paths:
        raise BipedgaError("page needs a run directory, a sweep directory or a folder of runs")
    runs: list[Path] = []
    sweeps: list[Path] = []
    folders = 0
    for p in map(Path, paths):
        if not p.exists():
            raise BipedgaError(f"{p}: no such directory")
        if not p.is_dir():
            raise BipedgaError(f"{p}: not a directory (give a run directory, a sweep directory or a folder of runs)")
        if sw.is_sweep_dir(p):
            sweeps.append(p)
        elif _is_run(p):
            runs.append(p)
        else:
            inside = sorted(c for c in p.iterdir() if c.is_dir() and _is_run(c))
            if not inside:
                raise BipedgaError(f"{p}: no run found (expected {p}/replicate-NN/best.h5 as `bipedga evolve` writes, "
                                   "a sweep's sweep.json, or run directories inside it)")
            runs += inside
            folders += 1
    if sweeps and (len(sweeps) > 1 or runs):
        raise BipedgaError(f"{sweeps[0]}: a sweep's page shows that sweep alone; give its directory by itself")
    if sweeps:
        manifest, outcomes, missing = sweep_report.load_outcomes(sweeps[0])
        done = {p["name"] for p in manifest["points"]
                if sum(o.point == p["name"] for o in outcomes) == p["replicates"]}
        if not done:
            raise BipedgaError(f"{sweeps[0]}: no point of the sweep has finished yet")
        points = [sweeps[0] / p["name"] for p in manifest["points"] if p["name"] in done]
        return _Plan("sweep", points, sweeps[0], manifest, outcomes, missing)
    seen: dict[Path, Path] = {}
    for r in runs:
        if r.resolve() in seen:
            raise BipedgaError(f"{r}: given twice (as {seen[r.resolve()]})")
        seen[r.resolve()] = r
    kind = "run" if len(runs) == 1 else ("study" if folders == 1 and len(paths) == 1 else "comparison")
    return _Plan(kind, runs)


def default_page(paths: Sequence[Path]) -> Path:
    """Where the page goes without --out: page.html in the directory, or in the common parent of several."""
    return default_out([Path(p) for p in paths]) / "page.html"


# -- the cache ---------------------------------------------------------------------------------------
def cache_dir(given: Path | None = None) -> Path:
    """The cache: `given`, else $BIPEDGA_CACHE, else $XDG_CACHE_HOME/bipedga (~/.cache/bipedga)."""
    if given is not None:
        return Path(given)
    if os.environ.get("BIPEDGA_CACHE"):
        return Path(os.environ["BIPEDGA_CACHE"])
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "bipedga"


@functools.cache
def versions() -> dict[str, str]:
    """The versions the page was made with; those of KEY_VERSIONS decide what a re-run, a video or a figure is."""
    import matplotlib
    import numpy

    def of(package: str) -> str:
        try:
            return version(package)
        except PackageNotFoundError:
            return "unknown"

    return {"bipedga": __version__, "PyBullet": of("pybullet"), "numpy": numpy.__version__, "matplotlib": matplotlib.__version__,
            "imageio-ffmpeg": of("imageio-ffmpeg"), "Python": platform.python_version(), "platform": platform.platform()}


def _file_hash(path: Path, h: Any) -> None:
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)


def _key(*parts: Any, files: Sequence[Path] = ()) -> str:
    """A cache key: the parts, the versions that shape the result, and the bytes of the files it is made from."""
    shaping = {k: versions()[k] for k in KEY_VERSIONS}
    h = hashlib.sha256(json.dumps([CACHE_FORMAT, shaping, *parts], sort_keys=True, default=str).encode())
    for path in files:
        _file_hash(path, h)
    return h.hexdigest()[:32]


def _make_dir(path: Path, what: str) -> Path:
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise BipedgaError(f"{path}: cannot create the {what}: {exc.strerror or exc}") from None
    return path


# -- videos ------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class _VideoJob:
    champion: Path
    path: Path  # where the cache keeps it
    run: int
    replicate: int
    label: str


def render_video(champion: str, steps: int, width: int, height: int, speed: float, out: str) -> dict[str, Any]:
    """Film a champion headless as `replay --video` does, as WebM at `out` (written whole or not at all),
    and its frames, steps and stop reason beside it (a picklable task for the workers)."""
    import imageio_ffmpeg

    out_path = Path(out)
    with tempfile.TemporaryDirectory(dir=out_path.parent, prefix=".render-") as tmp:
        mp4 = Path(tmp) / "film.mp4"
        rep = replay(Path(champion), steps=steps, video=VideoOptions(mp4, VIDEO_FPS, speed, width, height))
        webm = Path(tmp) / "film.webm"
        done = subprocess.run([imageio_ffmpeg.get_ffmpeg_exe(), "-y", "-loglevel", "error", "-i", str(mp4), *VP9, str(webm)],
                              capture_output=True, text=True, check=False)
        if done.returncode != 0 or not webm.is_file():
            why = (done.stderr.strip().splitlines() or [f"ffmpeg exit code {done.returncode}"])[-1]
            raise BipedgaError(f"{champion}: cannot encode its video as WebM: {why}")
        meta = {"frames": rep.frames, "steps": rep.result.steps, "asked": steps, "stop_reason": rep.result.stop_name,
                "seconds": rep.result.steps * rep.spec.physics.time_step}
        Path(tmp, "film.json").write_text(json.dumps(meta))
        os.replace(Path(tmp) / "film.json", out_path.with_suffix(".json"))
        os.replace(webm, out_path)  # last: a video in the cache always has its meta beside it
    return meta


def _video_meta(path: Path) -> dict[str, Any]:
    try:
        return json.loads(path.with_suffix(".json").read_text())
    except (OSError, ValueError):
        return {}


# -- tables ------------------------------------------------------------------------------------------
def _cell(value: Any) -> str:
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return fmt(value, ".4g")
    return sweep_report.cell(value) if isinstance(value, list) or value is None else str(value)


def _outcome_colour(name: str) -> str:
    from matplotlib.colors import to_hex

    return to_hex(OUTCOME_COLOURS.get(name, "black"))


def _badge(name: str) -> dict[str, str]:
    return {"name": name, "colour": _outcome_colour(name), "ink": "#000" if name in ("stepper", "airborne") else "#fff"}


def _report_table(rep: RunReport) -> dict[str, Any]:
    """The report's summary table for one run, with the paper's column beside it where the paper ran that controller."""
    paper = PAPER.get(rep.controller)
    header = ["metric", rep.label] + ([f"paper ({rep.controller})"] if paper else [])
    body = [[m, v] + ([paper.get(m, "\u2014")] if paper else []) for m, v in rep.rows()]
    return {"header": header, "rows": body, "paper": bool(paper)}


REPLICATE_COLUMNS = {  # analysis summary key -> column heading, as report.md's replicate table
    "stop_reason": "stop", "final_yaw_rad": "final yaw (rad)", "max_abs_yaw_rad": "max |yaw| (rad)",
    "lateral_drift_ul": "drift (ul)", "phase_difference_rad": "hip phase (rad)", "step_period_s": "step period (s)",
    "step_length_ul": "step length (ul)", "hip_orbit_spread": "orbit spread",
}


def _replicate_row(r: ReplicateRun) -> list[str]:
    s = r.analysis.summary()
    return ([str(r.replicate), str(r.champion.generation), _cell(last_fitness(r)), _cell(r.distance), str(r.steps)]
            + [_cell(s[k]) for k in REPLICATE_COLUMNS])


def _spec_fields(spec: Spec) -> list[dict[str, Any]]:
    """Every spec field that changes results, with its provenance tag, its value here and bipedga's default."""
    ours, default = spec.model_dump(mode="json"), Spec().model_dump(mode="json")
    rows = []
    for section, info in Spec.model_fields.items():
        sub = getattr(spec, section)
        fields = type(sub).model_fields.items() if hasattr(type(sub), "model_fields") else [(None, info)]
        for key, f in fields:
            name = section if key is None else f"{section}.{key}"
            if name == "name" or name in EXECUTION_FIELDS:
                continue
            value = ours[section] if key is None else ours[section][key]
            base = default[section] if key is None else default[section][key]
            description = f.description or ""
            tag = _TAG.match(description)
            text = _TAG.sub("", description)
            rows.append({"field": name, "tag": tag.group(1) if tag else "", "value": _json(value), "default": _json(base),
                         "differs": value != base, "description": text,
                         "summary": text.split(". ")[0].rstrip(".") + "." if text else ""})
    return rows


def _json(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, list):
        return "[" + ", ".join(_json(v) for v in value) + "]"
    return json.dumps(value) if value is None or isinstance(value, bool) else str(value)


def _provenance(run_dir: Path, runs: list[ReplicateRun]) -> dict[str, Any]:
    """The run's spec as stored in RUN_DIR/spec.yaml (else its best champion's), resolved, with its hash,
    seed and the fields where it departs from the paper or goes beyond it."""
    stored = run_dir / "spec.yaml"
    if stored.is_file():
        try:
            text = stored.read_text()
        except OSError as exc:
            raise BipedgaError(f"{stored}: cannot read: {exc.strerror or exc}") from None
        spec, source = spec_from_text(text, source=str(stored)), str(stored)
    else:
        best = best_replicate(runs)
        spec, source = spec_from_text(best.champion.spec_text, source=str(best.champion.path)), f"{best.champion.path} (embedded)"
    fields = _spec_fields(spec)
    return {"source": source, "spec": dump_spec(spec), "hash": spec.science_hash(), "seed": spec.run.seed,
            "name": spec.name, "controller": spec.controller.value, "replicates": spec.run.replicates,
            "generations": spec.ga.generations, "population": spec.ga.population,
            "departures": [f for f in fields if f["tag"] == "P" and f["differs"]],
            "choices": [f for f in fields if f["tag"] in ("L", "D", "U")],
            "fields": fields}


# -- figures -----------------------------------------------------------------------------------------
def _data_uri(mime: str, data: bytes) -> str:
    return f"data:{mime};base64,{base64.b64encode(data).decode('ascii')}"


def _svg(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="svg", bbox_inches="tight")
    return buf.getvalue()


def _run_figures(run_dir: Path, steps: int, cache: Path) -> tuple[list[dict[str, str]], bool]:
    """Every figure `plot` draws for the run (champions re-run for `steps`), as SVG, from the cache when
    its files are unchanged; and whether they came from the cache."""
    files = sorted(p for rep in find_replicates(run_dir, champions_only=True) for p in (rep / "best.h5", rep / "evolution.h5")
                   if p.is_file())
    where = cache / "figures" / _key("figures", steps, [p.relative_to(run_dir).as_posix() for p in files], files=files)
    cached = (where / "figures.json").is_file()
    if not cached:
        _make_dir(where.parent, "figure cache")
        # Drawn in a temporary folder that becomes the entry whole: a page stopped midway leaves none.
        with tempfile.TemporaryDirectory(dir=where.parent, prefix=".plot-", ignore_cleanup_errors=True) as tmp:
            written = plot_run(run_dir, Path(tmp), "svg", steps=steps)
            Path(tmp, "figures.json").write_text(json.dumps([p.name for p in written]))
            try:
                os.replace(tmp, where)
            except OSError:  # another page made them meanwhile
                pass
    figures = []
    for name in json.loads((where / "figures.json").read_text()):
        stem = Path(name).stem
        figures.append({"name": stem, "src": _data_uri("image/svg+xml", (where / name).read_bytes()),
                        "caption": CAPTIONS.get(stem, stem), "paper": FIGURES.get(stem, "")})
    return figures, cached


# -- the page ----------------------------------------------------------------------------------------
def _slug(text: str, taken: set[str]) -> str:
    base = re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-") or "run"
    slug, n = base, 1
    while slug in taken:
        n += 1
        slug = f"{base}-{n}"
    taken.add(slug)
    return slug


def _check(options: PageOptions) -> None:
    if options.steps is not None and options.steps < 1:
        raise BipedgaError(f"--steps must be at least 1, got {options.steps}")
    if options.video_steps < 0:
        raise BipedgaError(f"--video-steps must be 0 (no videos) or more, got {options.video_steps}")
    w, h = options.width, options.height
    if not (16 <= w <= MAX_VIDEO_SIDE and 16 <= h <= MAX_VIDEO_SIDE) or w % 2 or h % 2:
        raise BipedgaError(f"video size {w}x{h}: width and height must be even, at least 16 and at most {MAX_VIDEO_SIDE}")
    if not (options.speed > 0 and math.isfinite(options.speed)):
        raise BipedgaError(f"--speed must be positive, got {options.speed}")
    if not options.max_mb > 0:
        raise BipedgaError(f"--max-mb must be positive, got {options.max_mb}")


def _checked_out(out: Path) -> Path:
    out = Path(out)
    if out.suffix.lower() not in (".html", ".htm"):
        raise BipedgaError(f"{out}: a page must end in .html")
    if out.is_dir():
        raise BipedgaError(f"{out}: is a directory; give the page's file name, e.g. {out / 'page.html'}")
    return out


class _Tally:
    """The page's units of work done (a champion re-run, a run's figures, a champion filmed), told to `progress`."""

    def __init__(self, total: int, progress: Callable[[PageStatus], None] | None) -> None:
        self.status = PageStatus(0, total, "")
        self.progress = progress

    def __call__(self, what: str, advance: int = 0, line: str = "") -> None:
        self.status.done += advance
        self.status.what, self.status.line = what, line
        if self.progress is not None:
            self.progress(self.status)


def _report_run(run_dir: Path, steps: int, tally: _Tally) -> RunReport:
    """The run's report: every champion re-run for `steps` (and checked), one unit of work each."""
    started: list[Path] = []

    def each(rep_dir: Path) -> None:  # called before each replicate is re-run
        tally(f"re-running {rep_dir}", advance=1 if started else 0)
        started.append(rep_dir)

    rep = build_report([run_dir], steps=steps, progress=each)[0]
    n = len(rep.replicates)
    tally(f"re-ran {run_dir}", advance=1, line=f"re-ran the {n} champion{'s' if n != 1 else ''} of {run_dir} for {steps} steps")
    return rep


def _video_jobs(section: dict[str, Any], run: int, options: PageOptions, cache: Path) -> list[_VideoJob]:
    where = _make_dir(cache / "videos", "video cache")
    jobs = []
    for card in section["cards"]:
        key = _key("video", options.video_steps, options.width, options.height, VIDEO_FPS, options.speed, files=[card["champion"]])
        jobs.append(_VideoJob(card["champion"], where / f"{key}.webm", run, card["replicate"],
                              f"{section['dir']} replicate {card['replicate']}"))
    return jobs


def write_page(paths: Sequence[Path], out: Path | None = None, options: PageOptions = PageOptions(),
               progress: Callable[[PageStatus], None] | None = None) -> PageResult:
    """Write the page for `paths` (a run, a sweep, several runs, a folder of runs) to `out`; see the module docstring."""
    from bipedga.executor import make_executor

    t0 = time.perf_counter()
    _check(options)
    out = _checked_out(out if out is not None else default_page(paths))
    the_plan = plan(paths)
    steps = options.steps or (the_plan.manifest["rerun_steps"] if the_plan.manifest else PAPER_STEPS)
    cache = _make_dir(cache_dir(options.cache), "cache directory")
    filming = options.video_steps > 0
    counts = [len(find_replicates(r, champions_only=True)) for r in the_plan.runs]
    tally = _Tally(sum(n + 1 + (n if filming else 0) for n in counts), progress)
    sections: list[dict[str, Any]] = []
    conditions: list[cp.Condition] = []
    jobs: list[_VideoJob] = []
    pending: list[Any] = []  # per job: the workers' batch filming it, or None when the cache has it
    figures_cached = videos_cached = 0
    taken = {"top", "sweep", "comparison", "about"}
    pool = make_executor(RunSpec(workers=options.workers)) if filming else None
    try:
        for i, run_dir in enumerate(the_plan.runs):
            rep = _report_run(run_dir, steps, tally)
            tally(f"drawing the figures of {run_dir}")
            figures, hit = _run_figures(run_dir, steps, cache)
            figures_cached += hit
            tally(f"drew the figures of {run_dir}", advance=1, line=f"figures of {run_dir}" + (" (from the cache)" if hit else ""))
            sections.append(_section(run_dir, rep, figures, taken, the_plan))
            conditions.append(cp.condition_from_runs(rep.name, run_dir, rep.replicates))
            del rep  # a study's trajectories and evolution files need not all be in memory at once
            if filming:
                for job in _video_jobs(sections[-1], i, options, cache):
                    jobs.append(job)
                    # Queued now: the workers film while this process re-runs the next run's champions.
                    pending.append(None if job.path.is_file() else pool.submit(
                        render_video, [(str(job.champion), options.video_steps, options.width, options.height, options.speed,
                                        str(job.path))]))
        for job, batch in zip(jobs, pending):
            tally(f"filming {job.label}")
            if batch is None:
                videos_cached += 1
            else:
                batch.result()
            tally(f"filmed {job.label}", advance=1, line=f"video of {job.label}" + (" (from the cache)" if batch is None else ""))
    finally:
        if pool is not None:
            pool.close()
    for job in jobs:
        card = next(c for c in sections[job.run]["cards"] if c["replicate"] == job.replicate)
        card["video"], card["video_meta"] = job.path, _video_meta(job.path)
    context = _context(the_plan, sections, conditions, steps, options, out)
    written = _write(out, context, sections, options)
    return PageResult(out, written, _media_dir(out) if options.media and jobs else None, len(jobs),
                      videos_cached, figures_cached, len(sections), time.perf_counter() - t0)


def _section(run_dir: Path, rep: RunReport, figures: list[dict[str, str]], taken: set[str], the_plan: _Plan) -> dict[str, Any]:
    """One run's part of the page: its tables, champions, figures and provenance."""
    anchor = _slug(("point-" + run_dir.name) if the_plan.sweep else rep.name, taken)
    cards = []
    for r in rep.replicates:
        cls = analysis.outcome(r.analysis)
        cards.append({"replicate": r.replicate, "anchor": f"{anchor}-replicate-{r.replicate:02d}", "outcome": _badge(cls),
                      "champion": r.directory / "best.h5", "fitness": r.champion.fitness, "generation": r.champion.generation,
                      "distance": r.distance, "steps": r.steps, "stop": r.stop_reason, "seed": r.champion.seed,
                      "stable": r.analysis.stable, "why": "; ".join(r.analysis.unstable_because),
                      "video": None, "video_meta": {}, "src": None,
                      "generations": r.evolution.generations if r.evolution is not None else None})
    classes = [c["outcome"]["name"] for c in cards]
    return {"anchor": anchor, "title": rep.label, "dir": str(run_dir), "name": rep.name, "controller": rep.controller,
            "report": _report_table(rep), "cards": cards,
            "classes": {k: classes.count(k) for k in analysis.OUTCOMES if k in classes},
            "replicate_header": ["replicate", "found in generation", "best fitness, last generation (ul)", "re-run distance (ul)",
                                 "re-run steps"] + list(REPLICATE_COLUMNS.values()),
            "replicate_rows": [[_badge(analysis.outcome(r.analysis))] + _replicate_row(r) for r in rep.replicates],
            "figures": figures, "evolved": all(r.evolution is not None for r in rep.replicates),
            "provenance": _provenance(run_dir, rep.replicates), "steps": rep.steps}


def _context(the_plan: _Plan, sections: list[dict], conditions: list[cp.Condition], steps: int,
             options: PageOptions, out: Path) -> dict[str, Any]:
    """Everything the template shows besides the run sections: the sweep's grid, the comparison, the versions."""
    names = [c.name for c in conditions]
    for c, s in zip(conditions, sections):  # two runs of one spec name are told apart by their folders, as compare does
        if names.count(c.name) > 1:
            c.name = f"{c.name} ({c.run_dir.name})"
        s["condition"] = c.name
    context: dict[str, Any] = {"kind": the_plan.kind, "steps": steps, "versions": versions(),
                               "champions": sum(len(s["cards"]) for s in sections),
                               "made": datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
                               "inputs": [str(p) for p in (the_plan.runs if the_plan.sweep is None else [the_plan.sweep])],
                               "video": {"steps": options.video_steps, "size": f"{options.width}x{options.height}",
                                         "speed": options.speed, "fps": VIDEO_FPS, "media": options.media},
                               "sweep": None, "comparison": None, "outcomes": [_badge(k) for k in analysis.OUTCOMES]}
    if the_plan.kind == "run":
        context["title"] = f"{sections[0]['title']}: {sections[0]['dir']}"
    elif the_plan.sweep is not None:
        context["title"] = f"sweep: {the_plan.sweep}"
        context["sweep"] = _sweep_context(the_plan, sections)
    else:
        context["title"] = (f"study: {Path(context['inputs'][0]).parent}" if the_plan.kind == "study"
                            else "comparison: " + ", ".join(s["name"] for s in sections))
        context["comparison"] = _comparison_context(conditions, sections, steps)
    context["title"] = "bipedga " + context["title"]
    return context


def _sweep_context(the_plan: _Plan, sections: list[dict]) -> dict[str, Any]:
    """The sweep's table of points (counts of each outcome class, each point linked to its section),
    a cross table of the classes for a two-field grid, and its figure."""
    manifest, outcomes = the_plan.manifest, the_plan.outcomes
    fields, points = manifest["fields"], manifest["points"]
    anchors = {Path(s["dir"]).name: s["anchor"] for s in sections}
    header, rows = sweep_report.point_rows(fields, points, outcomes)
    k = len(fields)
    table = []
    for p, row in zip(points, rows):
        mine = [o.outcome for o in outcomes if o.point == p["name"]]
        table.append({"anchor": anchors.get(p["name"]), "name": p["name"], "values": [show_value(v) for v in row[:k]],
                      "classes": [(_badge(c), mine.count(c)) for c in analysis.OUTCOMES if c in mine],
                      "numbers": [sweep_report.cell(v) for v in row[k:]], "missing": p["replicates"] - len(mine)})
    cross = None
    if len(fields) == 2 and not any("set" in p for p in points):
        rows_v = list(dict.fromkeys(show_value(p["values"][fields[0]]) for p in points))
        cols_v = list(dict.fromkeys(show_value(p["values"][fields[1]]) for p in points))
        grid = {(show_value(p["values"][fields[0]]), show_value(p["values"][fields[1]])): t for p, t in zip(points, table)}
        cross = {"rows": rows_v, "cols": cols_v, "cells": [[grid.get((r, c)) for c in cols_v] for r in rows_v]}
    with tempfile.TemporaryDirectory(prefix="bipedga-page-") as tmp:
        figure = sweep_report.write_figure(Path(tmp), manifest, outcomes).read_bytes()
    # Shown at the size it was drawn for: a PNG at DPI pixels per inch, a screen at 96 (CSS px).
    width = int.from_bytes(figure[16:20], "big") * 96 // DPI
    return {"dir": str(the_plan.sweep), "fields": fields, "rerun_steps": manifest["rerun_steps"],
            "header": [sweep_report.RICH_HEADERS.get(h, h) for h in header[k:]], "table": table, "cross": cross, "missing": the_plan.missing,
            "figure": _data_uri("image/png", figure), "figure_width": width,
            "replicates": sum(p["replicates"] for p in points)}


def _comparison_context(conditions: list[cp.Condition], sections: list[dict], steps: int) -> dict[str, Any]:
    """Mann-Whitney U and effect sizes for every pair of runs on every metric, the box plots, and every run's report column."""
    tests = cp.compare(conditions)
    metrics = [row[0] for row in sections[0]["report"]["rows"]]
    combined = {"header": ["metric"] + [s["condition"] for s in sections],
                "rows": [[m] + [s["report"]["rows"][i][1] for s in sections] for i, m in enumerate(metrics)]}
    return {"summary_header": ["condition", "replicates", "stable walkers"] + [f"median {cp.METRICS[m][0]}" for m in cp.METRICS],
            "summary": cp.summary_rows(conditions), "tests_header": cp.HEADER, "tests": cp.table_rows(tests),
            "figure": _data_uri("image/svg+xml", _svg(compare_figure(conditions, cp.METRICS))), "combined": combined,
            "anchors": {s["condition"]: s["anchor"] for s in sections},
            "classes": {s["condition"]: [(_badge(k), n) for k, n in s["classes"].items()] for s in sections}}


def _media_dir(out: Path) -> Path:
    return out.with_name(out.stem + "_media")


def _write(out: Path, context: dict[str, Any], sections: list[dict], options: PageOptions) -> int:
    """Render the template, embedding the videos (or copying them beside the page), refuse a page over
    the size limit, and write it whole; returns the bytes written (page and media)."""
    media = _media_dir(out)
    copies: list[tuple[Path, Path]] = []
    for s in sections:
        for c in s["cards"]:
            if c["video"] is None:
                continue
            if options.media:
                name = f"{c['anchor']}.webm"
                copies.append((c["video"], media / name))
                c["src"] = f"{media.name}/{name}"
            else:
                c["src"] = _data_uri(VIDEO_MIME, c["video"].read_bytes())
    text = _template().render(sections=sections, tags=TAGS, **context)
    size = len(text.encode()) + sum(src.stat().st_size for src, _ in copies)
    if size > options.max_mb * 1e6:
        raise BipedgaError(f"{out}: the page would be {size / 1e6:.1f} MB, over the limit of {options.max_mb:g} MB (--max-mb); "
                           "film fewer steps (--video-steps), smaller (--video-size) or not at all (--video-steps 0)")
    _make_dir(out.parent if str(out.parent) else Path("."), "page's directory")
    try:
        if copies:
            _make_dir(media, "page's media folder")
            keep = {dst.name for _, dst in copies}
            for old in media.glob("*.webm"):  # videos of an earlier page of this name that this one no longer shows
                if old.name not in keep:
                    old.unlink()
            for src, dst in copies:
                shutil.copyfile(src, dst)
        tmp = out.with_name(f".{out.name}.tmp")
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, out)
    except OSError as exc:
        raise BipedgaError(f"{out}: cannot write the page: {exc.strerror or exc}") from None
    return size


def _template():
    from jinja2 import Environment, PackageLoader, StrictUndefined

    env = Environment(loader=PackageLoader("bipedga", "templates"), autoescape=True, undefined=StrictUndefined,
                      trim_blocks=True, lstrip_blocks=True)
    env.filters["num"] = lambda v, spec=".3f": fmt(v, spec)
    env.filters["mb"] = lambda n: f"{n / 1e6:.1f} MB"
    return env.get_template("page.html.j2")


def summary(result: PageResult) -> str:
    """The line the CLI prints: where the page is, its size, and what came from the cache."""
    media = f" and {result.media}/" if result.media is not None else ""
    films = (f"; {result.videos} videos, {result.videos_cached} from the cache" if result.videos else "; no videos")
    return (f"wrote {result.path}{media} ({result.bytes / 1e6:.1f} MB: {result.runs} run{'s' if result.runs != 1 else ''}"
            f"{films}; figures of {result.figures_cached} of {result.runs} from the cache) in {result.seconds:.0f} s")
