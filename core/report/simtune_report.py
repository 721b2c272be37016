#!/usr/bin/python3
"""Draw the figures and write report.md for a simtune run or bench directory.

Usage: /usr/bin/python3 simtune_report.py [--formats png,svg] [--quiet] [--] DIR

DIR is what `simtune run` or `simtune bench` wrote:
  summary.json         kind ("run" | "bench"), name, seed, stages, compare, table, ...
  journal.sqlite       table trials(stage_index, stage, trial, joint, controller_set, case_name,
                       parameters, ok, cost, reason, message, metrics, wall_seconds)
  traces/<name>.csv    "time", then per channel <ch>.q, <ch>.q_ref, <ch>.qd, <ch>.effort, then
                       controller telemetry (<ch>.kp, <ch>.kd for nonlinear_pid) and plant extras;
                       compare stages write traces/compare_<set>.csv

Figures go to DIR/figures/ (PNG and SVG), the report to DIR/report.md, and the same report with a
3D replay of the recorded episodes to DIR/report.html (one self-contained file; html_report.py).
Every piece but summary.json is optional: what is missing is skipped and the report says so.

Exit codes: 0 written; 1 written, but some figure or the 3D replay failed (the report says which);
2 DIR missing, not writable, or its summary.json invalid (a key of the wrong type is named with
its path); 3 matplotlib missing.
"""

import argparse
import csv
import json
import math
import os
import sqlite3
import sys

EXIT_OK, EXIT_PARTIAL, EXIT_BAD_INPUT, EXIT_NO_MATPLOTLIB = 0, 1, 2, 3

TUNE_STAGES = ("tune", "tune_sequential", "tune_coupled")
# Lines longer than this are reduced to a min/max envelope before plotting: keeps peaks, keeps the
# SVG files small.
MAX_PLOT_POINTS = 4000


class BadInput(Exception):
    """DIR is missing or its summary cannot be read: exit code 2."""


def log(message):
    print("simtune report: " + message, file=sys.stderr)


# ----------------------------------------------------------------------------------------------
# Reading the run directory


def load_summary(run_dir):
    if not os.path.isdir(run_dir):
        raise BadInput(f"'{run_dir}' is not a directory; give a run or bench directory written by "
                       "`simtune run ... --out DIR` or `simtune bench ... --out DIR`")
    path = os.path.join(run_dir, "summary.json")
    if not os.path.isfile(path):
        raise BadInput(f"'{path}' does not exist; '{run_dir}' is not a simtune run or bench "
                       "directory (or the run has not finished its first stage)")
    try:
        with open(path, encoding="utf-8") as f:
            summary = json.load(f)
    except json.JSONDecodeError as e:
        raise BadInput(f"{path}:{e.lineno}:{e.colno}: invalid JSON: {e.msg}") from None
    except UnicodeDecodeError as e:
        raise BadInput(f"{path}: not UTF-8 text (byte {e.start} is 0x{e.object[e.start]:02x}); "
                       "summary.json is written by simtune as UTF-8 JSON") from None
    except OSError as e:
        raise BadInput(f"cannot read '{path}': {e.strerror}") from None
    if not isinstance(summary, dict):
        raise BadInput(f"{path}: expected a JSON object at the top level, found "
                       f"{type(summary).__name__}")
    kind = summary.get("kind", "run")
    if kind not in ("run", "bench"):
        raise BadInput(f"{path}: key 'kind' is '{kind}'; allowed: 'run', 'bench'")
    check_summary_types(path, summary)
    check_summary_schema(path, summary)
    return summary


# summary.json's layout is docs/schemas/{run,bench}_summary.schema.json, the same files the
# report.real_run test (tests/test_report_real_run.py) validates real outputs against. Installed
# next to this script in schemas/.
SUMMARY_VERSION = 1
SCHEMA_DIRS = [os.path.join(os.path.dirname(os.path.abspath(__file__)), "schemas"),
               os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs",
                            "schemas")]


def summary_schema(kind):
    name = f"{kind}_summary.schema.json"
    for folder in SCHEMA_DIRS:
        candidate = os.path.join(folder, name)
        if os.path.isfile(candidate):
            with open(candidate, encoding="utf-8") as f:
                return json.load(f), candidate
    raise BadInput(f"cannot find {name} (looked in {', '.join(SCHEMA_DIRS)}); the simtune "
                   "installation is incomplete")


def check_summary_schema(path, summary):
    """A summary with a summary_version is checked against its schema (python3-jsonschema).
    One without predates the versioned layout and gets the type checks above only."""
    version = summary.get("summary_version")
    if version is None:
        return
    if version != SUMMARY_VERSION:
        raise BadInput(f"{path}: key 'summary_version' is {json.dumps(version)}; this report "
                       f"reads version {SUMMARY_VERSION} (written by another simtune version?)")
    try:
        import jsonschema
    except ImportError:
        log("python3-jsonschema is not installed: summary.json is not checked against its schema")
        return
    schema, schema_file = summary_schema(summary.get("kind", "run"))
    errors = sorted(jsonschema.Draft202012Validator(schema).iter_errors(summary),
                    key=lambda e: list(map(str, e.absolute_path)))
    if errors:
        e = errors[0]
        where = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in e.absolute_path)
        raise BadInput(f"{path}: key '{where.lstrip('.') or '(top level)'}': {e.message} "
                       f"(schema {os.path.basename(schema_file)}; {len(errors)} problem(s))")


# The JSON type of every summary key the report reads (None = null is also accepted). A summary
# that breaks one is refused naming the file and the key path, before anything is drawn.
NUMBER = (int, float)
SUMMARY_TYPES = {"name": str, "seed": int, "spec_hash": str, "simtune_version": str,
                 "wall_seconds": NUMBER, "trials": int, "baseline": str, "plant": dict,
                 "stages": list, "compare": dict, "table": list}
JSON_TYPE_NAMES = {dict: "an object", list: "a list", str: "a string", int: "an integer",
                   float: "a number", bool: "true/false", type(None): "null"}


def check_summary_types(path, summary):
    def expect(key_path, value, expected):
        expected = expected if isinstance(expected, tuple) else (expected,)
        is_bool = isinstance(value, bool) and bool not in expected
        if value is not None and (is_bool or not isinstance(value, expected)):
            allowed = " or ".join(JSON_TYPE_NAMES[t] for t in expected)
            raise BadInput(f"{path}: key '{key_path}' is {JSON_TYPE_NAMES.get(type(value), '?')}; "
                           f"expected {allowed}")
        return value

    for key, expected in SUMMARY_TYPES.items():
        expect(key, summary.get(key), expected)
    plant = summary.get("plant") or {}
    for i, channel in enumerate(expect("plant.channels", plant.get("channels"), list) or []):
        expect(f"plant.channels[{i}]", channel, dict)
    for i, event in enumerate(expect("plant.events", plant.get("events"), list) or []):
        expect(f"plant.events[{i}]", event, dict)
    expect("plant.parameters", plant.get("parameters"), dict)  # the 3D replay's URDF
    for i, stage in enumerate(summary.get("stages") or []):
        expect(f"stages[{i}]", stage, dict)
        for j, joint in enumerate(expect(f"stages[{i}].joints", stage.get("joints"), list) or []):
            expect(f"stages[{i}].joints[{j}]", joint, dict)
            expect(f"stages[{i}].joints[{j}].best_parameters", joint.get("best_parameters"), dict)
    for name, entry in (summary.get("compare") or {}).items():
        expect(f"compare.{name}", entry, dict)
        expect(f"compare.{name}.metrics", entry.get("metrics"), dict)
    for i, row in enumerate(summary.get("table") or []):
        expect(f"table[{i}]", row, dict)


def load_trials(run_dir):
    """Rows of the journal's trials table as dicts, or None when there is no journal."""
    path = os.path.join(run_dir, "journal.sqlite")
    if not os.path.isfile(path):
        return None
    try:
        db = sqlite3.connect(path)
        db.row_factory = sqlite3.Row
        try:
            rows = db.execute("SELECT * FROM trials ORDER BY id").fetchall()
        finally:
            db.close()
    except sqlite3.Error as e:
        log(f"cannot read the journal '{path}': {e}; figures from the journal are skipped")
        return None
    trials = []
    for row in rows:
        trial = dict(row)
        for key in ("parameters", "metrics"):
            try:
                trial[key] = json.loads(trial.get(key) or "{}")
            except (TypeError, json.JSONDecodeError):
                trial[key] = {}
        trial["ok"] = bool(trial.get("ok"))
        cost = trial.get("cost")
        trial["cost"] = float(cost) if cost is not None and math.isfinite(float(cost)) else None
        trials.append(trial)
    return trials


def load_trace(path):
    """A trace CSV as {column name: list of floats}, in column order."""
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.reader(f)
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            raise ValueError(f"{path}: empty file (no header row)") from None
        columns = [[] for _ in header]
        for line_number, row in enumerate(reader, start=2):
            if not row:
                continue
            if len(row) != len(header):
                raise ValueError(f"{path}:{line_number}: {len(row)} values for {len(header)} "
                                 "columns")
            for i, value in enumerate(row):
                try:
                    columns[i].append(float(value))
                except ValueError:
                    raise ValueError(f"{path}:{line_number}: column '{header[i]}': '{value}' is "
                                     "not a number") from None
    if "time" not in header:
        raise ValueError(f"{path}: no 'time' column (found: {', '.join(header[:8])}...)")
    return dict(zip(header, columns))


def trace_channels(trace):
    """Channel names, in column order, of a trace that has <ch>.q and <ch>.q_ref columns."""
    return [name[:-2] for name in trace if name.endswith(".q") and name[:-2] + ".q_ref" in trace]


def tuned_joints(summary):
    """The joints the run's tune stages tuned, in the order they were tuned (a group of joints
    tuned together is labelled 'a+b' in the summary)."""
    joints = []
    for stage in summary.get("stages") or []:
        if not isinstance(stage, dict) or stage.get("stage") not in TUNE_STAGES:
            continue
        for group in stage.get("joints") or []:
            label = group.get("joint") if isinstance(group, dict) else None
            if isinstance(label, str):
                joints += [j for j in label.split("+") if j and j not in joints]
    return joints


def baseline_set(summary):
    """The set others are measured against: a bench's declared baseline, a run's first compare
    stage's first set (the stage's baseline, as in its case tables); None when there is none."""
    if isinstance(summary.get("baseline"), str):
        return summary["baseline"]
    for stage in summary.get("stages") or []:
        if isinstance(stage, dict) and stage.get("stage") == "compare":
            listed = stage.get("controllers")
            if isinstance(listed, list) and listed and isinstance(listed[0], str):
                return listed[0]
    return None


def baseline_first(names, baseline):
    """`names` with the baseline (if among them) moved to the front."""
    names = list(names)
    if baseline in names:
        names.remove(baseline)
        names.insert(0, baseline)
    return names


def load_compare_traces(run_dir, summary):
    """{set name: trace} for the compare stage in the stage's order, baseline first, plus problems
    found."""
    traces_dir = os.path.join(run_dir, "traces")
    # The order of the spec's compare stage (summary.json's "compare" object is sorted by name).
    names = []
    for stage in summary.get("stages") or []:
        listed = stage.get("controllers") if isinstance(stage, dict) else None
        if isinstance(listed, list) and stage.get("stage") == "compare":
            names += [n for n in listed if isinstance(n, str) and n not in names]
    names += [n for n in (summary.get("compare") or {}) if n not in names]
    if os.path.isdir(traces_dir):
        for file in sorted(os.listdir(traces_dir)):
            if file.startswith("compare_") and file.endswith(".csv"):
                name = file[len("compare_"):-len(".csv")]
                if name not in names:
                    names.append(name)
    names = baseline_first(names, baseline_set(summary))
    traces, problems = {}, []
    for name in names:
        path = os.path.join(traces_dir, f"compare_{name}.csv")
        if not os.path.isfile(path):
            problems.append(f"no trace for controller set '{name}' (expected {path})")
            continue
        try:
            traces[name] = load_trace(path)
        except (OSError, ValueError) as e:
            problems.append(f"trace of '{name}' skipped: {e}")
    return traces, problems


# ----------------------------------------------------------------------------------------------
# Small helpers


def decimate(x, y, max_points=MAX_PLOT_POINTS):
    """A min/max envelope of (x, y) with at most about max_points points, keeping every peak."""
    n = len(x)
    if n <= max_points:
        return x, y
    buckets = max_points // 2
    out_x, out_y = [], []
    for b in range(buckets):
        lo, hi = b * n // buckets, (b + 1) * n // buckets
        if hi <= lo:
            continue
        segment = range(lo, hi)
        finite = [i for i in segment if math.isfinite(y[i])]
        if not finite:
            out_x.append(x[lo])
            out_y.append(float("nan"))
            continue
        i_min = min(finite, key=lambda i: y[i])
        i_max = max(finite, key=lambda i: y[i])
        for i in sorted({i_min, i_max}):
            out_x.append(x[i])
            out_y.append(y[i])
    return out_x, out_y


def fmt(value, digits=4):
    if value is None:
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "NaN"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        if value != 0 and (abs(value) >= 1e5 or abs(value) < 1e-3):
            return f"{value:.{digits - 1}e}"
        return f"{value:.{digits}g}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(fmt(v, digits) for v in value) + "]"
    if isinstance(value, dict):
        return ", ".join(f"{k}={fmt(v, digits)}" for k, v in value.items())
    return str(value)


def md_text(text):
    """Text from the run (names, messages) made safe for one Markdown table cell or line: control
    characters (terminal escapes, newlines) are written as visible escapes, pipes are escaped."""
    out = []
    for ch in str(text):
        code = ord(ch)
        if code < 0x20 or code == 0x7f or 0x80 <= code < 0xa0:
            out.append(f"\\x{code:02x}")
        elif ch in "|\\`<>":
            out.append("\\" + ch)
        else:
            out.append(ch)
    return "".join(out)


def relative_change(value, reference):
    if value is None or reference is None or not isinstance(value, (int, float)) or \
            not isinstance(reference, (int, float)) or reference == 0:
        return "–"
    change = 100.0 * (value - reference) / abs(reference)
    if not math.isfinite(change):
        return fmt(change)  # NaN (a failed set's cost), inf
    return f"{change:+.1f} %"


def md_table(header, rows):
    lines = ["| " + " | ".join(md_text(h) for h in header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(md_text(fmt(c)) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def channel_limits(summary):
    limits = {}
    for ch in (summary.get("plant") or {}).get("channels") or []:
        if isinstance(ch, dict) and "name" in ch and isinstance(ch.get("effort_limit"),
                                                                (int, float)):
            limits[ch["name"]] = float(ch["effort_limit"])
    return limits


def plotted_joints(traces, summary):
    """The tuned joints (tuned_joints) that the traces have, else the first three channels."""
    channels = []
    for trace in traces.values():
        for ch in trace_channels(trace):
            if ch not in channels:
                channels.append(ch)
    chosen = [j for j in tuned_joints(summary) if j in channels]
    return chosen or channels[:3]


# ----------------------------------------------------------------------------------------------
# Figures


class Figures:
    """Saves matplotlib figures in every requested format and remembers what was written."""

    def __init__(self, run_dir, formats, plt):
        self.dir = os.path.join(run_dir, "figures")
        self.formats = formats
        self.plt = plt
        self.written = []  # (name, caption)
        os.makedirs(self.dir, exist_ok=True)

    def save(self, fig, name, caption):
        for ext in self.formats:
            fig.savefig(os.path.join(self.dir, f"{name}.{ext}"), dpi=130, bbox_inches="tight")
        self.plt.close(fig)
        self.written.append((name, caption))


def tuning_runs(trials):
    """{(stage_index, stage, joint): [trial, ...] in iteration order} for tuning stages, in the
    order the study ran them (a sequential study tunes shoulder_pan, then shoulder_lift, ...)."""
    runs = {}
    for t in trials or []:  # journal order (by id)
        # A multi-case stage journals each case's episode too (case_name set); the candidate's
        # trial is its aggregate (case_name "").
        if t.get("stage") in TUNE_STAGES and not t.get("case_name"):
            runs.setdefault((t.get("stage_index", 0), t["stage"], t.get("joint") or ""),
                            []).append(t)
    for key in runs:
        runs[key].sort(key=lambda t: t.get("trial", 0))
    return dict(sorted(runs.items(), key=lambda kv: kv[0][0]))  # stable: keeps journal order


def best_so_far(costs):
    best, out = None, []
    for c in costs:
        if c is not None and (best is None or c < best):
            best = c
        out.append(best)
    return out


def plot_cost_vs_iteration(figures, runs):
    from matplotlib.ticker import MaxNLocator  # matplotlib is loaded by now

    plt = figures.plt
    n = len(runs)
    cols = min(n, 3)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 3.4 * rows), squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    # With several tuned sets (e.g. sequential and coupled tuning in one spec), each panel says
    # which set it tunes.
    sets = {run[0].get("controller_set") for run in runs.values() if run}
    for ax, ((stage_index, stage, joint), run) in zip(axes.flat, runs.items()):
        iterations = list(range(1, len(run) + 1))
        costs = [t["cost"] if t["ok"] else None for t in run]
        ok_x = [i for i, c in zip(iterations, costs) if c is not None]
        ok_y = [c for c in costs if c is not None]
        ax.plot(ok_x, ok_y, "o", color="tab:blue", markersize=4, label="trial cost")
        best = best_so_far(costs)
        bx = [i for i, b in zip(iterations, best) if b is not None]
        by = [b for b in best if b is not None]
        ax.step(bx, by, where="post", color="tab:orange", linewidth=1.8, label="best so far")
        if ok_y and min(ok_y) > 0 and max(ok_y) / min(ok_y) > 100:
            ax.set_yscale("log")
        failed = [i for i, t in zip(iterations, run) if not t["ok"]]
        if failed:
            # Failed trials have no cost: mark them on the upper edge of the axes.
            ax.plot(failed, [0.97] * len(failed), "x", color="tab:red", markersize=7,
                    markeredgewidth=2, transform=ax.get_xaxis_transform(), clip_on=False,
                    label=f"failed ({len(failed)})")
        title = joint or f"stage {stage_index}"
        if "+" in title:  # one search over several joints (tune, tune_coupled)
            title = f"{title.count('+') + 1} joints together"
        if len(sets) > 1 and run[0].get("controller_set"):
            title = f"{run[0]['controller_set']}: {title}"
        if by:
            title += f" (best {fmt(by[-1])})"
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("iteration")
        ax.set_ylabel("cost J")
        ax.set_xlim(0.5, len(run) + 0.5)
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="upper right" if not failed else "center right")
    fig.suptitle("Cost vs optimisation iteration", fontsize=11)
    fig.tight_layout()
    figures.save(fig, "cost_vs_iteration",
                 "Cost per optimisation iteration for each tuned joint, with the best so far; "
                 "failed trials are marked with red crosses on the upper edge.")


# Controller-set colours in set order (matplotlib's tab:blue, orange, green, purple, brown, pink),
# shared by the figures and the 3D replay.
SET_COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2"]


def set_style(index):
    return {"color": SET_COLOURS[index % len(SET_COLOURS)], "linewidth": 1.2}


def scenario_events(summary):
    """[(time, label)] from summary.plant.events when the core provides them (optional)."""
    events = []
    for e in (summary.get("plant") or {}).get("events") or []:
        if isinstance(e, dict) and isinstance(e.get("time"), (int, float)):
            events.append((float(e["time"]), str(e.get("label") or "")))
    return events


def mark_events(ax, events):
    for time, label in events:
        ax.axvline(time, color="grey", linestyle="-.", linewidth=0.8, alpha=0.7)
        if label:
            ax.text(time, 0.98, " " + label, transform=ax.get_xaxis_transform(), fontsize=6,
                    color="grey", va="top", rotation=90)


def plot_joint_signals(figures, traces, joints, signal, limits=None, events=()):
    plt = figures.plt
    fig, axes = plt.subplots(len(joints), 1, figsize=(9, 2.6 * len(joints)), sharex=True,
                             squeeze=False)
    for ax, joint in zip(axes[:, 0], joints):
        reference_drawn = False
        for i, (name, trace) in enumerate(traces.items()):
            column = f"{joint}.{signal}"
            if column not in trace:
                continue
            if signal == "q" and not reference_drawn and f"{joint}.q_ref" in trace:
                ax.plot(*decimate(trace["time"], trace[f"{joint}.q_ref"]), "--", color="black",
                        linewidth=1.0, label="reference")
                reference_drawn = True
            ax.plot(*decimate(trace["time"], trace[column]), label=name, **set_style(i))
        if limits and joint in limits:
            for sign in (1, -1):
                ax.axhline(sign * limits[joint], color="tab:red", linestyle=":", linewidth=1.0,
                           label="torque limit" if sign > 0 else None)
        mark_events(ax, events)
        ax.set_ylabel(f"{joint}\n" + ("angle [rad]" if signal == "q" else "effort [N·m]"),
                      fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("time [s]")
    return fig


def plot_angles(figures, traces, joints, events):
    fig = plot_joint_signals(figures, traces, joints, "q", events=events)
    fig.suptitle("Joint angles vs reference: " + " vs ".join(traces), fontsize=11)
    fig.tight_layout()
    figures.save(fig, "joint_angles",
                 "Joint angles and their references over time, " + " vs ".join(traces) + ".")


def plot_errors(figures, traces, joints, events):
    plt = figures.plt
    fig, axes = plt.subplots(len(joints), 1, figsize=(9, 2.3 * len(joints)), sharex=True,
                             squeeze=False)
    for ax, joint in zip(axes[:, 0], joints):
        for i, (name, trace) in enumerate(traces.items()):
            if f"{joint}.q" in trace and f"{joint}.q_ref" in trace:
                error = [r - q for r, q in zip(trace[f"{joint}.q_ref"], trace[f"{joint}.q"])]
                ax.plot(*decimate(trace["time"], error), label=name, **set_style(i))
        ax.axhline(0, color="black", linewidth=0.6)
        mark_events(ax, events)
        ax.set_ylabel(f"{joint}\nerror [rad]", fontsize=9)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle("Tracking error q_ref − q", fontsize=11)
    fig.tight_layout()
    figures.save(fig, "tracking_errors", "Tracking error q_ref − q over time.")


def plot_efforts(figures, traces, joints, limits, events):
    fig = plot_joint_signals(figures, traces, joints, "effort", limits, events)
    fig.suptitle("Control efforts: " + " vs ".join(traces), fontsize=11)
    fig.tight_layout()
    figures.save(fig, "control_efforts",
                 "Control efforts (joint torques) over time with the ±torque limit (dotted red).")


def nlpid_joints(traces):
    """{set name: [joint, ...]} for traces with <joint>.kp and <joint>.kd telemetry."""
    found = {}
    for name, trace in traces.items():
        joints = [ch for ch in trace_channels(trace)
                  if f"{ch}.kp" in trace and f"{ch}.kd" in trace]
        if joints:
            found[name] = joints
    return found


def plot_gains(figures, traces, gains):
    plt = figures.plt
    pairs = [(name, joint) for name, joints in gains.items() for joint in joints]
    fig, axes = plt.subplots(len(pairs), 2, figsize=(10, 2.4 * len(pairs)), sharex=True,
                             squeeze=False)
    for row, (name, joint) in enumerate(pairs):
        trace = traces[name]
        for col, gain in enumerate(("kp", "kd")):
            ax = axes[row, col]
            ax.plot(*decimate(trace["time"], trace[f"{joint}.{gain}"]), color="tab:green"
                    if gain == "kp" else "tab:purple", linewidth=1.2)
            label = "Kp(e(t))" if gain == "kp" else "Kd(e(t))"
            ax.set_ylabel(f"{joint}\n{label}", fontsize=9)
            ax.grid(True, alpha=0.3)
            if row == 0:
                ax.set_title(("Proportional" if gain == "kp" else "Derivative") + " gain" +
                             (f" ({name})" if len(gains) > 1 else ""), fontsize=10)
    for col in range(2):
        axes[-1, col].set_xlabel("time [s]")
    fig.suptitle("Nonlinear PID gains over time: " + ", ".join(gains), fontsize=11)
    fig.tight_layout()
    figures.save(fig, "nlpid_gains", "Gains Kp(e(t)) and Kd(e(t)) of the nonlinear PID joints.")


def bench_costs(trials):
    """{controller set: {case: cost or None (failed)}} from bench trials."""
    table = {}
    for t in trials or []:
        if not t.get("case_name"):
            continue
        cost = t["cost"] if t["ok"] else None
        cases = table.setdefault(t.get("controller_set") or "?", {})
        # Several trials per case (seeds): keep the list.
        cases.setdefault(t["case_name"], []).append(cost)
    return table


def bench_cases(costs):
    """Case names in the order the suite ran them (first appearance in the journal)."""
    cases = []
    for per_case in costs.values():
        for case in per_case:
            if case not in cases:
                cases.append(case)
    return cases


def short_case_label(case):
    """A grid case's name for an axis: 'scenario=../scenarios/hard_stop.yaml,payload.mass=1.0'
    becomes 'hard_stop mass=1.0' (scenarios and files by their stem, other keys by their last
    segment)."""
    parts = []
    for item in case.split(","):
        key, sep, value = item.partition("=")
        if not sep:
            parts.append(item)
            continue
        if key == "scenario" or "/" in value or value.endswith((".yaml", ".yml", ".urdf")):
            parts.append(os.path.splitext(os.path.basename(value))[0])
        else:
            parts.append(f"{key.rsplit('.', 1)[-1]}={value}")
    return " ".join(parts)


def median(values):
    values = sorted(values)
    if not values:
        return None
    mid = len(values) // 2
    return values[mid] if len(values) % 2 else 0.5 * (values[mid - 1] + values[mid])


def plot_bench(figures, costs, baseline):
    plt = figures.plt
    sets = baseline_first(costs, baseline)
    # Box plot over cases (finite costs only; failures counted in the labels).
    fig, ax = plt.subplots(figsize=(max(5, 1.6 * len(sets) + 2), 4))
    data, labels = [], []
    for s in sets:
        values = [c for runs in costs[s].values() for c in runs if c is not None]
        failures = sum(1 for runs in costs[s].values() for c in runs if c is None)
        data.append(values or [float("nan")])
        labels.append(s + (f"\n({failures} failed)" if failures else ""))
    ax.boxplot(data, showmeans=True)
    ax.set_xticks(range(1, len(labels) + 1), labels)
    finite = [v for d in data for v in d if math.isfinite(v)]
    if finite and min(finite) > 0 and max(finite) / min(finite) > 100:
        ax.set_yscale("log")
    ax.set_ylabel("cost J")
    ax.set_title("Cost over the suite's cases per controller set", fontsize=11)
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    figures.save(fig, "bench_cost_boxplot",
                 "Distribution of the cost over every case of the suite, per controller set "
                 "(box: quartiles, line: median, triangle: mean).")

    # Grouped bars per case (median over repeated trials of a case).
    cases = bench_cases(costs)
    width = 0.8 / max(1, len(sets))
    fig, ax = plt.subplots(figsize=(min(24, max(7, 0.3 * len(cases) * len(sets) + 2)), 5.5))
    top = max(finite) if finite else 1.0
    failed_labelled = False
    for i, s in enumerate(sets):
        xs, heights, failed_x = [], [], []
        for k, case in enumerate(cases):
            runs = costs[s].get(case, [])
            values = [c for c in runs if c is not None]
            x = k + (i - (len(sets) - 1) / 2) * width
            if values:
                xs.append(x)
                heights.append(median(values))
            if any(c is None for c in runs):
                failed_x.append(x)
        ax.bar(xs, heights, width=width, label=s, color=set_style(i)["color"])
        if failed_x:
            ax.plot(failed_x, [0.97] * len(failed_x), "x", color="tab:red", markersize=7,
                    markeredgewidth=2, transform=ax.get_xaxis_transform(), clip_on=False,
                    label=None if failed_labelled else "failed")
            failed_labelled = True
    ax.set_xticks(range(len(cases)), [short_case_label(c) for c in cases], rotation=55, ha="right",
                  fontsize=8)
    if finite and min(finite) > 0 and top / min(finite) > 100:
        ax.set_yscale("log")
    ax.set_ylabel("cost J")
    ax.set_title("Cost per case and controller set", fontsize=11)
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    figures.save(fig, "bench_cost_by_case",
                 "Cost of each case of the suite per controller set (median over repeated "
                 "trials; red crosses: failed trials).")


# ----------------------------------------------------------------------------------------------
# The report


METRIC_ORDER = ["cost", "iae", "ise", "itae", "overshoot", "rise_time", "settling_time",
                "peak_error_after_events", "max_abs_error", "peak_effort", "rms_effort",
                "saturated_fraction", "peak_effort_ratio", "min_clearance", "cost_error",
                "cost_effort"]


def key_metric_names(metric_maps, joints):
    """Metric names worth a row: totals and the plotted joints' figures, in a fixed order."""
    present = set()
    for m in metric_maps:
        present.update(k for k, v in m.items() if isinstance(v, (int, float)))
    names = []
    for base in METRIC_ORDER:
        if base in present:
            names.append(base)
        for joint in joints:
            if f"{base}.{joint}" in present:
                names.append(f"{base}.{joint}")
    return names


def stage_section(stage):
    lines = []
    index, kind = stage.get("index", "?"), stage.get("stage", "?")
    lines.append(f"### Stage {index}: {kind}")
    lines.append("")
    if kind in TUNE_STAGES and isinstance(stage.get("joints"), list):
        rows = []
        for j in stage["joints"]:
            rows.append([j.get("joint", "?"), j.get("best_cost"), j.get("trials"),
                         fmt(j.get("best_parameters") or {})])
        lines += [md_table(["joint", "best cost", "trials", "best parameters"], rows), ""]
    scalars = [(k, v) for k, v in stage.items()
               if k not in ("index", "stage", "joints") and not isinstance(v, (dict, list))]
    if scalars:
        lines += [md_table(["key", "value"], [[k, v] for k, v in scalars]), ""]
    nested = {k: v for k, v in stage.items()
              if k not in ("index", "stage", "joints") and isinstance(v, (dict, list))}
    if nested:
        # A backtick (only possible inside a JSON string) is written as its JSON escape, so no name
        # can close the code fence.
        text = json.dumps(nested, indent=1, sort_keys=True).replace("`", "\\u0060")
        if len(text) > 4000:
            text = text[:4000] + "\n... (truncated; see summary.json)"
        lines += ["<details><summary>stage details</summary>", "", "```json", text, "```", "",
                  "</details>", ""]
    return lines


def tuning_table(runs):
    rows = []
    for (stage_index, stage, joint), run in runs.items():
        costs = [t["cost"] if t["ok"] else None for t in run]
        ok = [c for c in costs if c is not None]
        best = min(ok) if ok else None
        best_at = costs.index(best) + 1 if ok else None
        first = costs[0] if costs else None
        rows.append([joint or "–", stage_index, len(run), len(run) - len(ok), first, best,
                     best_at, relative_change(best, first)])
    return md_table(["joint", "stage", "iterations", "failed", "first cost", "best cost",
                     "best at iteration", "best vs first"], rows)


def compare_section(compare, joints, baseline):
    names = baseline_first(compare, baseline)
    metric_maps = []
    for n in names:
        entry = compare[n] if isinstance(compare[n], dict) else {}
        metrics = dict(entry.get("metrics") or {})
        if "cost" in entry:
            metrics["cost"] = entry["cost"]
        metric_maps.append(metrics)
    rows = []
    for key in key_metric_names(metric_maps, joints):
        row = [key] + [m.get(key) for m in metric_maps]
        if len(names) > 1:
            row += [relative_change(m.get(key), metric_maps[0].get(key)) for m in metric_maps[1:]]
        rows.append(row)
    header = ["metric"] + names + [f"{n} vs {names[0]}" for n in names[1:]]
    lines = [md_table(header, rows), ""]
    all_keys = sorted({k for m in metric_maps for k in m})
    if len(all_keys) > len(rows):
        lines += ["<details><summary>all metrics</summary>", "",
                  md_table(["metric"] + names, [[k] + [m.get(k) for m in metric_maps]
                                                for k in all_keys]), "", "</details>", ""]
    return lines


ROLE_TITLES = {"train": "Training cases", "held_out": "Held-out cases", "cases": "Cases"}


def case_roles_section(cases):
    """A compare stage's cases: per role (train, held out) the sets' mean, median and worst J,
    IAE, peak error after base events, time at the torque limit and wins/losses against the
    baseline; then J per case, held-out cases marked."""
    tables = cases.get("tables") or {}
    baseline = cases.get("baseline", "?")
    lines = []
    # summary.json's objects are sorted by key: training cases first, as the spec declares them.
    roles = [r for r in ROLE_TITLES if r in tables] + [r for r in tables if r not in ROLE_TITLES]
    for role in roles:
        table = tables[role]
        if not isinstance(table, list):
            continue
        lines += [f"### {md_text(ROLE_TITLES.get(role, role))} (against {md_text(baseline)})", ""]
        rows = []
        for r in table:
            if not isinstance(r, dict):
                continue
            wl = "" if "wins" not in r else f"{r.get('wins')} / {r.get('losses')}"
            rows.append([r.get("controller_set"), r.get("episodes"), r.get("failures"),
                         r.get("cost_mean"), r.get("cost_median"), r.get("cost_worst"),
                         "" if "cost_change_vs_baseline" not in r else
                         f"{100 * r['cost_change_vs_baseline']:+.1f} %",
                         r.get("iae_mean"), r.get("peak_error_after_events_mean"),
                         r.get("saturated_fraction_mean"), wl])
        lines += [md_table(["set", "episodes", "failed", "J mean", "J median", "J worst",
                            "mean vs baseline", "IAE mean", "peak error after events",
                            "time at torque limit", "wins / losses"], rows), ""]
    results = [r for r in cases.get("results") or [] if isinstance(r, dict)]
    sets = []
    for r in results:
        if r.get("controller_set") not in sets:
            sets.append(r.get("controller_set"))
    per_case = {}
    for r in results:
        label = r.get("case", "?") + (f" #{r['seed_index']}" if r.get("seed_index") else "")
        per_case.setdefault((r.get("role", ""), label), {})[r.get("controller_set")] = r.get("cost")
    if per_case:
        rows = []
        for (role, label), costs in per_case.items():
            mark = " (held out)" if role == "held_out" else ""
            rows.append([md_text(label) + mark] + [costs.get(s) for s in sets] +
                        [relative_change(costs.get(s), costs.get(baseline))
                         for s in sets if s != baseline])
        lines += ["### J per case", "",
                  md_table(["case"] + sets + [f"{s} vs {baseline}" for s in sets if s != baseline],
                           rows), ""]
    return lines


def bench_case_table(costs, baseline):
    """Median cost per case and controller set, with the change against the baseline set."""
    sets = baseline_first(costs, baseline)
    has_baseline = baseline in costs
    header = ["case"] + sets + [f"{s} vs {baseline}" for s in sets if has_baseline and
                                s != baseline]
    rows = []
    for case in bench_cases(costs):
        medians, row = {}, [case]
        for s in sets:
            runs = costs[s].get(case, [])
            values = [c for c in runs if c is not None]
            failed = len(runs) - len(values)
            medians[s] = median(values)
            cell = fmt(medians[s])
            if failed:
                cell += f" ({failed} failed)"
            row.append(cell if runs else "–")
        if has_baseline:
            row += [relative_change(medians[s], medians[baseline]) for s in sets if s != baseline]
        rows.append(row)
    return [md_table(header, rows), ""]


def bench_section(summary):
    table = summary.get("table") or []
    baseline = summary.get("baseline")
    if not table:
        return ["The summary has no bench table.", ""]
    columns = ["controller_set", "cost_mean", "cost_median", "cost_worst", "failures"]
    extra = []
    for row in table:
        for k, v in row.items():
            if k not in columns and k not in extra and not isinstance(v, (dict, list)):
                extra.append(k)
    # Keep the main table readable: aggregate metrics (no per-joint dot) first, at most 8 more
    # columns; everything is in the full table below it.
    shown = ([k for k in extra if "." not in k] + [k for k in extra if "." in k])[:8]
    base_row = next((r for r in table if r.get("controller_set") == baseline), None)
    header = columns + shown + ([f"cost_mean vs {baseline}"] if base_row else [])
    rows = []
    for r in table:
        row = [r.get(c) for c in columns + shown]
        if base_row:
            row.append(relative_change(r.get("cost_mean"), base_row.get("cost_mean")))
        rows.append(row)
    lines = [md_table(header, rows), ""]
    if len(shown) < len(extra):
        names = [r.get("controller_set", "?") for r in table]
        lines += ["<details><summary>all columns</summary>", "",
                  md_table(["column"] + [str(n) for n in names],
                           [[k] + [r.get(k) for r in table] for k in columns[1:] + extra]),
                  "", "</details>", ""]
    return lines


def case_cost_rows(cases):
    """[(label, role, {set: cost or None}), ...] of a compare stage's case results, in the
    stage's order, and the sets in the order they first appear."""
    rows, sets, index = [], [], {}
    for r in (cases.get("results") or []):
        if not isinstance(r, dict):
            continue
        s = r.get("controller_set")
        if s not in sets:
            sets.append(s)
        label = str(r.get("case", "?")) + (f" #{r['seed_index']}" if r.get("seed_index") else "")
        key = (r.get("role", ""), label)
        if key not in index:
            index[key] = len(rows)
            rows.append((label, r.get("role", ""), {}))
        cost = r.get("cost")
        rows[index[key]][2][s] = cost if isinstance(cost, (int, float)) else None
    return rows, sets


def plot_case_costs(figures, stages):
    """J per case of every compare stage on cases, per set, held-out cases on a grey band."""
    plt = figures.plt
    for stage in stages:
        cases = stage.get("cases") if isinstance(stage, dict) else None
        if stage.get("stage") != "compare" or not isinstance(cases, dict):
            continue
        rows, sets = case_cost_rows(cases)
        if not rows:
            continue
        width = 0.8 / max(1, len(sets))
        fig, ax = plt.subplots(figsize=(min(24, max(7, 0.35 * len(rows) * len(sets) + 2)), 5))
        for k, (_, role, _) in enumerate(rows):
            if role == "held_out":
                ax.axvspan(k - 0.5, k + 0.5, color="0.9", zorder=0)
        for i, s in enumerate(sets):
            xs = [k + (i - (len(sets) - 1) / 2) * width for k in range(len(rows))]
            heights = [row[2].get(s) for row in rows]
            ax.bar([x for x, h in zip(xs, heights) if h is not None],
                   [h for h in heights if h is not None], width, label=str(s), zorder=2)
            for x, h in zip(xs, heights):
                if h is None:
                    ax.text(x, 0, "x", ha="center", va="bottom", color="red", zorder=3)
        ax.set_xticks(range(len(rows)),
                      [label + (" (held out)" if role == "held_out" else "")
                       for label, role, _ in rows], rotation=60, ha="right", fontsize=8)
        finite = [h for row in rows for h in row[2].values() if h is not None and h > 0]
        if finite and max(finite) / min(finite) > 100:
            ax.set_yscale("log")
        ax.set_ylabel("cost J")
        ax.set_title("Cost per case (grey: held-out cases, never tuned on)", fontsize=11)
        ax.legend(fontsize=8)
        ax.grid(True, axis="y", alpha=0.3)
        fig.tight_layout()
        figures.save(fig, f"case_costs_stage{stage.get('index', 0)}",
                     "J per case and controller set of the compare stage on cases; held-out "
                     "cases (grey band, labelled) were never used for tuning; x: a failed "
                     "episode.")


def figure_lines(figures, name):
    for written, caption in figures.written:
        if written == name:
            links = " ".join(f"[{ext.upper()}](figures/{name}.{ext})" for ext in figures.formats)
            first = "png" if "png" in figures.formats else figures.formats[0]
            return [f"![{name}](figures/{name}.{first})", "", f"*{caption}* ({links})", ""]
    return []


def leaderboard_stages(summary):
    """The compare stages on cases, in order; a run with two or more gets a leaderboard."""
    return [st for st in summary.get("stages") or [] if isinstance(st, dict)
            and st.get("stage") == "compare" and isinstance(st.get("cases"), dict)]


def episode_figures(result):
    """J, IAE, the worst joint's peak error after events, the RMS over joints of each joint's RMS
    effort and the worst joint's fraction of the episode at its torque limit, from one compare
    result (the standard metrics of simtune/metrics.hpp)."""
    metrics = result.get("metrics") or {} if isinstance(result, dict) else {}

    def per_joint(prefix):
        return [v for k, v in metrics.items() if k.startswith(prefix + ".")
                and k.count(".") == 1 and isinstance(v, (int, float))]
    peaks, rms, saturated = (per_joint("peak_error_after_events"), per_joint("rms_effort"),
                             per_joint("saturated_fraction"))
    return [result.get("cost") if isinstance(result, dict) else None, metrics.get("iae"),
            max(peaks) if peaks else None,
            math.sqrt(sum(v * v for v in rms) / len(rms)) if rms else None,
            max(saturated) if saturated else None]


def leaderboard_columns(stages):
    """One (label, table rows by set) per compare stage and role."""
    columns = []
    for st in stages:
        cases = st["cases"]
        names = cases.get("names") or {}
        tables = cases.get("tables") or {}
        for role in [r for r in ROLE_TITLES if r in tables] + \
                [r for r in tables if r not in ROLE_TITLES]:
            table = tables[role]
            if not isinstance(table, list):
                continue
            count = len(names.get(role) or [])
            label = f"stage {st.get('index', '?')} {ROLE_TITLES.get(role, role).lower()}" + \
                (f" ({count})" if count else "")
            columns.append((label, {r.get("controller_set"): r for r in table
                                    if isinstance(r, dict)}))
    return columns


def leaderboard_section(summary):
    """One table of every set: the episode of the first compare stage on cases (J, IAE, peak error
    after base events, RMS effort, time at the torque limit), and for each compare stage's role
    the mean J and the wins / losses against the stage's baseline, case by case; ranked by the
    episode's J."""
    stages = leaderboard_stages(summary)
    if len(stages) < 2:
        return []
    first = stages[0]
    results = first.get("results") or {}
    sets = list(first.get("controllers") or results.keys())
    columns = leaderboard_columns(stages)
    baseline = first["cases"].get("baseline", sets[0] if sets else "?")
    ranked = sorted(sets, key=lambda n: (not isinstance(episode_figures(results.get(n))[0],
                                                        (int, float)),
                                         episode_figures(results.get(n))[0] or 0))
    rows = []
    for rank, name in enumerate(ranked, 1):
        figures = episode_figures(results.get(name))
        row = [rank, name] + figures[:4] + \
            [None if figures[4] is None else f"{100 * figures[4]:.2f} %"]
        for _, table in columns:
            r = table.get(name) or {}
            wl = "" if "wins" not in r else f" ({r.get('wins')}/{r.get('losses')})"
            failed = f", {r.get('failures')} failed" if r.get("failures") else ""
            row.append(f"{fmt(r.get('cost_mean'))}{wl}{failed}" if r else "")
        rows.append(row)
    header = ["rank", "set", "J (episode)", "IAE", "peak error after events [rad]",
              "RMS effort [N·m]", "time at torque limit"] + \
        [f"J mean, {label} (wins/losses vs {baseline})" for label, _ in columns]
    return ["## Leaderboard", "",
            "Every set on the spec's episode (first compare stage on cases) and the mean J of "
            "each compare stage's cases, with the cases won and lost against "
            f"{md_text(baseline)} on the same episode; ranked by the episode's J.", "",
            md_table(header, rows), ""]


def plot_leaderboard(figures, summary):
    """Mean J per set and compare stage/role, relative to the baseline's."""
    plt = figures.plt
    stages = leaderboard_stages(summary)
    columns = leaderboard_columns(stages)
    if not columns:
        return
    baseline = stages[0]["cases"].get("baseline")
    sets = list(stages[0].get("controllers") or [])
    fig, ax = plt.subplots(figsize=(max(8, 0.9 * len(sets) + 3), 5))
    width = 0.8 / len(columns)
    for c, (label, table) in enumerate(columns):
        reference = (table.get(baseline) or {}).get("cost_mean")
        values = []
        for name in sets:
            v = (table.get(name) or {}).get("cost_mean")
            values.append(v / reference if isinstance(v, (int, float)) and reference else math.nan)
        ax.bar([i + (c - (len(columns) - 1) / 2) * width for i in range(len(sets))], values,
               width, label=label, color=f"C{c % 10}")
    ax.axhline(1.0, color="black", linewidth=0.8)
    ax.set_yscale("log")
    ticks = [t for t in (0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0) if ax.get_ylim()[0] <= t <= ax.get_ylim()[1]]
    ax.set_yticks(ticks, [f"{t:g}" for t in ticks])
    ax.minorticks_off()
    ax.set_xticks(range(len(sets)), sets, rotation=35, ha="right", fontsize=8)
    ax.set_ylabel(f"mean J / mean J of {baseline}")
    ax.set_title("Leaderboard: mean J per suite, relative to the baseline", fontsize=11)
    ax.legend(fontsize=7)
    fig.tight_layout()
    figures.save(fig, "leaderboard",
                 "mean J of every set on each compare stage's cases (role), divided by the "
                 "baseline's; below 1 is better (log scale)")


def write_report(run_dir, summary, trials, traces, trace_problems, figures, notes):
    kind = summary.get("kind", "run")
    joints = plotted_joints(traces, summary) if traces else tuned_joints(summary)
    title = md_text(summary.get("name", os.path.basename(run_dir)))
    lines = [f"# simtune {md_text(kind)} report: {title}", ""]
    info = [["kind", kind], ["name", summary.get("name")], ["seed", summary.get("seed")],
            ["spec hash", summary.get("spec_hash")],
            ["simtune version", summary.get("simtune_version")],
            ["wall time [s]", summary.get("wall_seconds")], ["trials", summary.get("trials")]]
    # A run's summary gets `failed` when the run ends (finished or stopped by a failure); one
    # without it was written after a stage of a run that was then killed, or is still going.
    interrupted = kind == "run" and "failed" not in summary
    journal_trials = len(trials) if trials is not None else None
    if journal_trials is not None and journal_trials != summary.get("trials"):
        info[-1][1] = f"{summary.get('trials')} in summary.json, {journal_trials} in the journal"
    lines += [md_table(["", ""], [[k, v] for k, v in info if v is not None]), ""]
    if interrupted:
        done = len(summary.get("stages") or [])
        lines += ["**This run did not finish.** summary.json was written after stage "
                  f"{done} and the run stopped (it was killed, or it is still running); the "
                  "stages below are the finished ones, the journal holds "
                  f"{journal_trials if journal_trials is not None else 'no'} trials. Continue it "
                  "with `simtune run SPEC --out DIR --resume`.", ""]

    plant = summary.get("plant") or {}
    if plant:
        lines += ["## Plant", "", f"Plugin: {md_text(plant.get('plugin', '?'))}", ""]
        channels = [c for c in plant.get("channels") or [] if isinstance(c, dict)]
        if channels:
            lines += [md_table(["channel", "effort limit"],
                               [[c.get("name"), c.get("effort_limit")] for c in channels]), ""]

    runs = tuning_runs(trials)
    if kind == "bench":
        lines += ["## Benchmark", ""] + bench_section(summary)
        costs = bench_costs(trials)
        if costs:
            lines += ["### Cost per case (median over repeated trials)", ""]
            lines += bench_case_table(costs, summary.get("baseline"))
        lines += figure_lines(figures, "bench_cost_boxplot")
        lines += figure_lines(figures, "bench_cost_by_case")
    else:
        stages = summary.get("stages") or []
        lines += ["## Stages", ""]
        if not stages:
            lines += ["The summary lists no stages.", ""]
        for stage in stages:
            if isinstance(stage, dict):
                lines += stage_section(stage)

        lines += ["## Optimisation", ""]
        if runs:
            lines += [tuning_table(runs), ""] + figure_lines(figures, "cost_vs_iteration")

        lines += leaderboard_section(summary)
        lines += figure_lines(figures, "leaderboard")
        lines += ["## Comparison", ""]
        compare = summary.get("compare") or {}
        if compare:
            lines += compare_section(compare, joints, baseline_set(summary))
        for stage in stages:
            if isinstance(stage, dict) and isinstance(stage.get("cases"), dict) \
                    and stage.get("stage") == "compare":
                lines += case_roles_section(stage["cases"])
                lines += figure_lines(figures, f"case_costs_stage{stage.get('index', 0)}")
        for name in ("joint_angles", "tracking_errors", "control_efforts", "nlpid_gains"):
            lines += figure_lines(figures, name)

    if notes or trace_problems:
        lines += ["## Skipped", ""] + [f"- {md_text(n)}" for n in notes + trace_problems] + [""]
    path = os.path.join(run_dir, "report.md")
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines).rstrip() + "\n")
    return path


# ----------------------------------------------------------------------------------------------


def import_matplotlib():
    try:
        import matplotlib
        matplotlib.use("Agg")  # files only; no display needed
        import matplotlib.pyplot as plt
    except ImportError as e:
        print(f"simtune report: matplotlib is not available to {sys.executable} ({e}); "
              "install python3-matplotlib (scripts/setup.sh)", file=sys.stderr)
        sys.exit(EXIT_NO_MATPLOTLIB)
    plt.rcParams.update({"svg.hashsalt": "simtune", "path.simplify": True})
    return plt


def main(argv=None):
    parser = argparse.ArgumentParser(description="Draw simtune figures and write report.md.")
    parser.add_argument("dir", help="run or bench directory (has summary.json)")
    parser.add_argument("--formats", default="png,svg",
                        help="comma-separated figure formats (default: png,svg)")
    parser.add_argument("-q", "--quiet", action="store_true", help="print nothing on success")
    args = parser.parse_args(argv)
    formats = [f.strip().lower() for f in args.formats.split(",") if f.strip()]
    unknown = [f for f in formats if f not in ("png", "svg", "pdf")]
    if not formats or unknown:
        print(f"simtune report: --formats '{args.formats}': allowed formats are png, svg, pdf",
              file=sys.stderr)
        return EXIT_BAD_INPUT

    try:
        summary = load_summary(args.dir)
    except BadInput as e:
        print(f"simtune report: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    plt = import_matplotlib()

    run_dir = args.dir
    kind = summary.get("kind", "run")
    trials = load_trials(run_dir)
    try:
        figures = Figures(run_dir, formats, plt)
    except OSError as e:
        print(f"simtune report: cannot create '{os.path.join(run_dir, 'figures')}': "
              f"{e.strerror}; give a directory you can write to", file=sys.stderr)
        return EXIT_BAD_INPUT
    notes, failures = [], []

    def draw(what, function, *fargs):
        try:
            function(figures, *fargs)
        except Exception as e:  # one broken figure must not lose the others
            failures.append(f"{what}: {type(e).__name__}: {e}")
            plt.close("all")

    if trials is None:
        notes.append("no journal.sqlite: the cost-vs-iteration and bench figures are skipped")

    traces, trace_problems = {}, []
    if kind == "bench":
        costs = bench_costs(trials)
        if costs:
            draw("bench cost figures", plot_bench, costs, summary.get("baseline"))
        elif trials is not None:
            notes.append("the journal holds no bench trials (no case_name): bench figures skipped")
    else:
        runs = tuning_runs(trials)
        if runs:
            draw("cost vs iteration", plot_cost_vs_iteration, runs)
        elif trials is not None:
            notes.append("no tune or tune_sequential trials in the journal: the cost-vs-iteration "
                         "figure is skipped")
        if any(isinstance(st, dict) and st.get("stage") == "compare"
               and isinstance(st.get("cases"), dict) for st in summary.get("stages") or []):
            draw("case costs", plot_case_costs, summary.get("stages") or [])
        if len(leaderboard_stages(summary)) >= 2:
            draw("leaderboard", plot_leaderboard, summary)
        traces, trace_problems = load_compare_traces(run_dir, summary)
        joints = plotted_joints(traces, summary)
        if traces and joints:
            events = scenario_events(summary)
            draw("joint angles", plot_angles, traces, joints, events)
            draw("tracking errors", plot_errors, traces, joints, events)
            draw("control efforts", plot_efforts, traces, joints, channel_limits(summary), events)
            gains = nlpid_joints(traces)
            if gains:
                draw("NLPID gains", plot_gains, traces, gains)
            else:
                notes.append("no trace has <joint>.kp and <joint>.kd telemetry: the nonlinear "
                             "PID gain figure is skipped")
        else:
            notes.append("no compare traces (traces/compare_<set>.csv): the angle, error, effort "
                         "and gain figures are skipped")

    for f in failures:
        notes.append("figure failed: " + f)
        log("figure failed: " + f)
    try:
        report = write_report(run_dir, summary, trials, traces, trace_problems, figures, notes)
    except OSError as e:
        print(f"simtune report: cannot write '{os.path.join(run_dir, 'report.md')}': "
              f"{e.strerror}", file=sys.stderr)
        return EXIT_BAD_INPUT
    try:
        page, page_problems = write_html_report(run_dir, summary, traces, report)
    except OSError as e:
        print(f"simtune report: cannot write '{os.path.join(run_dir, 'report.html')}': "
              f"{e.strerror}", file=sys.stderr)
        return EXIT_BAD_INPUT
    for p in page_problems:
        log(p)
    if not args.quiet:
        for name, _ in figures.written:
            for ext in formats:
                print(os.path.join(figures.dir, f"{name}.{ext}"))
        print(report)
        print(page)
    return EXIT_PARTIAL if failures or page_problems else EXIT_OK


def write_html_report(run_dir, summary, traces, report_md):
    """report.html: report.md's content and the 3D replay of the recorded episodes
    (html_report.py); returns its path and the problems met."""
    here = os.path.dirname(os.path.abspath(__file__))
    if here not in sys.path:
        sys.path.insert(0, here)
    sys.dont_write_bytecode = True  # no __pycache__ in the source or install tree
    import html_report  # next to this script, installed with it

    notes, problems = [], []
    if summary.get("kind") == "bench":
        episodes = html_report.bench_episodes(run_dir, load_trace, SET_COLOURS, notes, problems)
    else:
        episodes = html_report.run_episodes(summary, traces, SET_COLOURS, notes, problems)
    with open(report_md, encoding="utf-8") as f:
        markdown = f.read()
    title = f"simtune {summary.get('kind', 'run')} report: " \
            f"{summary.get('name', os.path.basename(os.path.abspath(run_dir)))}"
    path, page_problems = html_report.write_html(run_dir, title, markdown, episodes,
                                                 notes + problems)
    return path, problems + page_problems


if __name__ == "__main__":
    sys.exit(main())
