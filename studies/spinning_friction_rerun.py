"""Diagnostic (issue 13, results/README.md section 6): re-run champions for 5000 steps with torsional
(spinning) friction between the feet and the ground (physics.spinning_friction; PyBullet's default
and bipedga's is 0), and print how each re-run ends, the waist's forward position at its end, and
how far the waist has turned at steps 1000, 2000 and 4000 and at the end.

    .venv/bin/python -m studies.spinning_friction_rerun results/decoupled/replicate-0{0,1,2}/best.h5

A foot on the ground touches it at one contact point in most steps (replicate 1's champion, every
50th step of 2000, both feet: 47 of 52 foot samples in contact had one point, 5 had two), so at 0
nothing but the other foot resists the stance foot's turn about the vertical.
"""

from __future__ import annotations

import sys

import numpy as np
import yaml

from bipedga import episode
from bipedga.spec import parse_spec, with_legacy_fields
from bipedga.store import STOP_REASON_NAMES, read_champion

VALUES = (0.0, 0.02, 0.05, 0.2)

for path in sys.argv[1:]:
    champ = read_champion(path, with_trajectory=False)
    for spin in VALUES:
        data = with_legacy_fields(yaml.safe_load(champ.spec_text))
        data["episode"]["steps"] = 5000
        data["physics"]["spinning_friction"] = spin
        r = episode.evaluate(parse_spec(data), champ.genome, record=True)
        yaw = r.trajectory["yaw"] - r.trajectory["yaw"][0]
        marks = [t for t in (999, 1999, 3999) if t < r.steps]
        print(f"{path}  spin {spin:<5} {STOP_REASON_NAMES[r.stop_reason]:>9} at {r.steps:4d}  "
              f"x {r.trajectory['waist_position'][-1][0]:6.2f}  yaw {np.round(yaw[marks], 2)} end {yaw[-1]:+.2f}")
