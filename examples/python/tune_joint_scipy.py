#!/usr/bin/python3
"""Tune one joint of a study with scipy instead of the stage's own optimiser, and compare.

    PYTHONPATH=build/release/python examples/python/tune_joint_scipy.py [SPEC] [--joint J]
        [--budget N] [--out DIR] [--jobs N]

1. runs the study (``spec.run``): its tune stage's optimiser (gp_ei in the default spec) finds a
   best cost for the joint;
2. makes the same stage a problem (``spec.problem``) and minimises it with scipy's bounded
   Nelder-Mead in the unit cube (log dimensions in log scale), starting from the stage's first
   point, with the stage's own budget of evaluations (``--budget`` to change it); every
   evaluation is journaled in OUT/scipy/journal.sqlite;
3. prints both results side by side, then checks that the stage's best point, evaluated again
   through the problem, gives the stage's best cost to the last digit.

The default SPEC is examples/python/lag3_zn_nlpid.yaml (a nonlinear PID on a third-order lag,
about 2 s); bench/specs/paper.yaml with --joint shoulder_lift tunes the paper's robot (about a
minute). Exit code 0 when it ran and the check holds.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np
import scipy.optimize

import simtune

HERE = Path(__file__).resolve().parent


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("spec", nargs="?", default=str(HERE / "lag3_zn_nlpid.yaml"))
    ap.add_argument("--joint", default=None, help="the joint to tune (default: the stage's first)")
    ap.add_argument("--stage", type=int, default=None, help="the tune stage's index (default: first)")
    ap.add_argument("--budget", type=int, default=None,
                    help="scipy's evaluations (default: the stage's own evaluations)")
    ap.add_argument("--out", default="out/tune_joint_scipy")
    ap.add_argument("--jobs", type=int, default=0)
    args = ap.parse_args()
    out = Path(args.out)

    spec = simtune.load_spec(args.spec)
    summary = spec.run(out=out / "study", jobs=args.jobs, resume=(out / "study").exists())
    problem = spec.problem(args.stage, args.joint, out=out / "scipy",
                           resume=(out / "scipy" / "journal.sqlite").exists())
    stage = summary.stages[problem.stage_index].body
    group = next(g for g in stage.joints if g.joint == problem.joint)
    budget = args.budget or stage.evaluations

    history: list[float] = []

    def objective(u: np.ndarray) -> float:
        x = problem.from_unit(np.clip(u, 0.0, 1.0))
        e = problem.evaluate(x)
        history.append(e.cost if e.ok else math.nan)
        return e.cost if e.ok else 1e300

    u0 = problem.to_unit(problem.x0)
    result = scipy.optimize.minimize(objective, u0, method="Nelder-Mead",
                                     bounds=[(0.0, 1.0)] * len(u0),
                                     options={"maxfev": budget, "xatol": 1e-4, "fatol": 1e-9})
    best_x = problem.from_unit(np.clip(result.x, 0.0, 1.0))
    finite = [h for h in history if not math.isnan(h)]
    best_scipy = min(finite) if finite else math.nan

    print(f"spec {spec.name}, stage {problem.stage_index} ({summary.stages[problem.stage_index].stage}), "
          f"joint {problem.joint}, candidate {stage.candidate}")
    print(f"{'optimiser':<24}{'evaluations':>12}{'best J':>16}")
    print(f"{stage.optimizer + ' (the stage)':<24}{group.trials:>12}{group.best_cost:>16.6g}")
    print(f"{'scipy Nelder-Mead':<24}{len(history):>12}{best_scipy:>16.6g}")
    print("scipy's best point: " +
          ", ".join(f"{n}={v:.4g}" for n, v in zip(problem.names, best_x)))
    print("the stage's best point: " +
          ", ".join(f"{n}={group.best_parameters[n]:.4g}" for n in problem.names))

    # The stage's best point through the problem: the stage's cost, to the last digit.
    again = problem.evaluate([group.best_parameters[n] for n in problem.names])
    if not (again.ok and again.cost == group.best_cost):
        print(f"error: the stage's best point gives J = {again.cost!r} through the problem, "
              f"the stage journaled {group.best_cost!r}", file=sys.stderr)
        return 1
    print(f"check: the stage's best point evaluated through the problem gives J = "
          f"{again.cost:.10g}, as journaled")
    return 0


if __name__ == "__main__":
    sys.exit(main())
