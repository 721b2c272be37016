"""What the Python tests share: the CLI they compare against, the test specs, and a summary
with its timings and paths taken out (what two runs of one spec and seed may differ in)."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
ROOT = Path(os.environ.get("SIMTUNE_SOURCE_ROOT", HERE.parents[1]))
LAG3 = ROOT / "examples" / "python" / "lag3_zn_nlpid.yaml"
TWO_LOOPS = ROOT / "tests" / "specs" / "two_loops_gp_ei.yaml"


def cli() -> str:
    exe = os.environ.get("SIMTUNE_CLI")
    if not exe:
        pytest.skip("SIMTUNE_CLI is not set (the tests run under CTest)")
    return exe


def run_cli(*args: str, check: bool = True) -> subprocess.CompletedProcess:
    return subprocess.run([cli(), *map(str, args)], capture_output=True, text=True, check=check)


def comparable(value):
    """A summary.json (as loaded) without what differs between two runs of the same work, as
    tests/comparable_summary.hpp strips it: wall times (any key containing "wall_seconds", at
    any depth, the episodes' own "episode.wall_seconds" metric too), the job count and the spec
    file's path."""
    if isinstance(value, dict):
        return {k: comparable(v) for k, v in value.items()
                if k not in ("jobs", "spec_file") and "wall_seconds" not in k}
    if isinstance(value, list):
        return [comparable(v) for v in value]
    return value


@pytest.fixture(scope="session")
def python_exe() -> str:
    return sys.executable
