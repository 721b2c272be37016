#!/usr/bin/python3
"""Tests of simtune_report.py on run and bench directories generated here.

Run with Debian's interpreter (it has python3-matplotlib):
  /usr/bin/python3 core/report/tests/test_simtune_report.py
"""

import importlib.util
import json
import math
import os
import re
import sqlite3
import struct
import subprocess
import sys
import tempfile
import unittest

sys.dont_write_bytecode = True  # keep the source tree clean when the script is imported

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(os.path.dirname(HERE), "simtune_report.py")
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"

UR5_JOINTS = ["shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"]
LIMITS = [150, 150, 150, 28, 28, 28]
TUNED = ["shoulder_pan", "shoulder_lift", "elbow"]


def second_order_step(zeta, omega, t):
    if t <= 0:
        return 0.0
    root = math.sqrt(1 - zeta * zeta)
    return 1 - math.exp(-zeta * omega * t) / root * math.sin(omega * root * t + math.acos(zeta))


def write_trace(path, zeta, nlpid, duration=6.0, dt=1e-3):
    """A trace with steps of the three study joints; nlpid adds <ch>.kp / <ch>.kd telemetry."""
    header = ["time"]
    for ch in UR5_JOINTS:
        header += [f"{ch}.q", f"{ch}.q_ref", f"{ch}.qd", f"{ch}.effort"]
    for ch in UR5_JOINTS:
        if nlpid and ch in TUNED:
            header += [f"{ch}.kp", f"{ch}.kd"]
        else:
            header += [f"{ch}.p", f"{ch}.i", f"{ch}.d", f"{ch}.u"]
    header += ["base_x", "clearance"]
    n = int(round(duration / dt)) + 1
    with open(path, "w", encoding="utf-8") as f:
        f.write(",".join(header) + "\n")
        for k in range(n):
            t = k * dt
            row = [t]
            telemetry = []
            for j, ch in enumerate(UR5_JOINTS):
                size = 0.5 * (j + 1) if ch in TUNED else 0.0
                t_step = 1.0 + j
                ref = size if t >= t_step else 0.0
                q = size * second_order_step(zeta, 4.0, t - t_step)
                e = ref - q
                effort = max(-LIMITS[j], min(LIMITS[j], 400 * e))
                row += [q, ref, 0.0, effort]
                if nlpid and ch in TUNED:
                    kp = 300 - (300 - 100) / math.cosh(5 * e)
                    kd = 20 * math.exp(-3 * e * e)
                    telemetry += [kp, kd]
                else:
                    telemetry += [200 * e, 0.0, 0.0, 200 * e]
            row += telemetry + [0.5 * t, 0.4 - 0.01 * t]
            f.write(",".join(f"{v:.9g}" for v in row) + "\n")


def create_journal(path):
    db = sqlite3.connect(path)
    # The journal's own table (core/src/store/journal.cpp), its UNIQUE key included: a fixture
    # that could hold two rows the journal cannot would test a report of an impossible run.
    db.execute("CREATE TABLE trials(id INTEGER PRIMARY KEY, stage_index INTEGER NOT NULL, stage "
               "TEXT NOT NULL, trial INTEGER NOT NULL, joint TEXT NOT NULL, controller_set TEXT "
               "NOT NULL, case_name TEXT NOT NULL, parameters TEXT NOT NULL, ok INTEGER NOT NULL, "
               "cost REAL, reason TEXT NOT NULL, message TEXT NOT NULL, metrics TEXT NOT NULL, "
               "wall_seconds REAL NOT NULL, "
               "UNIQUE(stage_index, joint, trial, case_name, controller_set))")
    return db


def insert_trial(db, stage_index, stage, trial, joint, controller_set, case_name, ok, cost,
                 parameters=None, reason="", metrics=None):
    db.execute("INSERT INTO trials(stage_index, stage, trial, joint, controller_set, case_name, "
               "parameters, ok, cost, reason, message, metrics, wall_seconds) VALUES "
               "(?,?,?,?,?,?,?,?,?,?,?,?,?)",
               (stage_index, stage, trial, joint, controller_set, case_name,
                json.dumps(parameters or {}), 1 if ok else 0, cost, reason,
                "" if ok else "joint shoulder_lift diverged", json.dumps(metrics or {}), 0.5))


def tuning_costs(joint_index):
    """20 costs for a joint, with known failures (None) at trials 4 and 11 of the first joint."""
    costs = []
    for k in range(20):
        base = 1000.0 * (joint_index + 1)
        costs.append(base * (1.5 + math.sin(1.7 * k + joint_index)) / (1 + 0.1 * k))
    if joint_index == 0:
        costs[3] = None
        costs[10] = None
    return costs


def make_run_dir(root, with_traces=True, with_journal=True):
    os.makedirs(root, exist_ok=True)
    best = {}
    if with_journal:
        db = create_journal(os.path.join(root, "journal.sqlite"))
        for j, joint in enumerate(TUNED):
            costs = tuning_costs(j)
            for k, cost in enumerate(costs):
                insert_trial(db, 1, "tune_sequential", k, joint, "tuned", "", cost is not None,
                             cost, {"kp_min": 0.5, "kp_max": 2.0},
                             "" if cost is not None else "diverged")
            finite = [c for c in costs if c is not None]
            best[joint] = (min(finite), costs.index(min(finite)) + 1)
        for i, name in enumerate(["baseline", "tuned"]):
            insert_trial(db, 2, "compare", 0, "", name, "", True, 5000.0 - 1000 * i)
        db.commit()
        db.close()
    summary = {
        "kind": "run", "name": "paper-grab-and-go", "seed": 7, "spec_hash": "abc123",
        "simtune_version": "0.1.0", "wall_seconds": 12.5, "trials": 62, "failed": False,
        "plant": {"plugin": "simbody.mobile_manipulator",
                  "events": [{"time": 4.0, "label": "base_stop"}, {"time": 6.5, "label": "turn"}],
                  "channels": [{"name": n, "effort_limit": l}
                               for n, l in zip(UR5_JOINTS, LIMITS)]},
        "stages": [
            # The writer's shape (docs/schemas/run_summary.schema.json, calibrate_stage).
            {"index": 0, "stage": "calibrate", "controllers": ["baseline"],
             "results": {"baseline": [
                 {"member": 0, "plugin": "pid", "wall_seconds": 1.5, "episodes": 9,
                  "parameters": {"kp": [200.0], "ki": [10.0], "kd": [5.0]},
                  "report": {"table": {"header": ["joint", "Ku"],
                                       "rows": [["shoulder_pan", "333.3"]]}}}]}},
            {"index": 1, "stage": "tune_sequential",
             "joints": [{"joint": j, "best_cost": best.get(j, (None,))[0],
                         "best_parameters": {"kp_min": 0.5, "tau_p": 3.0}, "trials": 20}
                        for j in TUNED]},
            {"index": 2, "stage": "compare", "controllers": ["baseline", "tuned"]},
        ],
        "compare": {
            "baseline": {"cost": 5000.0, "metrics": {"iae": 2.0, "iae.shoulder_pan": 0.5,
                                                     "overshoot.elbow": 0.3}},
            "tuned": {"cost": 4000.0, "metrics": {"iae": 1.5, "iae.shoulder_pan": 0.25,
                                                  "overshoot.elbow": 0.1}},
        },
    }
    with open(os.path.join(root, "summary.json"), "w", encoding="utf-8") as f:
        json.dump(summary, f, indent=1)
    if with_traces:
        os.makedirs(os.path.join(root, "traces"), exist_ok=True)
        write_trace(os.path.join(root, "traces", "compare_baseline.csv"), 0.3, nlpid=False)
        write_trace(os.path.join(root, "traces", "compare_tuned.csv"), 0.8, nlpid=True)
    return best


BENCH_SETS = ["baseline", "tuned"]
BENCH_CASES = [f"payload_{m}kg" for m in (0, 1, 2.5, 3.5, 5)]


def make_bench_dir(root):
    os.makedirs(root, exist_ok=True)
    db = create_journal(os.path.join(root, "journal.sqlite"))
    for s, name in enumerate(BENCH_SETS):
        for c, case in enumerate(BENCH_CASES):
            failed = name == "tuned" and case == "payload_5kg"
            insert_trial(db, 0, "bench", 0, "", name, case, not failed,
                         None if failed else 1000.0 * (c + 1) * (1.0 - 0.2 * s))
    db.commit()
    db.close()
    summary = {"kind": "bench", "name": "grab_and_go_robustness", "seed": 3, "trials": 10,
               "wall_seconds": 3.0, "baseline": "baseline",
               "table": [{"controller_set": "baseline", "cost_mean": 3000.0, "cost_median": 3000.0,
                          "cost_worst": 5000.0, "failures": 0, "iae": 2.0},
                         {"controller_set": "tuned", "cost_mean": 2000.0, "cost_median": 2000.0,
                          "cost_worst": 3200.0, "failures": 1, "iae": 1.5}]}
    with open(os.path.join(root, "summary.json"), "w", encoding="utf-8") as f:
        json.dump(summary, f)


def run_report(run_dir, env=None, options=()):
    return subprocess.run([sys.executable, SCRIPT, *options, "--", run_dir], capture_output=True,
                          text=True, env=env, timeout=300)


def write_summary(root, summary):
    with open(os.path.join(root, "summary.json"), "w", encoding="utf-8") as f:
        json.dump(summary, f)


def png_size(path):
    """(width, height) from the IHDR chunk; fails the test unless the file is a PNG."""
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != PNG_MAGIC or head[12:16] != b"IHDR":
        raise AssertionError(f"{path} is not a PNG (starts with {head[:8]!r})")
    return struct.unpack(">II", head[16:24])


class ReportOnRunDirectory(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = os.path.join(cls.tmp.name, "run")
        cls.best = make_run_dir(cls.dir)
        cls.result = run_report(cls.dir)
        with open(os.path.join(cls.dir, "report.md"), encoding="utf-8") as f:
            cls.report = f.read()

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_exit_code_is_zero(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)

    def test_every_figure_is_a_png_and_an_svg_referenced_by_the_report(self):
        for name in ("cost_vs_iteration", "joint_angles", "tracking_errors", "control_efforts",
                     "nlpid_gains"):
            with self.subTest(figure=name):
                png = os.path.join(self.dir, "figures", name + ".png")
                width, height = png_size(png)
                self.assertGreater(width, 300)
                self.assertGreater(height, 200)
                with open(os.path.join(self.dir, "figures", name + ".svg"),
                          encoding="utf-8") as f:
                    self.assertIn("<svg", f.read(4096))
                self.assertIn(f"](figures/{name}.png)", self.report)
                self.assertIn(f"(figures/{name}.svg)", self.report)

    def test_tuning_runs_keep_the_study_order(self):
        rows = [l.split("|")[1].strip() for l in self.report.splitlines()
                if l.startswith("| ") and l.split("|")[1].strip() in TUNED and "| 1 |" in l]
        self.assertEqual(rows, TUNED)

    def test_tuning_table_has_the_journal_best_costs(self):
        for joint, (best, at) in self.best.items():
            line = next((l for l in self.report.splitlines() if l.startswith(f"| {joint} | 1 |")),
                        None)
            self.assertIsNotNone(line, f"no tuning row for {joint}")
            cells = [c.strip() for c in line.strip("|").split("|")]
            self.assertAlmostEqual(float(cells[5]), best, delta=best * 1e-3)
            self.assertEqual(int(cells[6]), at)
            self.assertEqual(int(cells[3]), 2 if joint == "shoulder_pan" else 0)  # failures

    def test_comparison_table_shows_relative_change(self):
        row = next(l for l in self.report.splitlines() if l.startswith("| cost |"))
        self.assertIn("-20.0 %", row)
        self.assertIn("| overshoot.elbow |", self.report)

    def test_calibrate_stage_details_are_kept(self):
        self.assertIn("### Stage 0: calibrate", self.report)
        section = self.report.split("### Stage 0: calibrate", 1)[1].split("### Stage 1", 1)[0]
        self.assertIn('"shoulder_pan"', section)
        self.assertIn('"kp"', section)


class ReportOnBenchDirectory(unittest.TestCase):
    def test_bench_figures_and_table(self):
        with tempfile.TemporaryDirectory() as tmp:
            make_bench_dir(tmp)
            result = run_report(tmp)
            self.assertEqual(result.returncode, 0, result.stderr)
            with open(os.path.join(tmp, "report.md"), encoding="utf-8") as f:
                report = f.read()
            for name in ("bench_cost_boxplot", "bench_cost_by_case"):
                png_size(os.path.join(tmp, "figures", name + ".png"))
                self.assertIn(f"](figures/{name}.png)", report)
            tuned_row = next(l for l in report.splitlines() if l.startswith("| tuned |"))
            self.assertIn("-33.3 %", tuned_row)  # 2000 vs 3000
            # Per-case table from the journal: tuned costs 0.8 of baseline, failed at 5 kg.
            case_row = next(l for l in report.splitlines() if l.startswith("| payload_2.5kg |"))
            self.assertIn("| 3000 | 2400 | -20.0 % |", case_row)
            failed_row = next(l for l in report.splitlines() if l.startswith("| payload_5kg |"))
            self.assertIn("(1 failed)", failed_row)


class ReportOnIncompleteDirectories(unittest.TestCase):
    def test_summary_only_skips_figures_and_says_so(self):
        with tempfile.TemporaryDirectory() as tmp:
            make_run_dir(tmp, with_traces=False, with_journal=False)
            result = run_report(tmp)
            self.assertEqual(result.returncode, 0, result.stderr)
            with open(os.path.join(tmp, "report.md"), encoding="utf-8") as f:
                report = f.read()
            self.assertIn("## Skipped", report)
            self.assertIn("no journal.sqlite", report)
            self.assertIn("no compare traces", report)
            self.assertEqual(os.listdir(os.path.join(tmp, "figures")), [])

    def test_malformed_trace_is_skipped_with_its_line(self):
        with tempfile.TemporaryDirectory() as tmp:
            make_run_dir(tmp, with_traces=True, with_journal=False)
            with open(os.path.join(tmp, "traces", "compare_tuned.csv"), "a",
                      encoding="utf-8") as f:
                f.write("1,2,3\n")
            result = run_report(tmp)
            self.assertEqual(result.returncode, 0, result.stderr)
            with open(os.path.join(tmp, "report.md"), encoding="utf-8") as f:
                report = f.read()
            self.assertIn("trace of 'tuned' skipped", report)
            self.assertIn("compare_tuned.csv:6003: 3 values for", report)
            png_size(os.path.join(tmp, "figures", "joint_angles.png"))  # baseline still drawn
            self.assertFalse(os.path.exists(os.path.join(tmp, "figures", "nlpid_gains.png")))

    def test_missing_directory_is_exit_2(self):
        with tempfile.TemporaryDirectory() as tmp:
            result = run_report(os.path.join(tmp, "nope"))
            self.assertEqual(result.returncode, 2)
            self.assertIn("is not a directory", result.stderr)

    def test_directory_without_summary_is_exit_2(self):
        with tempfile.TemporaryDirectory() as tmp:
            result = run_report(tmp)
            self.assertEqual(result.returncode, 2)
            self.assertIn("summary.json", result.stderr)

    def test_invalid_summary_is_exit_2_with_its_position(self):
        with tempfile.TemporaryDirectory() as tmp:
            with open(os.path.join(tmp, "summary.json"), "w", encoding="utf-8") as f:
                f.write('{"kind": "run",\n "name": }')
            result = run_report(tmp)
            self.assertEqual(result.returncode, 2)
            self.assertIn("summary.json:2:", result.stderr)

    def test_missing_matplotlib_is_exit_3(self):
        with tempfile.TemporaryDirectory() as tmp:
            fake = os.path.join(tmp, "fake", "matplotlib")
            os.makedirs(fake)
            with open(os.path.join(fake, "__init__.py"), "w", encoding="utf-8") as f:
                f.write("raise ImportError('No module named matplotlib (simulated)')\n")
            run_dir = os.path.join(tmp, "run")
            make_run_dir(run_dir, with_traces=False, with_journal=False)
            env = dict(os.environ, PYTHONPATH=os.path.join(tmp, "fake"))
            result = run_report(run_dir, env)
            self.assertEqual(result.returncode, 3)
            self.assertIn("install python3-matplotlib (scripts/setup.sh)", result.stderr)


class ReportOnHostileDirectories(unittest.TestCase):
    """Probes of issue 16: wrong types, a read-only folder, a folder named like an option, names
    with terminal escapes and newlines. Each must end in exit 2 with the file and key, or in a
    report whose tables stay intact; never in a Python traceback."""

    def assert_refused(self, result, *needles):
        self.assertEqual(result.returncode, 2, result.stderr)
        self.assertNotIn("Traceback", result.stderr)
        for needle in needles:
            self.assertIn(needle, result.stderr)

    def test_wrongly_typed_keys_are_exit_2_naming_file_and_key(self):
        cases = {"stages": ({"kind": "run", "stages": "tune"}, "key 'stages' is a string"),
                 "stage": ({"kind": "run", "stages": [{"index": 0}, 7]}, "key 'stages[1]'"),
                 "compare": ({"kind": "run", "compare": {"tuned": [1, 2]}}, "key 'compare.tuned'"),
                 "metrics": ({"kind": "run", "compare": {"tuned": {"metrics": 3}}},
                             "key 'compare.tuned.metrics'"),
                 "table": ({"kind": "bench", "table": [{"controller_set": "a"}, "b"]},
                           "key 'table[1]'"),
                 "plant": ({"kind": "run", "plant": {"channels": {"a": 1}}},
                           "key 'plant.channels'"),
                 "trials": ({"kind": "run", "trials": "many"}, "key 'trials'"),
                 "joints": ({"kind": "run", "stages": [{"stage": "tune_sequential",
                                                        "joints": [{"best_parameters": [1]}]}]},
                            "key 'stages[0].joints[0].best_parameters'")}
        for what, (summary, needle) in cases.items():
            with self.subTest(what=what), tempfile.TemporaryDirectory() as tmp:
                write_summary(tmp, summary)
                self.assert_refused(run_report(tmp), "summary.json", needle)

    def test_unwritable_outputs_are_exit_2_naming_the_path(self):
        # Works as root too, which writes into read-only folders.
        for blocked, needle in (("figures", "cannot create"), ("report.md", "cannot write")):
            with self.subTest(blocked=blocked), tempfile.TemporaryDirectory() as tmp:
                make_run_dir(tmp, with_traces=False, with_journal=False)
                path = os.path.join(tmp, blocked)
                if blocked == "figures":
                    open(path, "w", encoding="utf-8").close()
                else:
                    os.mkdir(path)
                self.assert_refused(run_report(tmp), needle, path)

    def test_read_only_directory_is_exit_2_naming_the_folder(self):
        if os.geteuid() == 0:
            self.skipTest("root writes into read-only folders")
        with tempfile.TemporaryDirectory() as tmp:
            make_run_dir(tmp, with_traces=False, with_journal=False)
            os.chmod(tmp, 0o555)
            try:
                self.assert_refused(run_report(tmp), tmp, "Permission denied")
            finally:
                os.chmod(tmp, 0o755)

    def test_directory_named_like_an_option_is_a_directory(self):
        with tempfile.TemporaryDirectory() as tmp:
            make_run_dir(os.path.join(tmp, "-q"), with_traces=False, with_journal=False)
            result = subprocess.run([sys.executable, SCRIPT, "--", "-q"], cwd=tmp,
                                    capture_output=True, text=True, timeout=300)
            self.assertEqual(result.returncode, 0, result.stderr)
            self.assertTrue(os.path.isfile(os.path.join(tmp, "-q", "report.md")))

    def test_names_with_escapes_and_newlines_keep_the_tables_intact(self):
        with tempfile.TemporaryDirectory() as tmp:
            hostile = "evil\x1b[31m|red\nnext"
            write_summary(tmp, {"kind": "run", "name": hostile, "stages": [],
                                "compare": {hostile: {"cost": 1.0, "metrics": {"iae": 2.0}},
                                            "baseline": {"cost": 2.0, "metrics": {"iae": 3.0}}}})
            result = run_report(tmp)
            self.assertEqual(result.returncode, 0, result.stderr)
            with open(os.path.join(tmp, "report.md"), encoding="utf-8") as f:
                report = f.read()
            self.assertNotIn("\x1b", report)
            self.assertIn("evil\\x1b[31m\\|red\\x0anext", report)
            table = [l for l in report.splitlines() if l.startswith("| metric |")]
            self.assertEqual(len(table), 1, report)
            # metric, two sets, one change: five unescaped pipes
            self.assertEqual(len(re.findall(r"(?<!\\)\|", table[0])), 5, table[0])


class ReportOnHostileDirectoriesThirdRound(unittest.TestCase):
    """Probes of issue 23: a summary that is not UTF-8, NaN costs, a run that was killed."""

    def test_summary_that_is_not_utf8_is_exit_2_naming_the_file(self):
        with tempfile.TemporaryDirectory() as tmp:
            with open(os.path.join(tmp, "summary.json"), "wb") as f:
                f.write(b'{"kind": "run", "name": "caf\xe9"}')
            result = run_report(tmp)
            self.assertEqual(result.returncode, 2, result.stderr)
            self.assertNotIn("Traceback", result.stderr)
            self.assertIn(os.path.join(tmp, "summary.json"), result.stderr)
            self.assertIn("not UTF-8", result.stderr)

    def test_nan_costs_are_shown_as_nan_in_both_reports(self):
        with tempfile.TemporaryDirectory() as tmp:
            make_run_dir(tmp, with_journal=False)
            with open(os.path.join(tmp, "summary.json"), encoding="utf-8") as f:
                summary = json.load(f)
            summary["compare"]["tuned"]["cost"] = float("nan")
            summary["stages"][1]["joints"][0]["best_cost"] = float("nan")
            with open(os.path.join(tmp, "summary.json"), "w", encoding="utf-8") as f:
                json.dump(summary, f)  # NaN, as Python and nlohmann::json write it
            result = run_report(tmp)
            self.assertNotIn("Traceback", result.stderr)
            self.assertIn(result.returncode, (0, 1), result.stderr)
            with open(os.path.join(tmp, "report.md"), encoding="utf-8") as f:
                report = f.read()
            self.assertIn("NaN", report)
            self.assertNotIn("nan", report.replace("NaN", ""))
            self.assertTrue(os.path.isfile(os.path.join(tmp, "report.html")))

    def test_killed_run_is_called_unfinished_with_both_trial_counts(self):
        with tempfile.TemporaryDirectory() as tmp:
            make_run_dir(tmp, with_traces=False)  # 60 tuning trials and 2 compare episodes
            with open(os.path.join(tmp, "summary.json"), encoding="utf-8") as f:
                summary = json.load(f)
            summary["stages"] = summary["stages"][:1]  # written after the calibration
            summary["trials"] = 0
            summary["compare"] = {}
            del summary["failed"]  # added when the run ends
            write_summary(tmp, summary)
            result = run_report(tmp)
            self.assertEqual(result.returncode, 0, result.stderr)
            with open(os.path.join(tmp, "report.md"), encoding="utf-8") as f:
                report = f.read()
            self.assertIn("This run did not finish", report)
            self.assertIn("0 in summary.json, 62 in the journal", report)
            summary["failed"] = False  # a finished run: no such note
            write_summary(tmp, summary)
            self.assertEqual(run_report(tmp).returncode, 0)
            with open(os.path.join(tmp, "report.md"), encoding="utf-8") as f:
                self.assertNotIn("did not finish", f.read())


class Decimation(unittest.TestCase):
    def test_envelope_keeps_the_extremes(self):
        spec = importlib.util.spec_from_file_location("simtune_report", SCRIPT)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        x = [i * 1e-3 for i in range(100001)]
        y = [math.sin(50 * t) + (3.0 if i == 54321 else 0.0) for i, t in enumerate(x)]
        dx, dy = module.decimate(x, y, 4000)
        self.assertLessEqual(len(dx), 4000)
        self.assertEqual(max(dy), max(y))
        self.assertEqual(min(dy), min(y))
        self.assertEqual(dx, sorted(dx))


def report_module():
    spec = importlib.util.spec_from_file_location("simtune_report", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class CaseRoles(unittest.TestCase):
    """A compare stage's train/held-out cases (issue 14) and a multi-case tune stage's journal."""

    def test_tuning_runs_take_the_aggregate_not_the_case_episodes(self):
        m = report_module()
        trials = [{"stage": "tune_sequential", "stage_index": 1, "joint": "elbow", "trial": t,
                   "case_name": case, "ok": True, "cost": cost}
                  for t, case, cost in [(0, "a", 1.0), (0, "b", 3.0), (0, "", 2.0),
                                        (1, "a", 5.0), (1, "b", 7.0), (1, "", 6.0)]]
        runs = m.tuning_runs(trials)
        self.assertEqual([t["cost"] for t in runs[(1, "tune_sequential", "elbow")]], [2.0, 6.0])

    def test_held_out_table_and_marked_cases(self):
        m = report_module()
        row = {"controller_set": "tuned", "episodes": 2, "failures": 0, "cost_mean": 3.0,
               "cost_median": 3.0, "cost_worst": 4.0, "cost_change_vs_baseline": -0.25,
               "wins": 1, "losses": 1, "ties": 0}
        base = {"controller_set": "baseline", "episodes": 2, "failures": 0, "cost_mean": 4.0,
                "cost_median": 4.0, "cost_worst": 5.0}
        results = [{"case": c, "role": "held_out", "seed_index": 0, "controller_set": s,
                    "cost": v} for c, s, v in [("far", "baseline", 3.0), ("far", "tuned", 4.0),
                                               ("near", "baseline", 5.0), ("near", "tuned", 2.0)]]
        lines = m.case_roles_section({"baseline": "baseline", "tables": {"held_out": [base, row]},
                                      "results": results})
        text = "\n".join(lines)
        self.assertIn("### Held-out cases (against baseline)", text)
        self.assertIn("-25.0 %", text)
        self.assertIn("| 1 / 1 |", text)
        self.assertIn("far (held out)", text)
        self.assertIn("near (held out)", text)

    def test_case_cost_figure_marks_held_out_cases(self):
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        m = report_module()
        results = [{"case": c, "role": role, "seed_index": 0, "controller_set": s, "cost": v}
                   for c, role, s, v in [("seen", "train", "baseline", 3.0),
                                         ("seen", "train", "tuned", 2.0),
                                         ("far", "held_out", "baseline", 5.0),
                                         ("far", "held_out", "tuned", None)]]
        rows, sets = m.case_cost_rows({"results": results})
        self.assertEqual(sets, ["baseline", "tuned"])
        self.assertEqual([(label, role) for label, role, _ in rows],
                         [("seen", "train"), ("far", "held_out")])
        self.assertIsNone(rows[1][2]["tuned"])  # a failed episode stays a gap, not a 0
        drawn = []
        original = plt.Axes.axvspan
        try:
            plt.Axes.axvspan = lambda ax, *a, **k: drawn.append(a) or original(ax, *a, **k)
            with tempfile.TemporaryDirectory() as tmp:
                figures = m.Figures(tmp, ["png"], plt)
                m.plot_case_costs(figures, [{"stage": "compare", "index": 2,
                                             "cases": {"results": results}}])
                self.assertTrue(os.path.isfile(os.path.join(tmp, "figures",
                                                            "case_costs_stage2.png")))
                self.assertEqual([n for n, _ in figures.written], ["case_costs_stage2"])
        finally:
            plt.Axes.axvspan = original
        self.assertEqual(drawn, [(0.5, 1.5)])  # one grey band, around the held-out case only


class Leaderboard(unittest.TestCase):
    """A run with two or more compare stages on cases gets one leaderboard: every set's episode
    figures from the first such stage's results and each stage's mean J with wins / losses,
    ranked by the episode's J (issue 25)."""

    @staticmethod
    def summary():
        def stage(index, role, means, wins):
            table = [{"controller_set": s, "episodes": 2, "failures": 0, "cost_mean": means[s]}
                     for s in ("zn", "ct")]
            table[1].update({"wins": wins, "losses": 2 - wins, "ties": 0})
            results = {"zn": {"cost": 9.0, "metrics": {
                           "iae": 2.0, "peak_error_after_events.a": 0.1,
                           "peak_error_after_events.b": 0.3, "rms_effort.a": 3.0,
                           "rms_effort.b": 4.0, "saturated_fraction.a": 0.25,
                           "saturated_fraction.b": 0.5}},
                       "ct": {"cost": 4.0, "metrics": {
                           "iae": 1.0, "peak_error_after_events.a": 0.01,
                           "rms_effort.a": 2.0, "saturated_fraction.a": 0.0}}}
            return {"stage": "compare", "index": index, "controllers": ["zn", "ct"],
                    "results": results,
                    "cases": {"baseline": "zn", "names": {role: ["x", "y"]},
                              "tables": {role: table}, "results": []}}
        return {"stages": [stage(1, "held_out", {"zn": 10.0, "ct": 5.0}, 2),
                           stage(2, "cases", {"zn": 20.0, "ct": 30.0}, 0)]}

    def test_table_ranks_by_episode_j_with_each_suites_mean_and_wins(self):
        m = report_module()
        text = "\n".join(m.leaderboard_section(self.summary()))
        self.assertIn("## Leaderboard", text)
        rows = [line for line in text.splitlines() if line.startswith("| 1 ") or
                line.startswith("| 2 ")]
        self.assertEqual(len(rows), 2, text)
        self.assertTrue(rows[0].startswith("| 1 | ct |"), rows[0])
        # RMS effort over joints: sqrt((9 + 16) / 2); worst peak 0.3; worst saturation 50 %.
        self.assertIn(f"{m.fmt(math.sqrt(12.5))}", rows[1])
        self.assertIn("| 0.3 |", rows[1])
        self.assertIn("50.00 %", rows[1])
        self.assertIn("5 (2/0)", rows[0])
        self.assertIn("30 (0/2)", rows[0])
        self.assertIn("stage 1 held-out cases (2)", text)

    def test_one_compare_stage_on_cases_gets_no_leaderboard(self):
        m = report_module()
        summary = self.summary()
        summary["stages"] = summary["stages"][:1]
        self.assertEqual(m.leaderboard_section(summary), [])


class JointsAndBaselineFromTheSummary(unittest.TestCase):
    """The plotted joints are the ones the run tuned and the baseline is the compare stage's
    first set (a bench's declared one): nothing of the paper's study is assumed."""

    SUMMARY = {"kind": "run", "name": "other-robot", "stages": [
        {"index": 0, "stage": "tune_sequential", "joints": [{"joint": "wrist_2"},
                                                            {"joint": "elbow"}]},
        {"index": 1, "stage": "tune_coupled", "joints": [{"joint": "wrist_1+elbow"}]},
        {"index": 2, "stage": "compare", "controllers": ["zn", "nlpid"]}],
        "compare": {"nlpid": {"cost": 1.0, "metrics": {"iae": 1.0}},
                    "zn": {"cost": 2.0, "metrics": {"iae": 3.0}}}}

    def test_tuned_joints_in_tuning_order_and_groups_split(self):
        m = report_module()
        self.assertEqual(m.tuned_joints(self.SUMMARY), ["wrist_2", "elbow", "wrist_1"])
        self.assertEqual(m.tuned_joints({"kind": "bench"}), [])

    def test_plotted_joints_are_the_tuned_ones_the_traces_have(self):
        m = report_module()
        trace = {f"{j}.{s}": [0.0] for j in ["shoulder_pan", "elbow", "wrist_1", "wrist_3"]
                 for s in ("q", "q_ref")}
        self.assertEqual(m.plotted_joints({"zn": trace}, self.SUMMARY), ["elbow", "wrist_1"])
        # Nothing tuned that the traces have: the first three channels.
        self.assertEqual(m.plotted_joints({"zn": trace}, {"stages": []}),
                         ["shoulder_pan", "elbow", "wrist_1"])

    def test_baseline_is_the_compare_stages_first_set_or_the_benchs(self):
        m = report_module()
        self.assertEqual(m.baseline_set(self.SUMMARY), "zn")
        self.assertEqual(m.baseline_set({"kind": "bench", "baseline": "pid", "stages": []}), "pid")
        self.assertIsNone(m.baseline_set({"stages": []}))

    def test_comparison_table_reads_against_that_baseline(self):
        with tempfile.TemporaryDirectory() as tmp:
            write_summary(tmp, self.SUMMARY)
            result = run_report(tmp)
            self.assertEqual(result.returncode, 0, result.stderr)
            with open(os.path.join(tmp, "report.md"), encoding="utf-8") as f:
                header = [l for l in f.read().splitlines() if l.startswith("| metric |")]
            self.assertEqual(header, ["| metric | zn | nlpid | nlpid vs zn |"])


if __name__ == "__main__":
    unittest.main()
