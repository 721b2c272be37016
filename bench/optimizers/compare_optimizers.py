#!/usr/bin/env python3
"""Significance tests on bench_optimizers' per-seed output (--per-seed FILE.csv or FILE.json).

For every problem, at one checkpoint (--evaluations; default the largest in the file), prints each
optimiser's median regret (best cost when the problem has no known minimum) over seeds and, for the
optimiser under test (--target) against each comparator (--against), the ratio of medians and the
p-value of a two-sided test:

  mannwhitney  Mann-Whitney U (default): the seeds of two optimisers are independent samples (a
               seed drives each optimiser's own random stream; seed k of one optimiser has
               nothing in common with seed k of another but its number);
  wilcoxon     Wilcoxon signed-rank on the pairs of equal seed: for optimisers that share
               randomness by seed (same initial design, same problem noise).

The target is met on a problem when its median is at most the best comparator's. A run whose
optimiser found no successful point counts as +inf (worst rank).

  compare_optimizers.py per_seed.csv --target gp_hybrid --against gp_ei,nlopt_bobyqa
"""
import argparse
import csv
import json
import math
import statistics
import sys

from scipy import stats


def read_rows(path):
    if path.endswith(".json"):
        with open(path, encoding="utf-8") as f:
            rows = json.load(f)
    else:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
    out = []
    for r in rows:
        def number(key):
            v = r.get(key)
            return None if v in (None, "") else float(v)
        regret, best = number("regret"), number("best_cost")
        known = number("known_minimum") is not None
        value = regret if known else best
        out.append({"problem": r["problem"], "optimizer": r["optimizer"],
                    "seed": int(r["seed"]), "evaluations": int(r["evaluations"]),
                    "value": math.inf if value is None else value, "regret": known})
    return out


def p_value(test, a, b):
    """Two-sided p-value of `test` on samples a and b (lists of floats, seed order for wilcoxon)."""
    if test == "wilcoxon":
        diffs = [x - y for x, y in zip(a, b) if not (math.isinf(x) and math.isinf(y))]
        if not diffs or all(d == 0 for d in diffs):
            return 1.0
        return float(stats.wilcoxon(a, b, zero_method="zsplit",
                                    alternative="two-sided").pvalue)
    if a == b or (len(set(a)) == 1 and set(a) == set(b)):
        return 1.0
    return float(stats.mannwhitneyu(a, b, alternative="two-sided").pvalue)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("file", help="bench_optimizers --per-seed output (.csv or .json)")
    parser.add_argument("--target", required=True, help="the optimiser under test")
    parser.add_argument("--against", required=True, help="comparators, comma-separated")
    parser.add_argument("--evaluations", type=int, help="checkpoint (default: the largest)")
    parser.add_argument("--test", choices=["mannwhitney", "wilcoxon"], default="mannwhitney")
    parser.add_argument("--alpha", type=float, default=0.05,
                        help="level at which a difference is called significant")
    parser.add_argument("--json", action="store_true", help="print the results as JSON")
    args = parser.parse_args(argv)

    rows = read_rows(args.file)
    if not rows:
        sys.exit(f"{args.file}: no rows")
    n = args.evaluations or max(r["evaluations"] for r in rows)
    against = [a for a in args.against.split(",") if a]
    wanted = [args.target] + against
    samples = {}  # (problem, optimiser) -> {seed: value}
    for r in rows:
        if r["evaluations"] == n and r["optimizer"] in wanted:
            samples.setdefault((r["problem"], r["optimizer"]), {})[r["seed"]] = r["value"]
    problems = list(dict.fromkeys(r["problem"] for r in rows))
    missing = [f"{o} on {p}" for p in problems for o in wanted if (p, o) not in samples]
    if missing:
        sys.exit(f"{args.file}: no rows at {n} evaluations for " + ", ".join(missing))

    results = []
    for p in problems:
        target = samples[(p, args.target)]
        seeds = sorted(target)
        entry = {"problem": p, "evaluations": n, "seeds": len(seeds),
                 "measure": "regret" if any(r["regret"] for r in rows if r["problem"] == p)
                 else "best cost",
                 "median": {o: statistics.median(samples[(p, o)].values()) for o in wanted},
                 "versus": {}}
        for o in against:
            other = samples[(p, o)]
            common = [s for s in seeds if s in other]
            if args.test == "wilcoxon":
                a, b = [target[s] for s in common], [other[s] for s in common]
            else:
                a, b = list(target.values()), list(other.values())
            ratio = (entry["median"][args.target] / entry["median"][o]
                     if entry["median"][o] not in (0, math.inf) else math.nan)
            entry["versus"][o] = {"p": p_value(args.test, a, b), "ratio": ratio}
        entry["met"] = entry["median"][args.target] <= min(entry["median"][o] for o in against)
        results.append(entry)

    if args.json:
        print(json.dumps(results, indent=1))
        return 0
    print(f"{args.target} against {', '.join(against)} at {n} evaluations; "
          f"{'Mann-Whitney U' if args.test == 'mannwhitney' else 'Wilcoxon signed-rank'}, "
          f"two-sided; ratio = median of {args.target} / median of the comparator\n")
    head = "| problem | seeds | " + " | ".join(f"median {o}" for o in wanted)
    head += " | " + " | ".join(f"vs {o}: ratio, p" for o in against) + " | met |"
    print(head)
    print("|" + "---|" * (3 + len(wanted) + len(against)))
    for e in results:
        cells = [e["problem"], str(e["seeds"])] + [f"{e['median'][o]:.3g}" for o in wanted]
        for o in against:
            v = e["versus"][o]
            mark = "*" if v["p"] <= args.alpha else ""
            cells.append(f"{v['ratio']:.3g}, {v['p']:.2g}{mark}")
        cells.append("yes" if e["met"] else "no")
        print("| " + " | ".join(cells) + " |")
    met = sum(e["met"] for e in results)
    print(f"\n{args.target} met its target (median <= the best comparator's) on {met} of "
          f"{len(results)} problems; * p <= {args.alpha}")
    for o in against:
        better = sum(1 for e in results
                     if e["versus"][o]["p"] <= args.alpha
                     and e["median"][o] < e["median"][args.target])
        worse = sum(1 for e in results
                    if e["versus"][o]["p"] <= args.alpha
                    and e["median"][o] > e["median"][args.target])
        print(f"{o}: significantly better than {args.target} on {better}, worse on {worse}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
