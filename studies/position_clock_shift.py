"""Does a global-sensing gait end because its positions leave the range the evaluation showed? (issue 13)

    .venv/bin/python -m studies.position_clock_shift CHAMPION.h5_OR_RUN_DIR... [--from-step 2000] [--steps 5000] [--csv OUT.csv]

studies/position_input_scaling.py scales the WP and FP inputs and finds the gaits tuned to them. This asks the
question the late loss poses: past step --from-step (the evaluation's end by default), each
champion's networks are fed WP and FP shifted back by the waist's travel since that step. WP
then reads what it read at that step for ever after, and FP - WP (the foot's place relative to
the waist, the phase signal the paper meant them for) is untouched. If a gait that stops after
the evaluation walks on under the shift, what ended it is the positions running past the range
selection saw, a clock, not the body. Each champion is run twice through the reference Python
loop (bipedga/reference.py, the compiled loop's oracle, bit for bit): as stored, and shifted.
"""

from __future__ import annotations

import argparse

import numpy as np

from bipedga import reference as loop_oracle  # the reference loop, whose inputs pass through InputBuffer.fill
from studies.position_input_scaling import global_sensing_champions  # the global-sensing champion finder
from studies.walker_check import check, stream_csv  # the independent walker test and CSV printer

COLUMNS = ["champion", "inputs", "stop", "steps", "waist_travel", "walks"]


class ShiftedPositions:
    """Wraps InputBuffer.fill: from call `start` on, WP and FP lose the waist's travel since then."""

    def __init__(self, start: int) -> None:
        self.start, self.calls, self.wp_at_start = start, 0, None
        self.original = loop_oracle.InputBuffer.fill

    def __enter__(self):
        shifter = self

        def fill(buf, angles, touch, wo=0.0, wp=0.0, fp=None):
            if shifter.calls == shifter.start:
                shifter.wp_at_start = wp
            shifter.calls += 1
            if shifter.wp_at_start is not None and fp is not None:
                drift = wp - shifter.wp_at_start
                wp, fp = wp - drift, np.asarray(fp) - drift
            return shifter.original(buf, angles, touch, wo, wp, fp)

        loop_oracle.InputBuffer.fill = fill
        return self

    def __exit__(self, *exc) -> None:
        loop_oracle.InputBuffer.fill = self.original


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("paths", nargs="+")
    ap.add_argument("--from-step", type=int, default=None, help="first step whose positions are shifted (default: the spec's episode.steps)")
    ap.add_argument("--steps", type=int, default=5000)
    ap.add_argument("--csv")
    args = ap.parse_args()
    stream_csv(shifted_runs(args.paths, args.from_step, args.steps), COLUMNS, args.csv)


def shifted_runs(paths: list[str], from_step: int | None, steps: int):
    """Each global-sensing champion re-run as stored and with its positions shifted, one row each."""
    for path, champ, spec in global_sensing_champions(paths):
        start = (spec.episode.steps if from_step is None else from_step) - spec.episode.initial_command_steps
        for label in ("as stored", f"shifted from step {start + spec.episode.initial_command_steps}"):
            if label == "as stored":
                r = loop_oracle.evaluate(spec, champ.genome, record=True, steps=steps)
            else:
                with ShiftedPositions(start):
                    r = loop_oracle.evaluate(spec, champ.genome, record=True, steps=steps)
            travel = float(r.trajectory["waist_position"][-1, 0] - r.trajectory["waist_position"][0, 0])
            yield {"champion": str(path), "inputs": label, "stop": r.stop_name, "steps": int(r.steps),
                   "waist_travel": round(travel, 2), "walks": check(r.trajectory, r.stop_name, steps)[0]}

if __name__ == "__main__":
    main()
