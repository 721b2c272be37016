"""Plugins as data: the same content as `simtune plugins --json` and `simtune describe --json`."""

import json

import pytest

import simtune
from conftest import run_cli


def test_plugins_are_what_the_cli_lists():
    listed = json.loads(run_cli("plugins", "--json").stdout)
    assert simtune.plugins() == listed
    names = {p["name"] for p in listed}
    assert {"pid", "nonlinear_pid", "gp_ei", "lti.process", "iae_cost"} <= names


@pytest.mark.parametrize("name", ["pid", "nonlinear_pid", "gp_ei", "synthetic:function=branin"])
def test_describe_is_what_the_cli_describes(name):
    assert simtune.describe(name) == json.loads(run_cli("describe", name, "--json").stdout)


def test_describe_gives_types_bounds_and_docs():
    d = simtune.describe("nonlinear_pid")
    assert d["kind"] == "controller"
    tau_p = next(p for p in d["parameters"] if p["name"] == "tau_p")
    assert tau_p["type"].startswith("real") and tau_p["tunable"] and tau_p["doc"]


def test_an_unknown_plugin_is_a_spec_error():
    with pytest.raises(simtune.SpecError, match="no plugin named 'nothing'; available: "):
        simtune.describe("nothing")


def test_the_search_folders_are_named():
    dirs = simtune.plugin_search_dirs()
    assert dirs and all(set(d) == {"path", "origin"} for d in dirs)
    assert any(d["origin"] == "next to libsimtune" for d in dirs)
