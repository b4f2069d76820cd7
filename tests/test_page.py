"""`bipedga page` as a user sees it: pages for a champion-only run (results/decoupled), a sweep and a
comparison (a study: a folder of runs), each opened from disk in headless Chromium (Debian's
`chromium`, driven by Playwright): the tables, every figure and every video load, nothing is
logged as an error and nothing is fetched but the page and its media folder. A screenshot of each
is kept (in $BIPEDGA_SCREENSHOTS if set). Bad input gets one line and exit 1.

Where no Chromium or Playwright can be had, the browser checks are skipped with a warning (the pages
are still made and checked as files). Videos are short and small here; `bipedga page` defaults
to 1250-step 320x240 loops.
"""

from __future__ import annotations

import os
import re
import shutil
import sys
import warnings
from pathlib import Path

import pytest

from bipedga import page as pg
from bipedga.errors import BipedgaError
from bipedga.executor import InlineExecutor
from bipedga.sweepfile import load_sweep

#: Test-sized videos: 60 steps at speed 2 and 20 frames/s is 5 frames of 160x120.
SMALL = dict(video_steps=60, width=160, height=120, workers=0)


def _chromium() -> str | None:
    """Debian's Chromium binary (its /usr/bin/chromium is a shell wrapper), or another on PATH."""
    for candidate in (os.environ.get("BIPEDGA_CHROMIUM"), "/usr/lib/chromium/chromium",
                      *(shutil.which(n) for n in ("chromium", "chromium-browser", "google-chrome"))):
        if candidate and Path(candidate).is_file() and os.access(candidate, os.X_OK):
            return candidate
    return None


def _skip(why: str) -> None:
    # A warning as well as the skip: the summary must say the pages were not seen in a browser.
    warnings.warn(f"the page's browser checks are skipped: {why}", UserWarning, stacklevel=2)
    pytest.skip(why)


@pytest.fixture(scope="module")
def browser():
    """Headless Chromium, or a skip with a warning where it cannot be had."""
    try:
        from playwright.sync_api import Error, sync_playwright
    except ImportError:
        _skip("Playwright is not installed (pip install playwright; `make install` does)")
    exe = _chromium()
    if exe is None:
        _skip("no Chromium (apt-get install chromium; .ci/run does)")
    with sync_playwright() as p:
        try:  # as root (CI, this machine) Chromium's sandbox cannot start
            b = p.chromium.launch(executable_path=exe, args=["--no-sandbox"] if os.geteuid() == 0 else [])
        except Error as exc:
            _skip(f"Chromium at {exe} does not start: {str(exc).splitlines()[0]}")
        yield b
        b.close()


@pytest.fixture(scope="module")
def shots(tmp_path_factory) -> Path:
    where = os.environ.get("BIPEDGA_SCREENSHOTS")
    path = Path(where) if where else tmp_path_factory.mktemp("screenshots")
    path.mkdir(parents=True, exist_ok=True)
    return path


@pytest.fixture(scope="module")
def cache(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("cache")


def look(browser, page_path: Path, shot: Path) -> dict:
    """Open the page from disk, offline, wait for every image and video, and report what the browser saw."""
    context = browser.new_context(viewport={"width": 1280, "height": 900}, offline=True)
    tab = context.new_page()
    errors: list[str] = []
    requests: list[str] = []
    tab.on("console", lambda m: errors.append(f"console: {m.text}") if m.type == "error" else None)
    tab.on("pageerror", lambda e: errors.append(f"page error: {e}"))
    tab.on("requestfailed", lambda r: errors.append(f"failed: {r.url[:120]}"))
    tab.on("request", lambda r: requests.append(r.url))
    # `loadeddata` fires when a video first reaches readyState 2 (HAVE_CURRENT_DATA: a frame is decoded,
    # the video shows, not a blank box). Kept, since a looping clip drops back to 1 each time it seeks to its start.
    tab.add_init_script("window.__framed = new WeakSet();"
                        "document.addEventListener('loadeddata', e => window.__framed.add(e.target), true);")
    tab.goto(page_path.resolve().as_uri(), wait_until="load")
    tab.wait_for_function("() => [...document.images].every(i => i.complete)", timeout=60_000)
    tab.wait_for_function("() => [...document.querySelectorAll('video')].every(v => window.__framed.has(v) || v.error)",
                          timeout=60_000)
    seen = tab.evaluate("""() => ({
        images: [...document.images].map(i => ({alt: i.alt, width: i.naturalWidth})),
        videos: [...document.querySelectorAll('video')].map(v => ({framed: window.__framed.has(v), width: v.videoWidth,
                                                                   error: v.error && v.error.message, loop: v.loop})),
        tables: document.querySelectorAll('table').length,
        sections: [...document.querySelectorAll('section.part')].map(s => s.id),
        links: [...document.querySelectorAll('a[href^="#"]')].map(a => a.getAttribute('href').slice(1)),
        ids: [...document.querySelectorAll('[id]')].map(e => e.id),
        text: document.body.innerText})""")
    # The whole page where someone will look at it ($BIPEDGA_SCREENSHOTS), else the first screen (quicker).
    tab.screenshot(path=str(shot), full_page=bool(os.environ.get("BIPEDGA_SCREENSHOTS")))
    context.close()
    seen["errors"], seen["requests"] = errors, requests
    return seen


def assert_loaded(seen: dict, page_path: Path, videos: int, images: int) -> None:
    """Every image decoded, every video playable, no error, and no request but the page and its own media."""
    assert seen["errors"] == []
    assert len(seen["images"]) == images and all(i["width"] > 0 for i in seen["images"]), seen["images"]
    assert len(seen["videos"]) == videos, seen["videos"]
    assert all(v["framed"] and v["width"] > 0 and v["error"] is None and v["loop"] for v in seen["videos"]), seen["videos"]
    allowed = (page_path.resolve().as_uri(), page_path.resolve().parent.as_uri() + f"/{page_path.stem}_media/")
    assert all(u.startswith("data:") or u == allowed[0] or u.startswith(allowed[1]) for u in seen["requests"]), seen["requests"]
    assert set(seen["links"]) <= set(seen["ids"]), set(seen["links"]) - set(seen["ids"])  # every link inside lands


def only_page(out: Path, media: bool = False) -> None:
    """The page is one file, plus at most its media folder."""
    beside = {p.name for p in out.parent.iterdir()}
    assert beside == ({out.name, f"{out.stem}_media"} if media else {out.name}), beside


# -- the pages ------------------------------------------------------------------------------------------
def test_the_page_of_a_champion_only_run_and_a_second_from_the_cache(repo, tmp_path, cache, browser, shots):
    out = tmp_path / "decoupled" / "page.html"
    # 2000 steps, the stored evaluation: its re-run is the bit-for-bit check itself.
    options = pg.PageOptions(steps=2000, cache=cache, **SMALL)
    first = pg.write_page([repo / "results/decoupled"], out, options)
    assert (first.videos, first.videos_cached, first.figures_cached, first.media) == (6, 0, 0, None)
    only_page(out)
    text = out.read_text()
    assert text.count("<video ") == 6 and "data:video/webm;base64," in text
    assert "paper (decoupled)" in text and "Departures from the paper" in text
    again = pg.write_page([repo / "results/decoupled"], out, options)
    assert (again.videos_cached, again.figures_cached) == (6, 1) and again.seconds < first.seconds

    seen = look(browser, out, shots / "decoupled.png")
    # champion files only: every figure but the fitness curves (no evolution files)
    assert_loaded(seen, out, videos=6, images=6)
    assert seen["sections"] == ["decoupled", "about"]
    body = seen["text"]
    for words in ("stable walkers", "paper (decoupled)", "replicate 5", "science hash", "2003", "PyBullet",
                  "trajectories", "phase", "No fitness curves"):
        assert words in body, words
    assert len(re.findall(r"replicate \d: (walker|stepper|faller|stander|twister|airborne|unstable)", body)) == 6


@pytest.fixture(scope="module")
def sweep_dir(tmp_path_factory, repo) -> Path:
    from bipedga import sweep as sw

    out = tmp_path_factory.mktemp("sweep") / "tiny"
    plan = load_sweep(repo / "experiments/sweeps/tiny_max_torque.yaml", execution={"workers": 0})
    sw.prepare_out_dir(plan, out, overwrite=False, resume=False)
    sw.run_sweep(plan, out, InlineExecutor())
    return out


def test_the_page_of_a_sweep_links_each_grid_point_to_its_section(sweep_dir, tmp_path, cache, browser, shots):
    out = tmp_path / "sweep.html"
    result = pg.write_page([sweep_dir], out, pg.PageOptions(cache=cache, media=True, **SMALL))
    assert result.media == tmp_path / "sweep_media" and len(list(result.media.glob("*.webm"))) == 2
    only_page(out, media=True)
    seen = look(browser, out, shots / "sweep.png")
    # the sweep's figure, then per point (evolution files here): 7 figures
    assert_loaded(seen, out, videos=2, images=1 + 2 * 7)
    assert seen["sections"] == ["sweep", "point-actuator-max-torque-30", "point-actuator-max-torque-45", "about"]
    assert {"point-actuator-max-torque-30", "point-actuator-max-torque-45"} <= set(seen["links"])
    assert "re-run for 400 steps" in seen["text"] and "fitness" in seen["text"]


@pytest.fixture(scope="module")
def study(tmp_path_factory, sweep_dir) -> Path:
    """A folder of two runs: copies of the sweep's two points (ordinary run directories), so that their
    figures and videos, cached by content, are those of the sweep's page."""
    root = tmp_path_factory.mktemp("study")
    for point in ("actuator.max_torque=30", "actuator.max_torque=45"):
        shutil.copytree(sweep_dir / point, root / point.replace("actuator.max_torque=", "torque-"))
    return root


def test_the_page_of_a_comparison_shows_the_statistics_and_box_plots(study, tmp_path, cache, browser, shots):
    out = tmp_path / "study.html"
    result = pg.write_page([study], out, pg.PageOptions(steps=400, cache=cache, **SMALL))
    assert result.runs == 2 and result.videos == 2
    seen = look(browser, out, shots / "comparison.png")
    # the box plots, then 7 figures per run (evolution files here: the fitness curves too)
    assert_loaded(seen, out, videos=2, images=1 + 2 * 7)
    assert seen["sections"] == ["comparison", "tiny-sweep-actuator-max-torque-30", "tiny-sweep-actuator-max-torque-45", "about"]
    for words in ("Mann-Whitney U", "effect r", "median re-run distance (ul)", "tiny-sweep [actuator.max_torque=45]"):
        assert words in seen["text"], words
    # the same two runs given one by one make the same page, called a comparison
    assert pg.plan([study / "torque-30", study / "torque-45"]).kind == "comparison"
    assert pg.plan([study]).kind == "study"


# -- limits and bad input --------------------------------------------------------------------------------
def test_a_page_over_the_size_limit_is_refused_and_nothing_is_written(study, tmp_path, cache):
    out = tmp_path / "big.html"
    with pytest.raises(BipedgaError, match=r"big.html: the page would be .* MB, over the limit of 0.01 MB \(--max-mb\)"):
        pg.write_page([study / "torque-30"], out, pg.PageOptions(steps=400, cache=cache, max_mb=0.01, **SMALL))
    assert not out.exists()


def one_error_line(capsys, monkeypatch, *args) -> str:
    """What `bipedga page ARGS` prints on stderr, as the console script runs it: one line, exit code 1."""
    from bipedga import cli

    monkeypatch.setattr(sys, "argv", ["bipedga", "page", *map(str, args)])
    monkeypatch.setattr(cli.faulthandler, "register", lambda *a, **k: None)  # pytest's captured stderr has no file descriptor
    with pytest.raises(SystemExit) as exc:
        cli.run()
    err = capsys.readouterr().err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert exc.value.code == 1 and len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


def test_a_directory_with_no_run_and_a_missing_path_are_one_line_errors(capsys, monkeypatch, tmp_path):
    (tmp_path / "empty").mkdir()
    (tmp_path / "empty" / "notes.txt").write_text("no run here")
    line = one_error_line(capsys, monkeypatch, tmp_path / "empty", "--out", tmp_path / "p.html")
    assert line.startswith(f"error: {tmp_path / 'empty'}: no run found")
    assert one_error_line(capsys, monkeypatch, tmp_path / "missing") == f"error: {tmp_path / 'missing'}: no such directory"
    assert one_error_line(capsys, monkeypatch, tmp_path, "--video-size", "big").startswith("error: --video-size must be WIDTHxHEIGHT")
    assert not (tmp_path / "p.html").exists()


@pytest.mark.parametrize("options, words", [
    (dict(video_steps=-1), "--video-steps"), (dict(width=15), "video size 15x120"), (dict(speed=0), "--speed"),
    (dict(steps=0), "--steps"),
])
def test_bad_options_are_refused_before_anything_runs(tmp_path, options, words):
    with pytest.raises(BipedgaError, match=re.escape(words)):
        pg.write_page([tmp_path / "missing"], tmp_path / "p.html", pg.PageOptions(**{**SMALL, **options}))


def test_the_browser_check_sees_a_broken_video_a_missing_image_and_a_request(browser, tmp_path):
    """The check above is not vacuous: what a broken page would show fails it."""
    bad = tmp_path / "bad.html"
    bad.write_text('<!doctype html><html><head><link rel="icon" href="data:,"></head><body>'
                   '<video src="data:video/webm;base64,AAAA" muted></video><img src="missing.png" alt="missing">'
                   '<img src="http://127.0.0.1:9/x.png" alt="remote"></body></html>')
    seen = look(browser, bad, tmp_path / "bad.png")
    assert [v["framed"] for v in seen["videos"]] == [False] and seen["videos"][0]["error"]
    assert [i["width"] for i in seen["images"]] == [0, 0]
    assert any("127.0.0.1" in u for u in seen["requests"]) and seen["errors"]
    with pytest.raises(AssertionError):
        assert_loaded(seen, bad, videos=1, images=2)
