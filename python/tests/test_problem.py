"""A tune stage as a problem: evaluate(x) runs the stage's trial (the same cost as the journaled
one, to the last digit), is journaled like it, and evaluate_batch's numbers do not depend on
jobs."""

import math
from pathlib import Path

import numpy as np
import pytest

import simtune
from conftest import LAG3, TWO_LOOPS, comparable, run_cli


@pytest.fixture(scope="module")
def lag3_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "lag3"
    run_cli("run", LAG3, "--out", out, "--jobs", "2")
    return out


@pytest.fixture(scope="module")
def lag3_spec():
    return simtune.load_spec(LAG3)


def test_the_space_is_the_stage_s(lag3_spec):
    p = lag3_spec.problem()
    assert p.stage_index == 1 and p.joint == "y" and p.controller_set == "tuned"
    assert p.names == ["kp_min", "kp_max", "tau_p", "kd_max", "tau_d"]
    assert p.bounds == [(0.2, 1.0), (1.0, 3.0), (0.5, 50.0), (0.5, 3.0), (0.5, 50.0)]
    assert [d.log for d in p.dimensions] == [False, False, True, False, True]
    # The first point is the candidate's own values (relative 1.0), clamped into the box.
    assert list(p.x0[[0, 1, 3]]) == [1.0, 1.0, 1.0]
    u = p.to_unit(p.x0)
    np.testing.assert_allclose(p.from_unit(u), p.x0, rtol=1e-12)


def test_evaluate_gives_the_journaled_trial_s_cost(lag3_run, lag3_spec):
    run = simtune.open_run(lag3_run)
    p = lag3_spec.problem()
    group = run.summary.stages[1].body.joints[0]
    assert p.seeded_from == group.seeded_from  # calibrated as in the run: the same ZN gains
    trials = [r for r in run.trial_records() if r["stage"] == "tune"]
    assert len(trials) == 12
    for r in trials[:3] + [trials[group.best_trial]]:
        x = [r["parameters"][n] for n in p.names]
        e = p.evaluate(x)
        assert e.ok == r["ok"]
        assert e.cost == r["cost"]
        assert comparable(e.metrics) == comparable(r["metrics"])
    assert p.evaluations == 4


def test_evaluations_are_journaled_like_a_stage_s_trials(lag3_run, lag3_spec, tmp_path):
    stage_trials = [r for r in simtune.open_run(lag3_run).trial_records() if r["stage"] == "tune"]
    p = lag3_spec.problem(out=tmp_path / "p")
    xs = [[r["parameters"][n] for n in p.names] for r in stage_trials[:3]]
    results = [p.evaluate(x) for x in xs]
    assert [e.trial for e in results] == [0, 1, 2]
    journal = simtune.open_run(tmp_path / "p")
    assert journal.summary is None and journal.journal_meta()["kind"] == "problem"
    rows = journal.trial_records()
    keys = ("stage_index", "stage", "trial", "joint", "controller_set", "case", "ok", "cost",
            "parameters", "metrics")
    assert [comparable({k: r[k] for k in keys}) for r in rows] == [
        comparable({k: r[k] for k in keys}) for r in stage_trials[:3]]
    df = journal.trials()
    assert list(df["cost"]) == [e.cost for e in results]
    del p  # releases the folder's lock
    resumed = lag3_spec.problem(out=tmp_path / "p", resume=True)
    assert resumed.evaluations == 3
    assert resumed.evaluate(xs[0]).trial == 3


def test_evaluate_batch_is_the_same_with_any_jobs(lag3_spec):
    p = lag3_spec.problem()
    rng = np.random.default_rng(3)
    xs = [p.from_unit(rng.random(len(p.names))) for _ in range(5)]
    one = p.evaluate_batch(xs, jobs=1)
    two = p.evaluate_batch(xs, jobs=2)
    singles = [p.evaluate(x) for x in xs]
    assert [e.cost for e in one] == [e.cost for e in two] == [e.cost for e in singles]
    assert [comparable(e.metrics) for e in one] == [comparable(e.metrics) for e in two]
    assert [e.trial for e in one] == [-1] * 5  # no journal


def test_bad_points(lag3_spec):
    p = lag3_spec.problem()
    with pytest.raises(ValueError, match="has 5 coordinates"):
        p.evaluate([1.0, 2.0])
    e = p.evaluate([0.5, 2.0, -1.0, 1.0, 1.0])  # tau_p < 0: the candidate's schema refuses it
    assert not e.ok and e.reason == "invalid_parameters" and "tau_p" in e.message
    assert math.isnan(e.cost)
    assert p.cost([0.5, 2.0, -1.0, 1.0, 1.0]) == math.inf


def test_a_problem_of_a_stage_that_is_not_a_tune_stage_is_refused(lag3_spec):
    with pytest.raises(simtune.SpecError, match="is a compare stage"):
        lag3_spec.problem(stage=2)
    with pytest.raises(simtune.SpecError, match="there is no study\\[7\\]"):
        lag3_spec.problem(stage=7)
    with pytest.raises(simtune.SpecError, match="'q' is not tuned by study\\[1\\]"):
        lag3_spec.problem(joint="q")


def test_the_two_loop_problem_matches_its_run(tmp_path):
    run_cli("run", TWO_LOOPS, "--out", tmp_path / "run", "--jobs", "1")
    p = simtune.load_spec(TWO_LOOPS).problem(joint="a")
    for r in simtune.open_run(tmp_path / "run").trial_records():
        if r["stage"] != "tune":
            continue
        assert p.evaluate([r["parameters"]["kp"], r["parameters"]["ki"]]).cost == r["cost"]


def test_python_threads_evaluate_side_by_side_with_the_gil_released(lag3_spec):
    import threading
    problems = [lag3_spec.problem(), lag3_spec.problem()]
    rng = np.random.default_rng(5)
    xs = [problems[0].from_unit(rng.random(5)) for _ in range(4)]
    expected = [problems[0].evaluate(x).cost for x in xs]
    got = [None, None]

    def work(i):
        got[i] = [problems[i].evaluate(x).cost for x in xs]

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert got == [expected, expected]


def test_a_stage_with_cases_is_evaluated_and_journaled_as_the_stage_does(tmp_path):
    spec_file = Path(__file__).parent / "specs" / "two_loops_cases.yaml"
    run_cli("run", spec_file, "--out", tmp_path / "run", "--jobs", "2")
    stage_records = [r for r in simtune.open_run(tmp_path / "run").trial_records()
                     if r["stage"] == "tune"]
    candidates = [r for r in stage_records if r["case"] == ""]
    assert len(candidates) == 5 and len(stage_records) == 5 * 7  # 3 cases x 2 seeds + aggregate
    p = simtune.load_spec(spec_file).problem(out=tmp_path / "p")
    xs = [[r["parameters"]["kp"], r["parameters"]["ki"]] for r in candidates]
    results = p.evaluate_batch(xs[:2], jobs=2) + [p.evaluate(x) for x in xs[2:]]
    assert [e.cost for e in results] == [r["cost"] for r in candidates]
    # The candidate's metrics keep each case episode's cost, as the stage's do.
    assert {k: v for k, v in results[0].metrics.items() if k.startswith("case.")} == {
        k: v for k, v in candidates[0]["metrics"].items() if k.startswith("case.")}
    keys = ("stage_index", "stage", "trial", "joint", "controller_set", "case", "ok", "cost",
            "parameters")
    assert [{k: r[k] for k in keys} for r in simtune.open_run(tmp_path / "p").trial_records()] == [
        {k: r[k] for k in keys} for r in stage_records]
