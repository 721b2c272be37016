"""Runs through Python: the same numbers as the CLI, whatever the thread count; Ctrl-C leaves a
journal that resume=True continues to the same result."""

import json
import os
import signal
import subprocess
import sys
import textwrap

import pytest

import simtune
from simtune.summary import CompareStageSummary, RunSummary, TuneStageSummary
from conftest import LAG3, ROOT, TWO_LOOPS, comparable, run_cli


def summary_file(d):
    return json.loads((d / "summary.json").read_text())


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "run"
    run_cli("run", TWO_LOOPS, "--out", out, "--jobs", "1")
    return out


def test_a_python_run_gives_the_cli_s_numbers_to_the_last_digit(cli_run, tmp_path):
    spec = simtune.load_spec(TWO_LOOPS)
    summary = spec.run(out=tmp_path / "py", jobs=1)
    assert isinstance(summary, RunSummary)
    assert comparable(summary.raw) == comparable(summary_file(cli_run))
    assert comparable(summary_file(tmp_path / "py")) == comparable(summary_file(cli_run))


def test_the_summary_is_typed(cli_run, tmp_path):
    summary = simtune.load_spec(TWO_LOOPS).run(out=tmp_path / "py", jobs=1)
    tune, compare = summary.stages[0].body, summary.stages[1].body
    assert isinstance(tune, TuneStageSummary) and isinstance(compare, CompareStageSummary)
    raw = summary_file(cli_run)
    group = raw["stages"][0]["joints"][0]
    assert tune.joints[0].joint == "a"
    assert tune.joints[0].best_cost == group["best_cost"]
    assert tune.joints[0].best_parameters == group["best_parameters"]
    assert tune.joints[0].history == group["history"]
    assert tune.evaluations == 10 and tune.optimizer == "gp_ei" and tune.as_set == "tuned"
    assert summary.trials == raw["trials"] == 10 + 2
    assert summary.compare["tuned"].cost == raw["compare"]["tuned"]["cost"]
    assert summary.plant.channels[0].name == "a"
    assert summary.failed is False


def test_jobs_2_gives_the_numbers_of_jobs_1(cli_run, tmp_path):
    spec = simtune.load_spec(TWO_LOOPS)
    one = spec.run(out=tmp_path / "one", jobs=1)
    two = spec.run(out=tmp_path / "two", jobs=2)
    assert comparable(two.raw) == comparable(one.raw)


def test_seed_replaces_the_spec_s_seed_as_the_cli_s_does(tmp_path):
    run_cli("run", TWO_LOOPS, "--out", tmp_path / "cli", "--seed", "9", "--jobs", "2")
    py = simtune.load_spec(TWO_LOOPS).run(out=tmp_path / "py", seed=9, jobs=2)
    assert py.seed == 9
    assert comparable(py.raw) == comparable(summary_file(tmp_path / "cli"))


def test_progress_sees_every_line_and_an_exception_in_it_stops_the_run(tmp_path):
    spec = simtune.load_spec(TWO_LOOPS)
    lines = []
    spec.run(out=tmp_path / "full", jobs=1, progress=lines.append)
    assert sum("trial" in line for line in lines) == 10
    assert any(line.startswith("[2/2 compare] tuned: J = ") for line in lines)

    class Stop(Exception):
        pass

    seen = []

    def stop_after_four(line):
        seen.append(line)
        if len(seen) == 4:
            raise Stop()

    with pytest.raises(Stop):
        spec.run(out=tmp_path / "stopped", jobs=1, progress=stop_after_four)
    assert len(seen) == 4  # not called again once it raised
    stopped = summary_file(tmp_path / "stopped")
    assert stopped["failed"] is True and "stopped at [1/2 tune]" in stopped["stages"][0]["error"]
    assert simtune.open_run(tmp_path / "stopped").trials().shape[0] == 4
    resumed = spec.run(out=tmp_path / "stopped", jobs=1, resume=True)
    assert comparable(resumed.raw) == comparable(summary_file(tmp_path / "full"))


# Ctrl-C while the run waits in its progress callback: the parent sends SIGINT once the child
# says it waits after its third tuning trial, so the journal holds exactly three.
INTERRUPTED_IN_CALLBACK = textwrap.dedent("""\
    import sys, time
    import simtune
    trials = 0
    def show(line):
        global trials
        trials += " trial " in line
        if trials == 3:
            print("waiting", flush=True)
            time.sleep(600)  # until Ctrl-C
    simtune.load_spec(sys.argv[1]).run(out=sys.argv[2], jobs=1, progress=show)
    print("finished", flush=True)
    """)

# Ctrl-C while the core runs trials, no callback: a thread of the child sends it SIGINT once the
# journal holds a trial; the core sees it at the next trial boundary (PyErr_CheckSignals).
INTERRUPTED_IN_CORE = textwrap.dedent("""\
    import os, signal, sqlite3, sys, threading, time
    import simtune
    journal = os.path.join(sys.argv[2], "journal.sqlite")
    def interrupt_after_the_first_trial():
        while True:
            try:
                db = sqlite3.connect(f"file:{journal}?mode=ro", uri=True)
                if db.execute("SELECT COUNT(*) FROM trials").fetchone()[0] > 0:
                    os.kill(os.getpid(), signal.SIGINT)
                    return
            except sqlite3.Error:
                pass
            time.sleep(0.005)
    threading.Thread(target=interrupt_after_the_first_trial, daemon=True).start()
    simtune.load_spec(sys.argv[1]).run(out=sys.argv[2], jobs=1)
    print("finished", flush=True)
    """)


def test_ctrl_c_in_the_progress_callback_stops_cleanly_and_resume_finishes(tmp_path):
    script = tmp_path / "interrupted.py"
    script.write_text(INTERRUPTED_IN_CALLBACK)
    out = tmp_path / "run"
    child = subprocess.Popen([sys.executable, str(script), str(LAG3), str(out)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    for line in child.stdout:
        if line.strip() == "waiting":
            child.send_signal(signal.SIGINT)  # what Ctrl-C in a terminal sends
            break
    rest, err = child.communicate(timeout=300)
    assert child.returncode != 0 and "finished" not in rest
    assert "KeyboardInterrupt" in err
    stopped = summary_file(out)
    assert stopped["failed"] is True and "stopped at [2/3 tune]" in stopped["stages"][1]["error"]
    assert (simtune.open_run(out).trials()["stage"] == "tune").sum() == 3
    resumed = simtune.load_spec(LAG3).run(out=out, jobs=1, resume=True)
    full = simtune.load_spec(LAG3).run(out=tmp_path / "full", jobs=1)
    assert comparable(resumed.raw) == comparable(full.raw)


def test_ctrl_c_while_the_core_runs_stops_at_the_next_trial(tmp_path):
    spec = ROOT / "bench" / "python" / "lti_random_100_long.yaml"
    script = tmp_path / "interrupted.py"
    script.write_text(INTERRUPTED_IN_CORE)
    out = tmp_path / "run"
    child = subprocess.run([sys.executable, str(script), str(spec), str(out)],
                           capture_output=True, text=True, timeout=300)
    assert child.returncode != 0 and "finished" not in child.stdout
    assert "KeyboardInterrupt" in child.stderr
    journaled = len(simtune.open_run(out).trials())
    assert 1 <= journaled < 100
    assert summary_file(out)["failed"] is True
    resumed = simtune.load_spec(spec).run(out=out, jobs=1, resume=True)
    assert resumed.trials == 100
    assert comparable(resumed.raw) == comparable(
        simtune.load_spec(spec).run(out=tmp_path / "full", jobs=1).raw)


def test_a_run_into_a_used_folder_is_refused_with_a_run_error(cli_run):
    with pytest.raises(simtune.RunError, match="journal"):
        simtune.load_spec(TWO_LOOPS).run(out=cli_run, jobs=1)
