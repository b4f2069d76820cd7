"""Running the installed `bipedga` as a user would, and the one-line refusal every bad input must get."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

TIMEOUT = 120


def run_cli(exe: Path, *args: object, cwd: Path | None = None, timeout: float = TIMEOUT) -> subprocess.CompletedProcess:
    env = dict(os.environ, COLUMNS="200", NO_COLOR="1")
    return subprocess.run([str(exe), *map(str, args)], check=False, capture_output=True, text=True, timeout=timeout,
                          cwd=cwd, env=env)


def refused(res: subprocess.CompletedProcess, *words: object) -> str:
    """Exit 1 after exactly one line, 'error: ...', holding every word, and no traceback."""
    lines = [ln for ln in res.stderr.splitlines() if ln.strip() and not ln.startswith("pybullet build time:")]
    assert res.returncode == 1, (res.returncode, res.stdout, res.stderr)
    assert "Traceback" not in res.stderr + res.stdout, res.stderr
    assert len(lines) == 1 and lines[0].startswith("error: "), res.stderr
    for w in words:
        assert str(w) in lines[0], (w, lines[0])
    return lines[0]
