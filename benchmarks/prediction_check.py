"""Check the benchmark's cost model against a real run's wall time, while that run is going.

    python -m benchmarks.prediction_check RUN_DIR STARTED BENCH_JSON

paper_table_hours (benchmarks/throughput.py) predicts a run's wall time as the sum over its
replicates' generations of (serial s + that generation's simulated steps x wall s per step), both
measured by the benchmark on 2 workers with replicates evolving at once. This script applies the same
model (throughput.run_seconds) to the generations RUN_DIR's replicates have completed so far (their
evolution files: the steps each generation simulated, throughput.reference_steps) and sets it beside the wall time since
STARTED (the run's start, UTC, e.g. 2026-12-22T07:05:00Z), so the model is tested on a run it was not
fitted on. Run it while the run is going or right after it stops; only completed generations count
(a generation in flight in each replicate is the error, a few seconds).
"""

from __future__ import annotations

import argparse
import json
from datetime import datetime, timezone
from pathlib import Path

from benchmarks.throughput import reference_steps, run_seconds


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("started", help="when the run started, UTC (ISO 8601, e.g. 2026-12-22T07:05:00Z)")
    ap.add_argument("bench_json", type=Path, help="the output of benchmarks/throughput.py --json")
    ap.add_argument("--until", help="when the window ends, UTC (default: now); the generations counted are those "
                                    "complete when this runs, so run it at that moment or on a stopped run")
    args = ap.parse_args()
    bench = json.loads(args.bench_json.read_text())
    t0 = datetime.fromisoformat(args.started.replace("Z", "+00:00"))
    t1 = datetime.fromisoformat(args.until.replace("Z", "+00:00")) if args.until else datetime.now(timezone.utc)
    measured = (t1 - t0).total_seconds()
    reps, _ = reference_steps(args.run_dir)  # each replicate's steps per completed generation
    predicted = sum(run_seconds(rep, bench["serial_s_per_generation"], bench["paper_table_s_per_million_steps"] / 1e6)
                    for rep in reps)
    generations, steps = sum(map(len, reps)), int(sum(map(sum, reps)))
    print(json.dumps({"run_dir": str(args.run_dir), "replicate_generations": generations, "steps": steps,
                      "measured_s": measured, "predicted_s": predicted, "predicted_over_measured": predicted / measured,
                      "measured_us_per_step": measured / steps * 1e6}))


if __name__ == "__main__":
    main()
