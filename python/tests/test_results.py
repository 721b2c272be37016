"""Results as data: the journal as a DataFrame, traces as numpy arrays and DataFrames, each
checked against the files the CLI wrote; single episodes against the run's compare episodes."""

import csv
import json
import math
import sqlite3

import numpy as np
import pytest

import simtune
from simtune.results import column_names
from simtune.summary import BenchSummary
from conftest import ROOT, TWO_LOOPS, comparable, run_cli


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "run"
    run_cli("run", TWO_LOOPS, "--out", out, "--jobs", "2")
    return out


def journal_rows(d):
    db = sqlite3.connect(d / "journal.sqlite")
    rows = db.execute("SELECT stage, trial, joint, controller_set, ok, cost, parameters, metrics "
                      "FROM trials ORDER BY id").fetchall()
    db.close()
    return rows


def read_csv(f):
    with open(f, newline="") as fh:
        rows = list(csv.reader(fh))
    return rows[0], np.array([[float(v) for v in r] for r in rows[1:]])


def test_trials_are_the_journal_one_row_each(cli_run):
    run = simtune.open_run(cli_run)
    df = run.trials()
    rows = journal_rows(cli_run)
    assert len(df) == len(rows) == run.summary.trials == 12
    for (_, r), (stage, trial, joint, cset, ok, cost, params, metrics) in zip(df.iterrows(), rows):
        assert (r["stage"], r["trial"], r["joint"], r["controller_set"], r["ok"]) == (
            stage, trial, joint, cset, bool(ok))
        assert r["cost"] == cost
        if stage == "tune":
            for k, v in json.loads(params).items():
                assert r[f"parameters.{k}"] == v
        else:
            assert r["parameters.set"] == json.loads(params)
        for k, v in json.loads(metrics).items():
            assert r[f"metrics.{k}"] == v or (v is None and math.isnan(r[f"metrics.{k}"]))
    tune = df[df["stage"] == "tune"]
    group = run.summary.stages[0].body.joints[0]
    assert list(tune["cost"]) == group.history
    best = tune.loc[tune["cost"].idxmin()]
    assert best["trial"] == group.best_trial
    assert best["parameters.kp"] == group.best_parameters["kp"]


def test_traces_equal_the_csv_files(cli_run):
    run = simtune.open_run(cli_run)
    assert run.traces() == ["compare_baseline", "compare_tuned"]
    header, data = read_csv(cli_run / "traces" / "compare_tuned.csv")
    arrays = run.trace_arrays("tuned")
    # The tuned set's candidate and the baseline PID it took loop a from both report "a.e", ...
    assert header.count("a.e") == 2
    header = column_names(header)
    assert list(arrays) == header and "a.e.1" in header
    for i, c in enumerate(header):
        assert np.array_equal(arrays[c], data[:, i])
    df = run.trace("compare_tuned")
    assert list(df.columns) == header
    assert np.array_equal(df.to_numpy(), data)
    with pytest.raises(KeyError, match="no trace 'nothing'"):
        run.trace("nothing")


def test_an_episode_is_the_run_s_compare_episode(cli_run):
    spec = simtune.load_spec(TWO_LOOPS)
    ep = spec.episode("baseline")
    summary = simtune.open_run(cli_run).summary
    assert ep.ok and ep.cost == summary.compare["baseline"].cost
    assert comparable(ep.metrics) == comparable(summary.compare["baseline"].metrics)
    header, data = read_csv(cli_run / "traces" / "compare_baseline.csv")
    header = column_names(header)
    assert list(ep.trace) == header
    for i, c in enumerate(header):
        # The CSV keeps 10 significant digits; the arrays are the episode's doubles.
        np.testing.assert_allclose(ep.trace[c], data[:, i], rtol=1e-9, atol=1e-300)
    assert list(ep.frame().columns) == header


def test_an_episode_from_plugin_names_and_parameters():
    plant = {"plugin": "lti.process", "preset": {"name": "none"}, "A": [-1.0, 0.0, 0.0, -0.5],
             "B": [1.0, 0.0, 0.0, 1.0], "C": [1.0, 0.0, 0.0, 1.0], "inputs": 2,
             "channels": ["a", "b"], "duration": 4.0, "control_period": 0.01,
             "reference.step_time": 0.5, "reference.step_size": [1.0, 1.0],
             "integrator.method": "exact_zoh"}
    ep = simtune.episode(plant, [{"plugin": "pid", "joints": "all", "kp": 1.0, "ki": 0.5,
                                  "kd": 0.0}], {"plugin": "iae_cost"}, seed=7)
    # The spec's own set, on the spec's seed: the same episode.
    assert ep.cost == simtune.load_spec(TWO_LOOPS).episode("baseline").cost
    assert ep.trace["a.q"].shape == ep.trace["time"].shape == (401,)
    assert ep.trace["a.q_ref"][-1] == 1.0


def test_an_unknown_set_is_a_spec_error():
    with pytest.raises(simtune.SpecError, match="no controller set named 'nope'"):
        simtune.load_spec(TWO_LOOPS).episode("nope")


def test_a_bench_folder(cli_run, tmp_path):
    suite = ROOT / "tests" / "specs" / "two_loops_suite.yaml"
    out = tmp_path / "bench"
    run_cli("bench", suite, "--controllers", cli_run, "--out", out, "--jobs", "2")
    bench = simtune.open_run(out)
    assert isinstance(bench, simtune.Bench)
    s = bench.summary
    assert isinstance(s, BenchSummary)
    raw = json.loads((out / "summary.json").read_text())
    assert [r.controller_set for r in s.table] == [r["controller_set"] for r in raw["table"]]
    assert [r.cost_mean for r in s.table] == [r["cost_mean"] for r in raw["table"]]
    assert len(bench.trials()) == s.trials == len(s.results)
    assert list(bench.table()["controller_set"]) == [r["controller_set"] for r in raw["table"]]
    costs = {(r.case, r.controller_set): r.cost for r in s.results}
    for _, r in bench.trials().iterrows():
        c = costs[(r["case"], r["controller_set"])]
        assert r["cost"] == c or (c is None and math.isnan(r["cost"]))


def test_a_compare_stage_on_cases_reads_back_as_types(tmp_path):
    from simtune.summary import CaseTableRow, CompareStageSummary
    spec_file = ROOT / "python" / "tests" / "specs" / "two_loops_cases.yaml"
    summary = simtune.load_spec(spec_file).run(out=tmp_path / "run", jobs=2)
    raw = json.loads((tmp_path / "run" / "summary.json").read_text())
    compare = summary.stages[1].body
    assert isinstance(compare, CompareStageSummary)
    cases = compare.cases
    assert cases.baseline == "baseline"
    assert cases.names == {"train": ["small"], "held_out": ["huge"]}
    raw_tables = raw["stages"][1]["cases"]["tables"]
    for role, rows in cases.tables.items():
        assert all(isinstance(r, CaseTableRow) for r in rows)
        assert [r.cost_mean for r in rows] == [r["cost_mean"] for r in raw_tables[role]]
        assert rows[1].wins == raw_tables[role][1]["wins"]
        assert rows[0].metric_means == {k: v for k, v in raw_tables[role][0].items()
                                        if k.endswith("_mean") and k != "cost_mean"}
    assert [(r.case, r.role, r.seed_index, r.controller_set, r.cost) for r in cases.results] == [
        (r["case"], r["role"], r["seed_index"], r["controller_set"], r["cost"])
        for r in raw["stages"][1]["cases"]["results"]]
    assert summary.stages[0].body.cases.names == ["small", "large", "noisy"]
    assert summary.stages[0].body.cases.aggregate == "cvar"
    assert summary.stages[0].body.cases.failed_case == 100.0
