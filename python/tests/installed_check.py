"""Run by run_installed_test.cmake: the installed package, its libsimtune and its plugins are
the prefix's (argv[1]), and an episode runs."""

import os
import sys
from pathlib import Path

import simtune

prefix = Path(sys.argv[1]).resolve()
assert Path(simtune.__file__).resolve().is_relative_to(prefix), simtune.__file__
dirs = simtune.plugin_search_dirs()
assert [Path(d["path"]) for d in dirs] == [prefix / "lib" / "simtune" / "plugins"], dirs
names = {p["name"] for p in simtune.plugins()}
assert {"lti.process", "pid", "iae_cost"} <= names, names
ep = simtune.episode({"plugin": "lti.process", "duration": 2.0},
                     [{"plugin": "pid", "joints": "all", "kp": 2.0, "ki": 1.0}],
                     {"plugin": "iae_cost"})
assert ep.ok and ep.cost > 0 and len(ep.trace["time"]) == 201, ep
print(f"installed simtune {simtune.__version__} from {prefix}: ok")
