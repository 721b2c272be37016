"""Bad specs: one SpecError carrying every problem, each located, as `simtune check` prints it."""

import textwrap

import pytest

import simtune
from conftest import TWO_LOOPS, run_cli

BAD = textwrap.dedent("""\
    spec_version: 1
    name: bad
    plant: {plugin: lti.process, duration: -4.0, control_periodd: 0.01}
    controllers:
      baseline:
        - {plugin: pid, joints: all, kp: abc}
    objective: {plugin: no_such_objective}
    study:
      - {stage: compare, controllers: [baseline]}
    """)

# A structural problem: found by the first phase of loading, before the plugins are asked.
MISSING_SET = BAD.replace("controllers: [baseline]}", "controllers: [baseline, missing]}")


def test_every_problem_is_reported_as_simtune_check_prints_it(tmp_path):
    f = tmp_path / "bad.yaml"
    f.write_text(BAD)
    with pytest.raises(simtune.SpecError) as err:
        simtune.load_spec(f)
    diagnostics = err.value.diagnostics
    assert len(diagnostics) >= 4  # the plant's two, the PID's kp, the objective's plugin
    check = run_cli("check", f, check=False)
    assert check.returncode == 2
    printed = [line[len("error: "):] for line in check.stderr.splitlines()
               if line.startswith("error: ")]
    assert [d["text"] for d in diagnostics] == printed
    assert str(err.value) == "\n".join(printed)
    for d in diagnostics:
        assert d["file"] == str(f)
        assert d["line"] > 0 and d["column"] > 0
        assert d["text"].startswith(f"{f}:{d['line']}:{d['column']}")


def test_a_problem_names_its_line_column_and_key_path(tmp_path):
    f = tmp_path / "bad.yaml"
    f.write_text(MISSING_SET)
    with pytest.raises(simtune.SpecError) as err:
        simtune.load_spec(f)
    missing = [d for d in err.value.diagnostics if "missing" in d["message"]]
    assert missing, err.value.diagnostics
    assert missing[0]["line"] == 9
    assert missing[0]["key_path"].startswith("study[0]")


def test_yaml_text_is_located_in_the_text_and_named_as_the_given_file(tmp_path):
    with pytest.raises(simtune.SpecError) as err:
        simtune.load_spec(MISSING_SET, base_dir=tmp_path)
    f = tmp_path.resolve() / "inline.yaml"
    assert [(d["file"], d["line"]) for d in err.value.diagnostics] == [(str(f), 9)]


def test_a_missing_file_is_a_spec_error(tmp_path):
    with pytest.raises(simtune.SpecError, match="does not exist"):
        simtune.load_spec(tmp_path / "nothing.yaml")


def test_a_dict_spec_loads_like_its_yaml(tmp_path):
    import yaml  # python3-yaml (scripts/setup.sh)
    d = yaml.safe_load(TWO_LOOPS.read_text())
    spec = simtune.spec_from_dict(d, base_dir=TWO_LOOPS.parent)
    from_file = simtune.load_spec(TWO_LOOPS)
    assert spec.name == from_file.name == "two-loops-gp-ei"
    assert spec.seed == 7
    assert spec.sets == ["baseline"]
    assert spec.joints == ["a", "b"]
    assert [s["stage"] for s in spec.stages] == ["tune", "compare"]
    assert spec.stages[0]["search"][0] == {"name": "kp", "lower": 0.2, "upper": 20.0, "log": True}
    # The same spec from a dict and from its file: the same episode, to the last digit.
    assert spec.episode("baseline").cost == from_file.episode("baseline").cost


def test_late_errors_found_when_the_study_is_built_are_spec_errors(tmp_path):
    text = TWO_LOOPS.read_text().replace("joints: [a]", "joints: [c]")
    with pytest.raises(simtune.SpecError) as err:
        simtune.spec_from_yaml(text, base_dir=tmp_path)
    assert any("unknown joint 'c'" in d["message"] for d in err.value.diagnostics)
