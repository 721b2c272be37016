#!/usr/bin/env python3
"""bench_optimizers' per-seed output and compare_optimizers.py's tests, with known answers.

  test_bench_optimizers.py BENCH_OPTIMIZERS

The per-seed rows are the seeds behind the aggregated table (their median is the table's), the
regret is best cost minus the known minimum, an optimiser is named by plugin and settings (the
shipped nlopt sbplx among them), and a bad setting is an error naming the key and what is
allowed. The significance script gives the exact Mann-Whitney and Wilcoxon p-values of
hand-made samples.
"""
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, HERE)
import compare_optimizers  # noqa: E402

BENCH = None
BRANIN_MINIMUM = 0.397887


def bench(*args):
    return subprocess.run([BENCH, *args], capture_output=True, text=True, timeout=600)


class PerSeedOutput(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        cls.csv = os.path.join(cls.dir.name, "seeds.csv")
        cls.json_file = os.path.join(cls.dir.name, "seeds.json")
        common = ["--problems", "branin", "--seeds", "3", "--first-seed", "5", "--evaluations",
                  "12", "--optimizers", "random_search", "--optimizer", "nlopt:method=sbplx"]
        run = bench(*common, "--json", "--per-seed", cls.csv)
        assert run.returncode == 0, run.stderr
        cls.table = json.loads(run.stdout)
        run = bench(*common, "--per-seed", cls.json_file)
        assert run.returncode == 0, run.stderr
        with open(cls.csv, newline="") as f:
            cls.rows = list(csv.DictReader(f))
        with open(cls.json_file) as f:
            cls.json_rows = json.load(f)

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def test_one_row_per_optimizer_seed_and_checkpoint(self):
        # 2 optimisers x 3 seeds x checkpoints 10 and 12.
        self.assertEqual(len(self.rows), 12)
        keys = {(r["optimizer"], r["seed"], r["evaluations"]) for r in self.rows}
        self.assertEqual(len(keys), 12)
        self.assertEqual({r["seed"] for r in self.rows}, {"5", "6", "7"})
        self.assertEqual({r["evaluations"] for r in self.rows}, {"10", "12"})

    def test_the_optimizer_is_named_by_plugin_and_settings(self):
        sbplx = [r for r in self.rows if r["optimizer"] == "nlopt:method=sbplx"]
        self.assertEqual(len(sbplx), 6)
        self.assertTrue(all(r["plugin"] == "nlopt" and r["settings"] == "method=sbplx"
                            for r in sbplx))
        random = [r for r in self.rows if r["optimizer"] == "random_search"]
        self.assertTrue(all(r["plugin"] == "random_search" and r["settings"] == ""
                            for r in random))

    def test_regret_is_best_minus_the_known_minimum(self):
        for r in self.rows:
            self.assertAlmostEqual(float(r["known_minimum"]), BRANIN_MINIMUM, places=6)
            self.assertAlmostEqual(float(r["regret"]),
                                   float(r["best_cost"]) - float(r["known_minimum"]), places=12)
            self.assertGreaterEqual(float(r["regret"]), 0.0)

    def test_best_never_rises_between_checkpoints(self):
        by_run = {}
        for r in self.rows:
            by_run.setdefault((r["optimizer"], r["seed"]), {})[int(r["evaluations"])] = \
                float(r["best_cost"])
        for best in by_run.values():
            self.assertLessEqual(best[12], best[10])

    def test_the_medians_of_the_seeds_are_the_tables(self):
        for row in self.table:
            for n in (10, 12):
                seeds = [float(r["regret"]) for r in self.rows
                         if r["optimizer"] == row["optimizer"] and r["evaluations"] == str(n)]
                self.assertEqual(len(seeds), 3)
                self.assertAlmostEqual(statistics.median(seeds), row[f"regret_median_{n}"],
                                       places=12)

    def test_json_rows_hold_the_same_numbers(self):
        self.assertEqual(len(self.json_rows), len(self.rows))
        for j, r in zip(self.json_rows, self.rows):
            self.assertEqual(j["optimizer"], r["optimizer"])
            self.assertEqual(str(j["seed"]), r["seed"])
            self.assertEqual(j["best_cost"], float(r["best_cost"]))

    def test_a_bad_setting_names_the_key_and_what_is_allowed(self):
        run = bench("--problems", "branin", "--seeds", "1", "--optimizer", "nlopt:method=sbplex")
        self.assertEqual(run.returncode, 2)
        self.assertIn("method", run.stderr)
        self.assertIn("sbplx", run.stderr)
        run = bench("--problems", "branin", "--seeds", "1", "--optimizer", "no_such_optimizer")
        self.assertEqual(run.returncode, 2)
        self.assertIn("no_such_optimizer", run.stderr)
        self.assertIn("gp_hybrid", run.stderr)  # the optimizers that exist


class Significance(unittest.TestCase):
    def write(self, rows):
        f = tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False, newline="")
        self.addCleanup(os.unlink, f.name)
        w = csv.writer(f)
        w.writerow(["problem", "optimizer", "plugin", "settings", "seed", "evaluations",
                    "best_cost", "regret", "known_minimum", "failures", "overhead_ms"])
        for problem, optimizer, seed, regret in rows:
            w.writerow([problem, optimizer, optimizer, "", seed, 30, regret, regret, 0, 0, 0])
        f.close()
        return f.name

    def test_separated_samples_give_the_exact_p_values(self):
        # a below b on every seed: Mann-Whitney U = 0 of 5 x 5, exact two-sided p = 2 / C(10, 5)
        # = 2/252; Wilcoxon signed-rank, all 5 differences negative: p = 2 / 2^5 = 1/16.
        rows = [("p", "a", s, s) for s in range(1, 6)] + \
               [("p", "b", s, 10 + s) for s in range(1, 6)] + \
               [("q", "a", s, 20 + s) for s in range(1, 6)] + \
               [("q", "b", s, s) for s in range(1, 6)]
        file = self.write(rows)
        out = self.run_json(file, "mannwhitney")
        self.assertAlmostEqual(out[0]["versus"]["b"]["p"], 2 / 252, places=12)
        self.assertAlmostEqual(out[0]["versus"]["b"]["ratio"], 3 / 13, places=12)
        self.assertTrue(out[0]["met"])
        self.assertFalse(out[1]["met"])
        out = self.run_json(file, "wilcoxon")
        self.assertAlmostEqual(out[0]["versus"]["b"]["p"], 1 / 16, places=12)

    def test_identical_samples_are_not_different(self):
        file = self.write([("p", o, s, 1.0) for o in ("a", "b") for s in range(1, 4)])
        out = self.run_json(file, "mannwhitney")
        self.assertEqual(out[0]["versus"]["b"]["p"], 1.0)
        self.assertTrue(out[0]["met"])

    def run_json(self, file, test):
        import contextlib
        import io
        buffer = io.StringIO()
        with contextlib.redirect_stdout(buffer):
            compare_optimizers.main([file, "--target", "a", "--against", "b", "--test", test,
                                     "--json"])
        return json.loads(buffer.getvalue())


if __name__ == "__main__":
    BENCH = sys.argv.pop(1)
    unittest.main()
