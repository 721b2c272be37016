#!/usr/bin/python3
"""How much a study's result depends on its seed: runs one spec on several seeds
(`simtune run SPEC --seed S`) and tabulates its last compare stage on each (or its K-th with
`--compare K`), the first set of that stage being the baseline, as everywhere in simtune.

  bench/seeds/seed_sweep.py SPEC --seeds 1-10 --out DIR [--metric NAME ...] [--role ROLE]
                            [--compare K] [--simtune BIN] [--jobs N]

Each seed runs into DIR/seed_<S>/ (a folder that already holds a run of that seed which went
through to its last stage, a compare stage, is read, not rerun; an unfinished one is resumed). Writes DIR/seed_sweep.json and DIR/seed_sweep.md:
per seed the cost J of every set and each set's ratio to the baseline; per set the median, mean,
sample standard deviation, minimum and maximum of J and of the ratio, and on how many seeds it beat
the baseline. A set that failed on a seed has no J there (null) and counts as not beating it.
Each `--metric NAME` (a key of the compare stage's metrics, e.g. peak_error_after_events.elbow)
gets the same: its value per set and seed, its ratio to the baseline's, and on how many seeds it
is lower than the baseline's. With `--role ROLE` (train, held_out, or cases) the sweep reads the
compare stage's case table of that role instead: J is each set's mean cost over those cases and
the metrics are the table's columns (cost_worst, iae_mean, wins, losses, ...).
The seed changes everything the spec derives from it: sensor noise, the calibration experiments'
seeds, the optimisers' random designs and the episode seed (docs/architecture.md).

Exit codes: 0 done, 1 a run failed to finish, 2 bad arguments or a spec simtune refuses.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_SIMTUNE = os.path.join(HERE, "..", "..", "build", "release", "bin", "simtune")


def parse_seeds(text):
    """'1-5,9' -> [1, 2, 3, 4, 5, 9] (in the order written, each once)."""
    seeds = []
    for part in text.split(","):
        part = part.strip()
        if not part:
            continue
        try:
            if "-" in part:
                lo, hi = (int(x) for x in part.split("-", 1))
                if hi < lo:
                    raise ValueError
                values = range(lo, hi + 1)
            else:
                values = [int(part)]
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"--seeds: '{part}' is not a seed or a range LOW-HIGH of non-negative integers")
        for v in values:
            if v < 0:
                raise argparse.ArgumentTypeError(f"--seeds: {v} is negative")
            if v not in seeds:
                seeds.append(v)
    if not seeds:
        raise argparse.ArgumentTypeError("--seeds: no seed given")
    return seeds


def finished(summary):
    """A run whose stages went through to a compare stage, none of them failed (summary.json is
    rewritten after every stage, so a stopped run's summary ends before its compare stage)."""
    stages = summary.get("stages", [])
    return (bool(stages) and not any(s.get("failed") for s in stages)
            and stages[-1].get("stage") == "compare")


def read_summary(folder):
    path = os.path.join(folder, "summary.json")
    if not os.path.exists(path):
        return None
    with open(path, encoding="utf-8") as f:
        return json.load(f)


class SweepError(Exception):
    """A run that cannot be tabulated as asked (no compare stage, no such role)."""


def compare_table(summary, metrics=(), role=None, which=None):
    """(set names with the baseline first, {set: J or None}, {metric: {set: value or None}}) of
    the run's compare stage number `which` (1 = its first compare stage; None = its last): of its
    own episode, or with `role` of its case table for that role (J = the set's mean cost over
    those cases; metrics = the table's columns)."""
    compares = [s for s in summary.get("stages", []) if s.get("stage") == "compare"]
    if not compares:
        raise SweepError(f"run '{summary.get('name')}' has no compare stage to tabulate")
    if which is not None and not 1 <= which <= len(compares):
        raise SweepError(f"--compare {which}: run '{summary.get('name')}' has "
                         f"{len(compares)} compare stage(s); allowed: 1 to {len(compares)}")
    stage = compares[-1] if which is None else compares[which - 1]
    costs, values = {}, {m: {} for m in metrics}
    if role is not None:
        tables = stage.get("cases", {}).get("tables", {})
        if role not in tables:
            raise SweepError(f"--role {role}: the compare stage has no case table of that "
                             f"role; its roles: {', '.join(tables) or 'none (no cases:)'}")
        rows = {row["controller_set"]: row for row in tables[role]}
        for name in stage["controllers"]:
            row = rows.get(name, {})
            costs[name] = row.get("cost_mean")
            for m in metrics:
                values[m][name] = row.get(m)
        return list(stage["controllers"]), costs, values
    for name in stage["controllers"]:
        result = stage["results"].get(name, {})
        ok = result.get("ok", False)
        costs[name] = result.get("cost") if ok else None
        for m in metrics:
            values[m][name] = result.get("metrics", {}).get(m) if ok else None
    return list(stage["controllers"]), costs, values


def spread(values):
    """Median, mean, sample standard deviation, min and max of the finite values (None: none)."""
    v = [x for x in values if x is not None]
    if not v:
        return {"n": 0, "median": None, "mean": None, "sd": None, "min": None, "max": None}
    return {
        "n": len(v),
        "median": statistics.median(v),
        "mean": statistics.fmean(v),
        "sd": statistics.stdev(v) if len(v) > 1 else None,
        "min": min(v),
        "max": max(v),
    }


def ratios_to(values, baseline, names):
    base = values[baseline]
    return {n: (values[n] / base if values[n] is not None and base not in (None, 0) else None)
            for n in names if n != baseline}


def statistics_of(per_seed, baseline, names):
    """per_seed: one {"value", "ratio_to_baseline"} entry per seed. Per set: the spread of the
    values and, but for the baseline, of the ratios to the baseline's and on how many seeds the
    ratio is below 1."""
    out = {}
    for n in names:
        entry = {"value": spread([e["value"][n] for e in per_seed])}
        if n != baseline:
            ratios = [e["ratio_to_baseline"][n] for e in per_seed]
            entry["ratio_to_baseline"] = spread(ratios)
            entry["seeds_below_baseline"] = sum(1 for x in ratios if x is not None and x < 1)
        out[n] = entry
    return out


def tabulate(per_seed, metrics=()):
    """per_seed: [(seed, names, costs, metric values)] -> the sweep's JSON (rows, statistics)."""
    names = per_seed[0][1]
    for seed, other, _, _ in per_seed:
        if other != names:
            raise ValueError(f"seed {seed} compares {other}, seed {per_seed[0][0]} {names}")
    baseline = names[0]
    rows = []
    for seed, _, costs, values in per_seed:
        row = {"seed": seed, "cost": {"value": costs, "ratio_to_baseline":
                                      ratios_to(costs, baseline, names)}}
        row["metrics"] = {m: {"value": values[m], "ratio_to_baseline":
                              ratios_to(values[m], baseline, names)} for m in metrics}
        rows.append(row)
    sets = statistics_of([r["cost"] for r in rows], baseline, names)
    by_metric = {m: statistics_of([r["metrics"][m] for r in rows], baseline, names)
                 for m in metrics}
    return {"baseline": baseline, "sets_in_order": names, "seeds": [r["seed"] for r in rows],
            "rows": rows, "cost": sets, "metrics": by_metric}


def number(x, digits=4):
    return "–" if x is None else f"{x:.{digits}g}"


def percent(ratio):
    return "–" if ratio is None else f"{100 * (ratio - 1):+.1f} %"


def spread_table(stats, names, baseline, n_seeds, what):
    lines = [f"| set | {what} median | min | max | change median | change mean ± sd | "
             "change min | change max | below baseline |", "|---" * 9 + "|"]
    for n in names:
        v = stats[n]["value"]
        if n == baseline:
            lines.append(f"| {n} | {number(v['median'])} | {number(v['min'])} | "
                         f"{number(v['max'])} | | | | | |")
            continue
        q = stats[n]["ratio_to_baseline"]
        sd = "–" if q["sd"] is None else f"{100 * q['sd']:.1f}"
        lines.append(
            f"| {n} | {number(v['median'])} | {number(v['min'])} | {number(v['max'])} | "
            f"{percent(q['median'])} | {percent(q['mean'])} ± {sd} | {percent(q['min'])} | "
            f"{percent(q['max'])} | {stats[n]['seeds_below_baseline']} of {n_seeds} |")
    return lines


def markdown(sweep, spec, role=None, which=None):
    names, baseline = sweep["sets_in_order"], sweep["baseline"]
    stage = "the last compare stage" if which is None else f"compare stage {which}"
    n_seeds = len(sweep["seeds"])
    what = (f"J is each set's mean cost over the stage's `{role}` cases" if role else
            "J is each set's cost on the stage's episode")
    lines = [f"# Seed sweep of `{spec}`", "",
             f"{n_seeds} seeds; baseline `{baseline}` ({stage}'s first set); {what}. "
             "J per seed, and each set's change against the baseline:", "",
             "| seed | " + " | ".join(f"J {n}" for n in names) + " | " +
             " | ".join(f"{n} vs {baseline}" for n in names[1:]) + " |",
             "|---" * (2 * len(names)) + "|"]
    for r in sweep["rows"]:
        c = r["cost"]
        lines.append(f"| {r['seed']} | " + " | ".join(number(c["value"][n]) for n in names) +
                     " | " + " | ".join(percent(c["ratio_to_baseline"][n]) for n in names[1:]) +
                     " |")
    lines += ["", "J over the seeds (below baseline = lower J than the baseline's on that seed):",
              ""]
    lines += spread_table(sweep["cost"], names, baseline, n_seeds, "J")
    for m, stats in sweep["metrics"].items():
        lines += ["", f"`{m}` over the seeds:", ""]
        lines += spread_table(stats, names, baseline, n_seeds, "value")
    return "\n".join(lines) + "\n"


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("spec")
    parser.add_argument("--seeds", type=parse_seeds, required=True,
                        help="seeds to run: '1-10', '3,7,11' or both")
    parser.add_argument("--out", required=True, help="folder for the runs and the tables")
    parser.add_argument("--simtune", default=DEFAULT_SIMTUNE, help="the simtune binary")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--metric", action="append", default=[],
                        help="a compare-stage metric to tabulate too (repeatable); with --role "
                             "a column of the case table (cost_worst, iae_mean, wins, ...)")
    parser.add_argument("--role", default=None,
                        help="tabulate the compare stage's case table of this role (train, "
                             "held_out, cases): J is each set's mean cost over those cases")
    parser.add_argument("--compare", type=int, default=None, metavar="K",
                        help="tabulate the run's K-th compare stage (1 = the first) instead of "
                             "its last")
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:
        return 2 if e.code else 0
    if not os.path.isfile(args.spec):
        print(f"error: {args.spec}: no such spec file", file=sys.stderr)
        return 2
    if not os.access(args.simtune, os.X_OK):
        print(f"error: {args.simtune}: not an executable simtune (--simtune)", file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)
    per_seed, timing = [], {}
    for seed in args.seeds:
        folder = os.path.join(args.out, f"seed_{seed}")
        summary = read_summary(folder)
        if summary is None or not finished(summary) or summary.get("seed") != seed:
            command = [args.simtune, "run", args.spec, "--seed", str(seed), "--out", folder,
                       "--jobs", str(args.jobs), "--no-traces"]
            if os.path.exists(os.path.join(folder, "journal.sqlite")):
                command.append("--resume")
            started = time.monotonic()
            done = subprocess.run(command, capture_output=True, text=True)
            timing[seed] = time.monotonic() - started
            summary = read_summary(folder)
            # Exit 1 is a run that finished with failed trials: still a result of that seed.
            if done.returncode == 2 or summary is None or not finished(summary):
                sys.stderr.write(done.stdout + done.stderr)
                print(f"error: seed {seed}: the run did not finish (exit {done.returncode})",
                      file=sys.stderr)
                return 2 if done.returncode == 2 else 1
            print(f"seed {seed}: {timing[seed]:.1f} s", file=sys.stderr)
        try:
            names, costs, values = compare_table(summary, args.metric, args.role, args.compare)
        except SweepError as e:
            print(f"error: seed {seed}: {e}", file=sys.stderr)
            return 2
        per_seed.append((seed, names, costs, values))
    sweep = tabulate(per_seed, args.metric)
    sweep["spec"] = args.spec
    sweep["role"] = args.role
    sweep["compare"] = args.compare
    sweep["run_wall_seconds"] = {str(k): v for k, v in timing.items()}
    with open(os.path.join(args.out, "seed_sweep.json"), "w", encoding="utf-8") as f:
        json.dump(sweep, f, indent=2)
    text = markdown(sweep, args.spec, args.role, args.compare)
    with open(os.path.join(args.out, "seed_sweep.md"), "w", encoding="utf-8") as f:
        f.write(text)
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
