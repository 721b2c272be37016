"""Run and bench folders as data: the summary as types, the journal's trials as a DataFrame, the
traces as numpy arrays or DataFrames (docs/python.md, "Results as data").

A folder holds what ``simtune run`` or ``simtune bench`` wrote: ``summary.json``,
``journal.sqlite`` (one row per trial) and ``traces/*.csv``; a problem's folder
(``Spec.problem(out=...)``) holds only the journal.
"""

from __future__ import annotations

import json
import os
import sqlite3
from pathlib import Path
from typing import Any, Optional, Union

import numpy as np

from .summary import BenchSummary, RunSummary, read_summary

__all__ = ["Run", "Bench", "open_run", "open_bench"]

PathLike = Union[str, os.PathLike]

# The journal's columns (core/src/store/journal.cpp), in the DataFrame's order; "case_name" is
# shown as "case", as summary.json names it.
_COLUMNS = ["stage_index", "stage", "trial", "joint", "controller_set", "case_name", "ok", "cost",
            "reason", "message", "wall_seconds"]


def column_names(header: list[str]) -> list[str]:
    """A trace file's column names with repeats told apart as pandas.read_csv does (the second
    "a.e" is "a.e.1"): two controllers of one set can report telemetry of the same name on one
    joint (a tuned candidate and the member it took the joint from)."""
    seen: dict[str, int] = {}
    out = []
    for c in header:
        n = seen.get(c, 0)
        seen[c] = n + 1
        out.append(c if n == 0 else f"{c}.{n}")
    return out


class Run:
    """A run folder (``simtune run``, ``Spec.run``), a bench folder (``simtune bench``; see
    ``Bench``) or a problem's journal folder."""

    def __init__(self, directory: PathLike):
        self.dir = Path(directory)
        if not self.dir.is_dir():
            raise FileNotFoundError(f"{self.dir} is not a folder")
        if not (self.dir / "summary.json").exists() and not (self.dir / "journal.sqlite").exists():
            raise FileNotFoundError(
                f"{self.dir} is not a run, bench or problem folder (no summary.json, no "
                "journal.sqlite)")

    @property
    def summary(self) -> Optional[Union[RunSummary, BenchSummary]]:
        """summary.json as a RunSummary or BenchSummary (None for a problem's folder)."""
        f = self.dir / "summary.json"
        if not f.exists():
            return None
        with open(f, encoding="utf-8") as fh:
            return read_summary(json.load(fh))

    def _connect(self) -> sqlite3.Connection:
        f = self.dir / "journal.sqlite"
        if not f.exists():
            raise FileNotFoundError(f"{f} does not exist")
        return sqlite3.connect(f"file:{f.resolve()}?mode=ro", uri=True)

    def journal_meta(self) -> dict[str, str]:
        """The journal's header: format, spec_hash, seed, kind (run, bench, problem), inputs."""
        with self._connect() as db:
            return dict(db.execute("SELECT key, value FROM meta").fetchall())

    def trial_records(self) -> list[dict[str, Any]]:
        """Every journaled trial as a dict (parameters and metrics as dicts), in journal order."""
        with self._connect() as db:
            rows = db.execute(
                "SELECT stage_index, stage, trial, joint, controller_set, case_name, ok, cost, "
                "reason, message, wall_seconds, parameters, metrics FROM trials ORDER BY id"
            ).fetchall()
        out = []
        for r in rows:
            d = dict(zip(_COLUMNS, r[:11]))
            d["case"] = d.pop("case_name")
            d["ok"] = bool(d["ok"])
            d["cost"] = float("nan") if d["cost"] is None else d["cost"]
            d["parameters"] = json.loads(r[11])
            d["metrics"] = json.loads(r[12])
            out.append(d)
        return out

    def trials(self):
        """One row per journaled trial (journal order): stage_index, stage, trial, joint,
        controller_set, case, ok, cost (NaN when failed), reason, message, wall_seconds, then
        every parameter as ``parameters.<name>`` and every metric as ``metrics.<name>`` (nested
        values flattened with dots, as pandas.json_normalize does; a compare or bench trial's
        parameters, its set's members, are one column ``parameters.set``)."""
        import pandas as pd
        records = self.trial_records()
        head = pd.DataFrame([{k: v for k, v in r.items() if k not in ("parameters", "metrics")}
                             for r in records],
                            columns=[c if c != "case_name" else "case" for c in _COLUMNS])
        # A compare or bench trial's parameters are its set's members (a list): "parameters.set".
        params = pd.json_normalize([r["parameters"] if isinstance(r["parameters"], dict)
                                    else {"set": r["parameters"]} for r in records]
                                   ).add_prefix("parameters.")
        metrics = pd.json_normalize([r["metrics"] for r in records]).add_prefix("metrics.")
        if not records:
            return head
        return pd.concat([head, params, metrics], axis=1)

    def calibrations(self) -> list[dict[str, Any]]:
        """Every journaled calibration: stage_index, controller_set, entry (the member) and the
        result (parameters, report, episodes, wall_seconds; or failed and error)."""
        with self._connect() as db:
            rows = db.execute("SELECT stage_index, controller_set, entry, result FROM calibrations "
                              "ORDER BY stage_index, controller_set, entry").fetchall()
        return [{"stage_index": a, "controller_set": b, "entry": c, "result": json.loads(d)}
                for a, b, c, d in rows]

    def traces(self) -> list[str]:
        """The names of the traces in traces/ (file stems: ``compare_<set>``, ...)."""
        d = self.dir / "traces"
        return sorted(p.stem for p in d.glob("*.csv")) if d.is_dir() else []

    def _trace_file(self, name: str) -> Path:
        d = self.dir / "traces"
        for candidate in (d / f"{name}.csv", d / f"compare_{name}.csv"):
            if candidate.exists():
                return candidate
        raise KeyError(f"no trace '{name}' in {d} (have: {', '.join(self.traces()) or 'none'})")

    def trace(self, name: str):
        """A trace as a DataFrame with the CSV's columns; ``name`` is a file stem or a compared
        set's name (``"baseline"`` finds ``compare_baseline.csv``)."""
        import pandas as pd
        return pd.read_csv(self._trace_file(name), float_precision="round_trip")

    def trace_arrays(self, name: str) -> dict[str, np.ndarray]:
        """A trace as ``{column: numpy array}`` in the CSV's column order."""
        f = self._trace_file(name)
        with open(f, encoding="utf-8") as fh:
            header = fh.readline().rstrip("\n").split(",")
        data = np.loadtxt(f, delimiter=",", skiprows=1, ndmin=2)
        return {c: data[:, i].copy() for i, c in enumerate(column_names(header))}

    def __repr__(self) -> str:
        return f"{type(self).__name__}({os.fspath(self.dir)!r})"


class Bench(Run):
    """A bench folder (``simtune bench``): the same access, and ``table()`` as a DataFrame."""

    def table(self):
        """The bench table (one row per controller set), as ``simtune bench`` prints it."""
        import pandas as pd
        s = self.summary
        if not isinstance(s, BenchSummary):
            raise ValueError(f"{self.dir} is not a bench folder")
        return pd.DataFrame(s.raw["table"])

    def results(self):
        """Every episode of the bench (case, seed, set, outcome) as a DataFrame."""
        import pandas as pd
        s = self.summary
        if not isinstance(s, BenchSummary):
            raise ValueError(f"{self.dir} is not a bench folder")
        return pd.DataFrame(s.raw["results"])


def open_run(directory: PathLike) -> Run:
    """The run (or bench, or problem journal) folder ``directory``."""
    r = Run(directory)
    s = r.summary
    return Bench(directory) if isinstance(s, BenchSummary) else r


def open_bench(directory: PathLike) -> Bench:
    """The bench folder ``directory``."""
    return Bench(directory)
