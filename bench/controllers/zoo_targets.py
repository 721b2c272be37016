#!/usr/bin/env python3
"""The targets of docs/reproduction.md section 9, read from a controller-zoo run folder.

  bench/controllers/zoo_targets.py out/controller_zoo [--reference tyreus_luyben] [--floor J]

For every controller set and every compare stage on cases (role by role), from the run's
journal (each case's episode with its standard metrics): the mean J, IAE and worst joint's peak
error after events, and on how many cases the set beats the reference set on all three at once
(J, IAE and peak error after base events, case by case on the same episode). With --floor (the J
floor printed by bench_controllers) it also prints each set's J on the spec's episode over the
floor. Reads only; writes nothing.
"""
import argparse
import json
import os
import sqlite3
import sys


def worst_peak(metrics):
    peaks = [v for k, v in metrics.items()
             if k.startswith("peak_error_after_events.") and k.count(".") == 1]
    return max(peaks) if peaks else float("nan")


def load(run_dir):
    path = os.path.join(run_dir, "journal.sqlite")
    if not os.path.exists(path):
        sys.exit(f"zoo_targets: no journal.sqlite in {run_dir}")
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    rows = db.execute("SELECT stage_index, controller_set, case_name, ok, cost, metrics "
                      "FROM trials WHERE stage = 'compare' ORDER BY id").fetchall()
    with open(os.path.join(run_dir, "summary.json"), encoding="utf-8") as f:
        summary = json.load(f)
    roles = {}
    for st in summary.get("stages") or []:
        cases = st.get("cases") if isinstance(st, dict) else None
        if st.get("stage") == "compare" and isinstance(cases, dict):
            for r in cases.get("results") or []:
                roles[(st.get("index"), r.get("case"))] = r.get("role", "cases")
    episodes = {}  # (stage, role) -> set -> case -> (J, IAE, peak)
    spec_episode = {}
    for stage, name, case, ok, cost, metrics in rows:
        m = json.loads(metrics) if metrics else {}
        value = (cost if ok else float("inf"), m.get("iae", float("nan")), worst_peak(m))
        if not case:
            spec_episode.setdefault(name, value)
            continue
        key = (stage, roles.get((stage, case), "cases"))
        episodes.setdefault(key, {}).setdefault(name, {})[case] = value
    return spec_episode, episodes


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir")
    parser.add_argument("--reference", default="tyreus_luyben")
    parser.add_argument("--floor", type=float, default=None)
    args = parser.parse_args(argv)
    spec_episode, episodes = load(args.run_dir)
    if args.floor:
        print(f"J on the spec's episode / J floor ({args.floor:.6g}):")
        for name, (j, iae, peak) in spec_episode.items():
            print(f"  {name:22s} {j / args.floor:7.3f}   IAE {iae:9.4g}   peak after events "
                  f"{peak:9.4g} rad")
        print()
    for (stage, role), sets in sorted(episodes.items()):
        ref = sets.get(args.reference)
        if ref is None:
            continue
        print(f"stage {stage}, {role} ({len(ref)} cases): mean J, IAE, peak error after events; "
              f"cases beating {args.reference} on all three")
        for name, cases in sets.items():
            n = len(cases)
            done = [v for v in cases.values() if v[0] != float("inf")]
            mean = [sum(v[i] for v in done) / len(done) if done else float("nan")
                    for i in range(3)]
            wins = sum(1 for c, v in cases.items() if c in ref and
                       v[0] < ref[c][0] and v[1] < ref[c][1] and v[2] < ref[c][2])
            failed = f"  ({n - len(done)} failed, means over the rest)" if len(done) < n else ""
            print(f"  {name:22s} J {mean[0]:10.4g}  IAE {mean[1]:9.4g}  peak {mean[2]:9.4g}  "
                  f"beats on all three: {wins}/{n}{failed}")
        print()
    return 0


if __name__ == "__main__":
    sys.exit(main())
