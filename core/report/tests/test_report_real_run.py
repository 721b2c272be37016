#!/usr/bin/python3
"""simtune report on what simtune writes: a real `simtune run` of a small spec
(tests/specs/two_loops_gp_ei.yaml: two first-order loops, one tuned by gp_ei) and a real
`simtune bench` of its controller sets (tests/specs/two_loops_suite.yaml). Their summary.json files are validated against
docs/schemas (python3-jsonschema), the report is written from them, and the journal is read
through the report's own loader, not a copy of the table definition.

  /usr/bin/python3 core/report/tests/test_report_real_run.py SIMTUNE_BINARY SOURCE_ROOT
"""

import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import unittest

import jsonschema

sys.dont_write_bytecode = True

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(os.path.dirname(HERE), "simtune_report.py")
SIMTUNE = None
ROOT = None



def load_report_module():
    spec = importlib.util.spec_from_file_location("simtune_report", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def schema(kind):
    with open(os.path.join(ROOT, "docs", "schemas", f"{kind}_summary.schema.json"),
              encoding="utf-8") as f:
        return json.load(f)


def simtune(*args):
    return subprocess.run([SIMTUNE, *args], capture_output=True, text=True, timeout=300)


class RealRunTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="simtune-report-real-")
        cls.run_dir = os.path.join(cls.tmp.name, "run")
        cls.bench_dir = os.path.join(cls.tmp.name, "bench")
        spec = os.path.join(ROOT, "tests", "specs", "two_loops_gp_ei.yaml")
        run = simtune("run", spec, "--out", cls.run_dir, "--jobs", "2")
        assert run.returncode == 0, run.stdout + run.stderr
        suite = os.path.join(ROOT, "tests", "specs", "two_loops_suite.yaml")
        bench = simtune("bench", suite, "--controllers", cls.run_dir, "--out", cls.bench_dir)
        assert bench.returncode == 0, bench.stdout + bench.stderr
        with open(os.path.join(cls.run_dir, "summary.json"), encoding="utf-8") as f:
            cls.run_summary = json.load(f)
        with open(os.path.join(cls.bench_dir, "summary.json"), encoding="utf-8") as f:
            cls.bench_summary = json.load(f)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_run_summary_follows_its_schema(self):
        jsonschema.Draft202012Validator.check_schema(schema("run"))
        jsonschema.validate(self.run_summary, schema("run"),
                            cls=jsonschema.Draft202012Validator)
        self.assertEqual(self.run_summary["summary_version"], 1)

    def test_bench_summary_follows_its_schema(self):
        jsonschema.Draft202012Validator.check_schema(schema("bench"))
        jsonschema.validate(self.bench_summary, schema("bench"),
                            cls=jsonschema.Draft202012Validator)
        # The bench read both sets back from the run directory.
        self.assertEqual(sorted(self.bench_summary["sets"]), ["baseline", "tuned"])
        self.assertEqual(self.bench_summary["sets"], self.run_summary["sets"])

    def test_schema_refuses_what_the_writer_never_writes(self):
        broken = json.loads(json.dumps(self.run_summary))
        broken["stages"][1]["controllers"] = "baseline"  # the old fixture's calibrate shape
        with self.assertRaises(jsonschema.ValidationError):
            jsonschema.validate(broken, schema("run"), cls=jsonschema.Draft202012Validator)

    def test_report_of_the_run(self):
        done = simtune("report", self.run_dir)
        self.assertEqual(done.returncode, 0, done.stdout + done.stderr)
        with open(os.path.join(self.run_dir, "report.md"), encoding="utf-8") as f:
            report = f.read()
        self.assertIn(self.run_summary["name"], report)
        for name in ("baseline", "tuned"):
            self.assertIn(name, report)
        self.assertTrue(os.listdir(os.path.join(self.run_dir, "figures")))

    def test_report_of_the_bench(self):
        done = simtune("report", self.bench_dir)
        self.assertEqual(done.returncode, 0, done.stdout + done.stderr)
        self.assertTrue(os.path.isfile(os.path.join(self.bench_dir, "report.md")))

    def test_the_journal_reads_through_the_reports_loader(self):
        trials = load_report_module().load_trials(self.run_dir)
        self.assertEqual(len(trials), self.run_summary["trials"])
        tuning = [t for t in trials if t["stage"] == "tune"]
        history = self.run_summary["stages"][0]["joints"][0]["history"]
        self.assertEqual([t["cost"] for t in sorted(tuning, key=lambda t: t["trial"])], history)

    def test_a_summary_that_breaks_its_schema_is_refused_naming_the_key(self):
        with tempfile.TemporaryDirectory() as tmp:
            broken = json.loads(json.dumps(self.run_summary))
            broken["stages"][0]["joints"][0]["history"] = "many"
            with open(os.path.join(tmp, "summary.json"), "w", encoding="utf-8") as f:
                json.dump(broken, f)
            done = simtune("report", tmp)
            self.assertEqual(done.returncode, 2, done.stdout + done.stderr)
            self.assertIn("stages[0].joints[0].history", done.stderr)
            self.assertIn("run_summary.schema.json", done.stderr)


if __name__ == "__main__":
    SIMTUNE, ROOT = sys.argv[1], sys.argv[2]
    unittest.main(argv=sys.argv[:1])
