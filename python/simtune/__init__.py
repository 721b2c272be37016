"""simtune from Python: specs, runs, results as data, single episodes, and a study's tune stage as
a problem for outside optimisers (docs/python.md).

    import simtune
    spec = simtune.load_spec("bench/specs/paper.yaml")        # SpecError lists every problem
    summary = spec.run(out="out/paper", jobs=2)               # a RunSummary, as summary.json
    run = simtune.open_run("out/paper")
    trials = run.trials()                                     # a pandas DataFrame
    problem = spec.problem(joint="shoulder_pan", out="out/pan")
    result = problem.evaluate(problem.x0)                     # journaled like a stage's trial

The compiled core (``simtune._simtune``) does the work with the GIL released; this package turns
its results into the types below.
"""

from __future__ import annotations

import json
import math
import os
import threading
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, Optional, Sequence, Union

import numpy as np

from . import _simtune
from ._simtune import RunError, SpecError
from .results import Bench, Run, open_bench, open_run
from .summary import BenchSummary, RunSummary, read_summary

__version__: str = _simtune.__version__
abi_version: int = _simtune.abi_version

__all__ = [
    "SpecError", "RunError", "Spec", "Problem", "Dimension", "Evaluation", "Episode",
    "load_spec", "spec_from_yaml", "spec_from_dict", "episode", "plugins", "describe",
    "plugin_search_dirs", "set_plugin_path", "open_run", "open_bench", "Run", "Bench",
    "RunSummary", "BenchSummary", "read_summary",
]

PathLike = Union[str, os.PathLike]

# ---------------------------------------------------------------------------------------------
# Plugins: discovered once per process (as the CLI does per run), again after set_plugin_path.

_plugins_lock = threading.Lock()
_plugins: Optional[_simtune.Plugins] = None
_plugin_paths: list[str] = []


def set_plugin_path(paths: Sequence[PathLike], *, allow_unsafe: bool = False) -> None:
    """Search ``paths`` first for plugins (as ``--plugin-path``); then SIMTUNE_PLUGIN_PATH and
    the plugin folder next to libsimtune. Specs loaded afterwards use the new search."""
    global _plugins, _plugin_paths
    with _plugins_lock:
        _plugin_paths = [os.fspath(Path(p).resolve()) for p in paths]
        _plugins = _simtune.Plugins(_plugin_paths, True, allow_unsafe)


def _registry() -> _simtune.Plugins:
    global _plugins
    with _plugins_lock:
        if _plugins is None:
            _plugins = _simtune.Plugins(_plugin_paths, True, False)
        return _plugins


def plugins() -> list[dict[str, str]]:
    """Every plugin found, as ``simtune plugins --json`` prints them:
    ``[{name, kind, version, summary, library}, ...]``."""
    return _registry().list()


def describe(name: str) -> dict[str, Any]:
    """A plugin's parameters (and a Problem's space), as ``simtune describe NAME --json``
    prints it; ``name`` may carry a Problem's parameters (``"synthetic:function=levy10"``)."""
    return _registry().describe(name)


def plugin_search_dirs() -> list[dict[str, str]]:
    """The folders searched for plugins, in order (``simtune plugins -v``)."""
    return _registry().search_dirs()


# ---------------------------------------------------------------------------------------------
# Results of evaluations and episodes

@dataclass(frozen=True)
class Dimension:
    """One dimension of a problem's search space, in physical units."""
    name: str
    lower: float
    upper: float
    log: bool


@dataclass
class Evaluation:
    """One trial: ``cost`` when ``ok``, else NaN with the failure's ``reason`` and ``message``;
    the objective's metrics; the trial's number in the problem's journal (-1: not journaled)."""
    ok: bool
    cost: float
    reason: str
    message: str
    metrics: dict[str, float]
    trial: int
    wall_seconds: float

    @classmethod
    def _of(cls, d: dict) -> "Evaluation":
        return cls(d["ok"], d["cost"] if d["ok"] else math.nan, d["reason"], d["message"],
                   dict(d["metrics"]), d["trial"], d["wall_seconds"])


@dataclass
class Episode:
    """One episode: its outcome and its trace, the columns of a ``traces/*.csv`` file (``time``,
    then ``<joint>.q``, ``.q_ref``, ``.qd``, ``.effort`` per joint, telemetry, extra signals) as
    numpy arrays, in full precision (the CSV keeps 10 significant digits)."""
    ok: bool
    cost: float
    reason: str
    message: str
    metrics: dict[str, float]
    trace: dict[str, np.ndarray] = field(repr=False)

    def frame(self):
        """The trace as a pandas DataFrame with the CSV's columns."""
        import pandas as pd
        return pd.DataFrame(self.trace)


# ---------------------------------------------------------------------------------------------
# Problems

class Problem:
    """A tune stage of a spec as a problem (``Spec.problem``): its search space and
    ``evaluate(x)``, which runs the trial the stage would run at the physical point ``x`` (the
    candidate on the joint(s), every other joint on the stage's starting set, the stage's
    episode seed and cost). With ``out=`` every evaluation is journaled in ``out/journal.sqlite``
    as a trial of that stage, readable with ``open_run(out).trials()``."""

    def __init__(self, core: _simtune.Problem, spec: "Spec"):
        self._core = core
        self.spec = spec
        self.dimensions: list[Dimension] = [Dimension(*d) for d in core.dimensions]

    @property
    def names(self) -> list[str]:
        return [d.name for d in self.dimensions]

    @property
    def bounds(self) -> list[tuple[float, float]]:
        """``[(lower, upper), ...]`` in physical units (what scipy.optimize takes)."""
        return [(d.lower, d.upper) for d in self.dimensions]

    @property
    def x0(self) -> np.ndarray:
        """The stage's first point: the candidate's own (e.g. ZN-equivalent) values."""
        return np.array(self._core.initial_point)

    @property
    def stage_index(self) -> int:
        return self._core.stage_index

    @property
    def joint(self) -> str:
        return self._core.joint

    @property
    def controller_set(self) -> str:
        return self._core.controller_set

    @property
    def seeded_from(self) -> dict[str, Any]:
        return self._core.seeded_from

    @property
    def evaluations(self) -> int:
        """Evaluations so far (with a resumed journal, those recorded before too)."""
        return self._core.evaluations

    def evaluate(self, x: Sequence[float]) -> Evaluation:
        """One trial at physical point ``x``. A point outside what the candidate accepts is a
        failed evaluation (reason ``invalid_parameters``), as in a stage."""
        return Evaluation._of(self._core.evaluate(np.asarray(x, dtype=float)))

    def evaluate_batch(self, xs: Iterable[Sequence[float]], jobs: int = 0) -> list[Evaluation]:
        """Several trials at once on ``jobs`` threads (0: all cores); the same numbers whatever
        ``jobs``, journaled in the order given."""
        return [Evaluation._of(d) for d in
                self._core.evaluate_batch([np.asarray(x, dtype=float) for x in xs], jobs)]

    def cost(self, x: Sequence[float], failed: float = math.inf) -> float:
        """The cost at ``x``, or ``failed`` when the trial failed: a function to minimise."""
        e = self.evaluate(x)
        return e.cost if e.ok else failed

    __call__ = cost

    def to_unit(self, x: Sequence[float]) -> np.ndarray:
        """Physical point to the unit cube (log dimensions in log scale), as optimisers see it."""
        out = []
        for v, d in zip(x, self.dimensions):
            if d.log:
                out.append((math.log(v) - math.log(d.lower)) / (math.log(d.upper) - math.log(d.lower)))
            else:
                out.append((v - d.lower) / (d.upper - d.lower))
        return np.array(out)

    def from_unit(self, u: Sequence[float]) -> np.ndarray:
        """The inverse of ``to_unit``."""
        out = []
        for v, d in zip(u, self.dimensions):
            if d.log:
                out.append(math.exp(math.log(d.lower) + v * (math.log(d.upper) - math.log(d.lower))))
            else:
                out.append(d.lower + v * (d.upper - d.lower))
        return np.array(out)

    def __repr__(self) -> str:
        return (f"Problem(stage={self.stage_index}, joint={self.joint!r}, "
                f"dimensions={self.names})")


# ---------------------------------------------------------------------------------------------
# Specs

class Spec:
    """A loaded spec that ``simtune check`` accepts (``load_spec``, ``spec_from_yaml``,
    ``spec_from_dict``)."""

    def __init__(self, core: _simtune.Spec):
        self._core = core

    @property
    def name(self) -> str:
        return self._core.name

    @property
    def seed(self) -> int:
        return self._core.seed

    @property
    def hash(self) -> str:
        return self._core.hash

    @property
    def file(self) -> Path:
        return Path(self._core.file)

    @property
    def sets(self) -> list[str]:
        """The controller sets the spec declares."""
        return self._core.sets()

    @property
    def joints(self) -> list[str]:
        """The plant's joints (channels)."""
        return self._core.joints()

    @property
    def stages(self) -> list[dict[str, Any]]:
        """The study's stages: index, stage kind, and per kind its sets or its tuning setup."""
        return self._core.stages()

    def run(self, out: Optional[PathLike] = None, *, jobs: int = 0, seed: Optional[int] = None,
            resume: bool = False, traces: bool = True,
            progress: Optional[Callable[[str], None]] = None,
            verbose: bool = False) -> RunSummary:
        """Runs the study as ``simtune run SPEC --out OUT --jobs JOBS [--seed SEED] [--resume]``
        does and returns its summary (the content of ``OUT/summary.json``; ``out`` defaults to
        ``out/<name>``). ``progress`` is called with every progress line the CLI would print
        (``verbose=True`` prints them on stderr too). Ctrl-C (KeyboardInterrupt), or an exception
        raised by ``progress``, stops the run after the trial in flight and is raised again; the
        journal keeps every trial, and ``resume=True`` continues to the same result. Raises
        SpecError for bad input found late and RunError when the study stops on a failure."""
        result = self._core.run("" if out is None else os.fspath(out), jobs, seed, resume,
                                traces, verbose, progress)
        return RunSummary.from_json(result["summary"])

    def problem(self, stage: Optional[int] = None, joint: Optional[str] = None, *,
                out: Optional[PathLike] = None, resume: bool = False,
                seed: Optional[int] = None) -> Problem:
        """Tune stage ``stage`` (index in the study list; None: the first tune stage) over
        ``joint`` (None: the stage's first; a tune_coupled stage: all its joints) as a Problem.
        The stage's starting set is calibrated by the calibrate stages before it, as in a run;
        on a stage with cases each evaluation runs every case episode and aggregates them by the
        stage's rule. With ``out``, evaluations are journaled there (``resume=True`` continues a
        journal)."""
        core = self._core.problem(stage, joint or "", "" if out is None else os.fspath(out),
                                  resume, seed)
        return Problem(core, self)

    def episode(self, set: str, *, seed: Optional[int] = None,
                calibrate: bool = True) -> Episode:
        """One episode of the declared controller set ``set`` on the run's episode seed (the
        seed every tune trial and compare episode uses; or ``seed``), calibrated first by the
        spec's calibrate stages when ``calibrate``."""
        d = self._core.episode(set, seed, calibrate)
        return Episode(d["ok"], d["cost"] if d["ok"] else math.nan, d["reason"], d["message"],
                       dict(d["metrics"]), d["trace"])

    def __repr__(self) -> str:
        return f"Spec({self.name!r}, file={os.fspath(self.file)!r}, seed={self.seed})"


def load_spec(source: Union[PathLike, str, Mapping], *,
              base_dir: Optional[PathLike] = None) -> Spec:
    """A spec from a file path, from YAML text (a string with a newline or starting with ``{``)
    or from a dict (as ``spec_from_dict``). Raises SpecError carrying every problem, each with
    file:line:column and key path, as ``simtune check`` prints them (``err.diagnostics``)."""
    if isinstance(source, Mapping):
        return spec_from_dict(source, base_dir=base_dir)
    if isinstance(source, str) and ("\n" in source or source.lstrip().startswith("{")):
        return spec_from_yaml(source, base_dir=base_dir)
    return Spec(_simtune.load_spec(os.fspath(source), _registry()))


def spec_from_yaml(text: str, *, base_dir: Optional[PathLike] = None,
                   file_name: str = "inline.yaml") -> Spec:
    """A spec from YAML text, read as if it were the file ``base_dir/file_name`` (``base_dir``
    defaults to the current folder): messages name that file, paths in the spec are relative
    to ``base_dir``, and the spec's name defaults to the file's stem."""
    base = Path(base_dir) if base_dir is not None else Path.cwd()
    return Spec(_simtune.parse_spec(text, os.fspath(base.resolve() / file_name), _registry()))


def spec_from_dict(spec: Mapping, *, base_dir: Optional[PathLike] = None,
                   file_name: str = "inline.yaml") -> Spec:
    """A spec from a dict with the YAML's structure. It is written as indented JSON (which is
    YAML), so a SpecError's line and column point into ``json.dumps(spec, indent=2)``."""
    return spec_from_yaml(json.dumps(spec, indent=2), base_dir=base_dir, file_name=file_name)


def episode(plant: Mapping, controllers: Sequence[Mapping], objective: Mapping, *,
            seed: int = 0, episode_seed: Optional[int] = None,
            base_dir: Optional[PathLike] = None, calibrate: bool = True) -> Episode:
    """One episode built from plugin names and parameters, without a spec file: ``plant`` and
    ``objective`` are ``{"plugin": ..., <parameters>}``, ``controllers`` a set's list of
    ``{"plugin": ..., "joints": ..., <parameters>}``; calibrated first when a controller asks
    for it (Ziegler-Nichols). Paths are relative to ``base_dir`` (default: the current folder).
    """
    d = {"spec_version": 1, "name": "episode", "seed": seed, "plant": dict(plant),
         "controllers": {"set": [dict(c) for c in controllers]}, "objective": dict(objective),
         "study": [{"stage": "calibrate", "controllers": ["set"]},
                   {"stage": "compare", "controllers": ["set"]}]}
    return spec_from_dict(d, base_dir=base_dir).episode("set", seed=episode_seed,
                                                        calibrate=calibrate)
