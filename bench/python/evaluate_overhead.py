#!/usr/bin/python3
"""What a trial costs through Python's Problem.evaluate against the same trial in a CLI stage.

    PYTHONPATH=build/release/python bench/python/evaluate_overhead.py [--repeats 5]
        [--spec SPEC ...] [--cli build/release/bin/simtune]

For each spec (default: bench/python/lti_random_100.yaml, 400-tick episodes, and
lti_random_100_long.yaml, 40,000-tick episodes), each repeat runs its tune stage with
``simtune run --jobs 1`` (100 random-search trials on two first-order loops), then evaluates the same 100 points, read from that run's journal, with
``Problem.evaluate`` into a problem journal, one call per point from a Python loop. It reports
per trial: the CLI's stage time (the tune stage's wall_seconds in summary.json over its trials:
episode, optimiser, journal) and the Python loop's (time.perf_counter around the loop over its
calls: episode, journal, the binding and the Python around it), the medians over the repeats and
their ratio; and the whole process times (`simtune run` against load_spec + problem + the loop).
A benchmark, not a test: the numbers depend on the machine and its load (docs/performance.md).
"""

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import simtune

ROOT = Path(__file__).resolve().parents[2]


def measure(spec_file: str, cli: str, repeats: int) -> None:
    cli_trial, py_trial, cli_process, py_process = [], [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(repeats):
            run_dir = Path(tmp) / f"cli{k}"
            t0 = time.perf_counter()
            subprocess.run([cli, "run", spec_file, "--out", str(run_dir), "--jobs", "1"],
                           check=True, capture_output=True)
            cli_process.append(time.perf_counter() - t0)
            summary = json.loads((run_dir / "summary.json").read_text())
            stage = summary["stages"][0]
            trials = [r for r in simtune.open_run(run_dir).trial_records() if r["stage"] == "tune"]
            cli_trial.append(stage["wall_seconds"] / len(trials))

            t0 = time.perf_counter()
            spec = simtune.load_spec(spec_file)
            problem = spec.problem(out=Path(tmp) / f"py{k}")
            points = [[r["parameters"][n] for n in problem.names] for r in trials]
            t1 = time.perf_counter()
            costs = [problem.evaluate(x).cost for x in points]
            t2 = time.perf_counter()
            py_trial.append((t2 - t1) / len(points))
            py_process.append(t2 - t0)
            assert costs == [r["cost"] for r in trials], "Python and the CLI disagree"
            del problem
            shutil.rmtree(run_dir)

    def ms(v):
        return f"{1e3 * v:.3f} ms"

    c, p = statistics.median(cli_trial), statistics.median(py_trial)
    print(f"{Path(spec_file).name}: {len(trials)} trials per repeat, {repeats} repeats, medians:")
    print(f"  per trial: CLI stage {ms(c)}, Python evaluate {ms(p)}, ratio {p / c:.4f} "
          f"({100 * (p / c - 1):+.1f} %)")
    print(f"  whole: simtune run {statistics.median(cli_process):.3f} s, Python load + problem + "
          f"loop {statistics.median(py_process):.3f} s")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--spec", action="append",
                    help="a spec with one tune stage (repeatable; default: the two in bench/python)")
    ap.add_argument("--cli", default=str(ROOT / "build" / "release" / "bin" / "simtune"))
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    specs = args.spec or [str(ROOT / "bench" / "python" / f)
                          for f in ("lti_random_100.yaml", "lti_random_100_long.yaml")]
    for spec_file in specs:
        measure(spec_file, args.cli, args.repeats)
    return 0


if __name__ == "__main__":
    sys.exit(main())
