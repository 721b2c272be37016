#!/usr/bin/env python3
"""How accurately the plant's integrators compute the study's cost J.

The Ziegler-Nichols set drives the arm into a saturated limit cycle that is chaotic: two
integrators part by tenths of a radian within a second, so a trajectory error says little. What
matters for a study is the cost J. This program measures, for the study's own controllers, the
relative error of J computed with each integrator against a reference (rkf78 at accuracy 1e-10),
next to the spread of J across several reference-quality integrators (the "chaos floor": below
it an integrator is as good as any reference).

  j_accuracy.py SIMTUNE RUN_DIR SPEC [--jobs N] [--out DIR] [--candidates K] [--cases A,B] [--json]

RUN_DIR is a finished `simtune run SPEC` directory: its baseline and tuned sets are used, and K
(default 10) candidate sets rebuilt from the journal's trials of the last tuned joint (the tuned
set with that joint's nonlinear PID parameters replaced by the candidate's). Everything runs through `simtune bench` on a suite whose cases are integrator settings.
"""
import argparse
import json
import os
import sqlite3
import statistics
import subprocess
import sys

# (case name, integrator parameters); the first is the reference, the next are reference-quality.
REFERENCE = ("rkf78_1e-10", {"method": "rkf78", "accuracy": 1e-10})
REFERENCE_QUALITY = [
    ("rkf78_1e-12", {"method": "rkf78", "accuracy": 1e-12}),
    ("dopri5_1e-10", {"method": "dopri5", "accuracy": 1e-10}),
    ("rk4_x16", {"method": "rk4", "substeps": 16}),
]
CANDIDATES = [
    ("rk2_x1", {"method": "rk2", "substeps": 1}),
    ("rk3_x1", {"method": "rk3", "substeps": 1}),
    ("rk4_x1", {"method": "rk4", "substeps": 1}),
    ("rk4_x2", {"method": "rk4", "substeps": 2}),
    ("dopri5_1e-6", {"method": "dopri5", "accuracy": 1e-6}),
    ("dopri5_1e-8", {"method": "dopri5", "accuracy": 1e-8}),
]


def read_spec_plant(spec_path):
    """The spec's plant block and objective/episode blocks, as plain data (needs PyYAML)."""
    import yaml  # Debian's python3-yaml

    with open(spec_path) as f:
        spec = yaml.safe_load(f)
    base = os.path.dirname(os.path.abspath(spec_path))
    plant = dict(spec["plant"])
    for key in ("model", "scenario"):
        if key in plant and not os.path.isabs(plant[key]):
            plant[key] = os.path.normpath(os.path.join(base, plant[key]))
    plant.pop("integrator", None)
    return plant, spec["objective"], spec.get("episode", {})


def candidate_sets(run_dir, count):
    """Sets rebuilt from the journal: the tuned set with the last tuned joint's candidate."""
    with open(os.path.join(run_dir, "summary.json")) as f:
        summary = json.load(f)
    tuned = summary["sets"]["tuned"]
    db = sqlite3.connect(os.path.join(run_dir, "journal.sqlite"))
    rows = db.execute(
        "select joint, trial, parameters, cost from trials where stage in "
        "('tune', 'tune_sequential') and ok = 1 order by id").fetchall()
    last_joint = rows[-1][0]
    rows = [r for r in rows if r[0] == last_joint]
    member = next(m for m in tuned if m["joints"] == [last_joint])
    step = max(1, len(rows) // count)
    sets = {}
    for joint, trial, params_text, _ in rows[::step][:count]:
        params = json.loads(params_text)
        m = json.loads(json.dumps(member))
        for key, value in params.items():
            # The candidate's parameters as the journal has them (with `relative: true` the
            # gains are multiples of the joint's ZN gains, as in the tuned set); one per joint.
            old = m["parameters"][key]
            m["parameters"][key] = [value] if isinstance(old, list) else value
        sets[f"candidate_{joint}_{trial}"] = [
            (m if x["joints"] == [last_joint] else x) for x in tuned]
    return sets


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("simtune")
    ap.add_argument("run_dir")
    ap.add_argument("spec")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=None)
    ap.add_argument("--candidates", type=int, default=10)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--cases", default=None,
                    help="comma-separated integrator cases to run (default all; the reference "
                         "always runs)")
    a = ap.parse_args()
    out = a.out or os.path.join(a.run_dir, "j_accuracy")
    os.makedirs(out, exist_ok=True)

    plant, objective, episode = read_spec_plant(a.spec)
    global REFERENCE_QUALITY, CANDIDATES
    if a.cases:
        keep = set(a.cases.split(","))
        REFERENCE_QUALITY = [c for c in REFERENCE_QUALITY if c[0] in keep]
        CANDIDATES = [c for c in CANDIDATES if c[0] in keep]
    cases = [REFERENCE] + REFERENCE_QUALITY + CANDIDATES
    suite = {
        "suite_version": 1,
        "name": "j_accuracy",
        "seed": 7,
        "plant": plant,
        "objective": objective,
        "episode": episode,
        "cases": [{"name": n, "plant": {"integrator": p}} for n, p in cases],
    }
    suite_path = os.path.join(out, "suite.yaml")
    with open(suite_path, "w") as f:
        json.dump(suite, f, indent=1)  # JSON is YAML

    controllers = [a.run_dir]
    if a.candidates > 0:
        cand_dir = os.path.join(out, "candidates")
        os.makedirs(cand_dir, exist_ok=True)
        with open(os.path.join(a.run_dir, "summary.json")) as f:
            run_summary = json.load(f)
        run_summary["sets"] = candidate_sets(a.run_dir, a.candidates)
        with open(os.path.join(cand_dir, "summary.json"), "w") as f:
            json.dump(run_summary, f)
        controllers.append(cand_dir)
    bench_out = os.path.join(out, "bench")
    subprocess.run([a.simtune, "bench", suite_path, "--controllers", *controllers, "--out",
                    bench_out, "--jobs", str(a.jobs), "--traces", "none", "-q"], check=True)
    with open(os.path.join(bench_out, "summary.json")) as f:
        bench = json.load(f)

    cost = {}
    for r in bench["results"]:
        cost[(r["controller_set"], r["case"])] = r["cost"] if r["ok"] else None
    sets = sorted({s for s, _ in cost})
    groups = {"zn": ["baseline"], "tuned": ["tuned"],
              "candidates": [s for s in sets if s.startswith("candidate_")]}
    rows = []
    for name, params in REFERENCE_QUALITY + CANDIDATES:
        row = {"case": name, "integrator": params}
        for group, members in groups.items():
            errors = []
            for s in members:
                ref, j = cost.get((s, REFERENCE[0])), cost.get((s, name))
                if ref is not None and j is not None:
                    errors.append(abs(j - ref) / abs(ref))
            if errors:
                row[group] = {"median": statistics.median(errors), "worst": max(errors),
                              "n": len(errors)}
        rows.append(row)
    floor = {}
    for group in groups:
        worst = [r[group]["worst"] for r in rows[:len(REFERENCE_QUALITY)] if group in r]
        floor[group] = max(worst) if worst else None
    result = {"reference": REFERENCE[0], "chaos_floor": floor, "rows": rows}
    with open(os.path.join(out, "j_accuracy.json"), "w") as f:
        json.dump(result, f, indent=1)
    if a.json:
        print(json.dumps(result, indent=1))
        return
    print(f"relative error of J against {REFERENCE[0]} (median / worst over the sets)")
    print("| integrator | ZN set | tuned set | candidates |")
    print("|---|---|---|---|")
    for r in rows:
        cells = []
        for g in groups:
            cells.append(f"{r[g]['median']:.2e} / {r[g]['worst']:.2e}" if g in r else "-")
        print(f"| {r['case']} | " + " | ".join(cells) + " |")
    print("chaos floor (worst over the reference-quality rows): " +
          ", ".join(f"{g} {v:.2e}" for g, v in floor.items() if v is not None))


if __name__ == "__main__":
    sys.exit(main())
