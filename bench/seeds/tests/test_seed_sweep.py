#!/usr/bin/python3
"""bench/seeds/seed_sweep.py on real runs: a small gp_ei study (tests/specs/two_loops_gp_ei.yaml)
on three seeds. Each seed's folder holds a run of that seed, the tables hold exactly what each
run's summary.json says, a second sweep reads the runs instead of repeating them, and bad
arguments exit 2.

  /usr/bin/python3 bench/seeds/tests/test_seed_sweep.py SIMTUNE_BINARY SOURCE_ROOT TEST_PLUGIN_DIR

The --role case runs tests/specs/oscillator_cases.yaml on the test plugins (TEST_PLUGIN_DIR,
build/<preset>/tests/plugins/good).
"""

import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import unittest

sys.dont_write_bytecode = True

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(os.path.dirname(HERE), "seed_sweep.py")
SIMTUNE = None
ROOT = None
TEST_PLUGINS = None


def load_module():
    spec = importlib.util.spec_from_file_location("seed_sweep", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def sweep(*args, env=None):
    return subprocess.run([sys.executable, SCRIPT, *args, "--simtune", SIMTUNE],
                          capture_output=True, text=True, timeout=600, env=env)


class SweepFixture(unittest.TestCase):
    """One sweep of `spec_name` (tests/specs) into a temporary folder, before the class's tests;
    its tables are read at once (a test may sweep into the same folder again)."""

    spec_name = None
    arguments = ()
    env = None

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="simtune-seed-sweep-")
        cls.out = os.path.join(cls.tmp.name, "sweep")
        cls.spec = os.path.join(ROOT, "tests", "specs", cls.spec_name)
        cls.first = sweep(cls.spec, *cls.arguments, "--out", cls.out, env=cls.env)
        assert cls.first.returncode == 0, cls.first.stdout + cls.first.stderr
        with open(os.path.join(cls.out, "seed_sweep.json"), encoding="utf-8") as f:
            cls.table = json.load(f)
        with open(os.path.join(cls.out, "seed_sweep.md"), encoding="utf-8") as f:
            cls.markdown = f.read()

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()


class SeedSweepTest(SweepFixture):
    spec_name = "two_loops_gp_ei.yaml"
    arguments = ("--seeds", "3,1-2", "--metric", "iae.a")

    def summary(self, seed):
        with open(os.path.join(self.out, f"seed_{seed}", "summary.json"), encoding="utf-8") as f:
            return json.load(f)

    def test_each_seed_runs_on_its_own_seed(self):
        self.assertEqual(self.table["seeds"], [3, 1, 2])
        for seed in (1, 2, 3):
            self.assertEqual(self.summary(seed)["seed"], seed)
        # The seed reaches the optimiser: gp_ei's random initial design tries other points.
        histories = set()
        for seed in (1, 2, 3):
            tune = [s for s in self.summary(seed)["stages"] if s["stage"] == "tune"][0]
            histories.add(tuple(tune["joints"][0]["history"]))
        self.assertEqual(len(histories), 3)

    def test_the_tables_hold_what_each_run_says(self):
        self.assertEqual(self.table["baseline"], "baseline")
        for row in self.table["rows"]:
            compare = [s for s in self.summary(row["seed"])["stages"] if s["stage"] == "compare"][-1]
            results = compare["results"]
            for name in ("baseline", "tuned"):
                self.assertEqual(row["cost"]["value"][name], results[name]["cost"])
                self.assertEqual(row["metrics"]["iae.a"]["value"][name],
                                 results[name]["metrics"]["iae.a"])
            self.assertAlmostEqual(row["cost"]["ratio_to_baseline"]["tuned"],
                                   results["tuned"]["cost"] / results["baseline"]["cost"],
                                   places=15)
        for key, stats in (("cost", self.table["cost"]), ("iae.a", self.table["metrics"]["iae.a"])):
            ratios = sorted((r["cost"] if key == "cost" else r["metrics"][key])
                            ["ratio_to_baseline"]["tuned"] for r in self.table["rows"])
            q = stats["tuned"]["ratio_to_baseline"]
            self.assertEqual(q["n"], 3)
            self.assertEqual(q["median"], ratios[1])  # three values: the middle one
            self.assertEqual((q["min"], q["max"]), (ratios[0], ratios[2]))
            self.assertEqual(stats["tuned"]["seeds_below_baseline"], sum(1 for r in ratios if r < 1))
        # The baseline's J does not depend on the seed here (no noise, fixed gains).
        base = self.table["cost"]["baseline"]["value"]
        self.assertEqual(base["min"], base["max"])
        text = self.markdown
        self.assertIn("| 3 | ", text)
        self.assertIn("of 3 |", text)
        self.assertIn("`iae.a` over the seeds", text)

    def test_a_second_sweep_reads_the_runs_instead_of_repeating_them(self):
        journals = {s: os.stat(os.path.join(self.out, f"seed_{s}", "journal.sqlite")).st_mtime_ns
                    for s in (1, 2, 3)}
        again = sweep(self.spec, "--seeds", "1-3", "--out", self.out)
        self.assertEqual(again.returncode, 0, again.stderr)
        self.assertNotIn("seed 1:", again.stderr)  # printed only for a seed that ran
        for s, mtime in journals.items():
            self.assertEqual(
                os.stat(os.path.join(self.out, f"seed_{s}", "journal.sqlite")).st_mtime_ns, mtime)

    def test_bad_arguments_exit_two(self):
        for args in (["--seeds", "5-2"], ["--seeds", "x"], ["--seeds", ""]):
            done = sweep(self.spec, *args, "--out", self.out)
            self.assertEqual(done.returncode, 2, (args, done.stderr))
            self.assertIn("--seeds", done.stderr)
        done = sweep(os.path.join(self.tmp.name, "none.yaml"), "--seeds", "1", "--out", self.out)
        self.assertEqual(done.returncode, 2)
        self.assertIn("no such spec file", done.stderr)

    def test_seed_lists(self):
        module = load_module()
        self.assertEqual(module.parse_seeds("1-3,2,7"), [1, 2, 3, 7])
        self.assertEqual(module.parse_seeds("0"), [0])


class RoleTest(SweepFixture):
    """--role: a multi-case compare stage's case table (the test oscillator's held-out cases)."""

    spec_name = "oscillator_cases.yaml"
    arguments = ("--seeds", "1,2", "--role", "held_out", "--metric", "wins", "--metric",
                 "cost_worst")

    @classmethod
    def setUpClass(cls):
        cls.env = dict(os.environ, SIMTUNE_PLUGIN_PATH=TEST_PLUGINS)  # the test plugins
        super().setUpClass()

    def test_the_held_out_table_of_each_run(self):
        self.assertEqual(self.table["role"], "held_out")
        for row in self.table["rows"]:
            with open(os.path.join(self.out, f"seed_{row['seed']}", "summary.json"),
                      encoding="utf-8") as f:
                summary = json.load(f)
            compare = [s for s in summary["stages"] if s["stage"] == "compare"][-1]
            table = {r["controller_set"]: r for r in compare["cases"]["tables"]["held_out"]}
            for name in ("baseline", "tuned"):
                self.assertEqual(row["cost"]["value"][name], table[name]["cost_mean"])
                self.assertEqual(row["metrics"]["cost_worst"]["value"][name],
                                 table[name]["cost_worst"])
            self.assertEqual(row["metrics"]["wins"]["value"]["tuned"], table["tuned"]["wins"])
        self.assertIn("mean cost over the stage's `held_out` cases", self.first.stdout)

    def test_a_role_the_stage_does_not_have_exits_two_naming_its_roles(self):
        done = sweep(self.spec, "--seeds", "1", "--out", self.out, "--role", "test", env=self.env)
        self.assertEqual(done.returncode, 2)
        self.assertIn("its roles: held_out, train", done.stderr)


class CompareStageTest(unittest.TestCase):
    """--compare K: the K-th compare stage of a run with two (the second lists the sets the other
    way round, so its baseline is the tuned set); a K the run does not have exits 2."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="simtune-seed-sweep-compare-")
        with open(os.path.join(ROOT, "tests", "specs", "two_loops_gp_ei.yaml"),
                  encoding="utf-8") as f:
            text = f.read()
        marker = "  - {stage: compare, controllers: [baseline, tuned]}\n"
        assert marker in text
        cls.spec = os.path.join(cls.tmp.name, "two_compares.yaml")
        with open(cls.spec, "w", encoding="utf-8") as f:
            f.write(text + "  - {stage: compare, controllers: [tuned, baseline]}\n")
        cls.out = os.path.join(cls.tmp.name, "sweep")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def table(self, *arguments):
        done = sweep(self.spec, "--seeds", "2", "--out", self.out, *arguments)
        self.assertEqual(done.returncode, 0, done.stdout + done.stderr)
        with open(os.path.join(self.out, "seed_sweep.json"), encoding="utf-8") as f:
            return json.load(f), done.stdout

    def test_the_first_or_the_last_compare_stage(self):
        first, text = self.table("--compare", "1")
        self.assertEqual(first["baseline"], "baseline")
        self.assertIn("compare stage 1's first set", text)
        last, text = self.table()
        self.assertEqual(last["baseline"], "tuned")
        self.assertIn("the last compare stage's first set", text)
        # The same two episodes: each set's J is the same in both tables.
        for name in ("baseline", "tuned"):
            self.assertEqual(first["rows"][0]["cost"]["value"][name],
                             last["rows"][0]["cost"]["value"][name])

    def test_a_compare_stage_the_run_does_not_have_exits_two(self):
        self.table()  # the run exists
        done = sweep(self.spec, "--seeds", "2", "--out", self.out, "--compare", "3")
        self.assertEqual(done.returncode, 2)
        self.assertIn("--compare 3: run 'two-loops-gp-ei' has 2 compare stage(s); allowed: 1 to 2",
                      done.stderr)


if __name__ == "__main__":
    SIMTUNE, ROOT, TEST_PLUGINS = sys.argv[1], sys.argv[2], sys.argv[3]
    unittest.main(argv=sys.argv[:1], verbosity=2)
