"""summary.json as types: the same types as the C++ core's (core/src/store/summary.hpp), read
from the same keys (docs/schemas/run_summary.schema.json and bench_summary.schema.json).

Values that belong to a plugin (parameters, a calibration report, metrics, the gains a candidate
was seeded with) stay dicts, as in C++. Every object keeps the JSON it was read from in ``raw``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional, Union

__all__ = [
    "EpisodeSummary", "CaseEpisodeSummary", "SetMemberSummary", "ComponentSummary",
    "ChannelSummary", "EventSummary", "PlantSummary", "CalibrationSummary",
    "CalibrateStageSummary", "TuneCasesSummary", "TunedGroupSummary", "TuneStageSummary",
    "CaseTableRow", "CompareCasesSummary", "CompareStageSummary", "StageResult", "RunSummary",
    "BenchTableRow", "BenchCaseSummary", "BenchPlantSummary", "BenchSummary", "read_summary",
]


def _sets(j: dict) -> dict[str, list["SetMemberSummary"]]:
    return {name: [SetMemberSummary.from_json(m) for m in members]
            for name, members in j.items()}


def _other_numbers(j: dict, known: set[str]) -> dict[str, float]:
    return {k: v for k, v in j.items() if k not in known and isinstance(v, (int, float))
            and not isinstance(v, bool)}


@dataclass
class EpisodeSummary:
    """One episode's outcome: ``cost`` is None when it failed (``reason``, ``message`` say why)."""
    ok: bool
    cost: Optional[float]
    reason: str
    message: str
    metrics: dict[str, Any]

    @classmethod
    def from_json(cls, j: dict) -> "EpisodeSummary":
        return cls(j["ok"], j["cost"], j["reason"], j["message"], j["metrics"])


@dataclass
class CaseEpisodeSummary:
    case: str
    seed_index: int
    controller_set: str
    ok: bool
    cost: Optional[float]
    reason: str
    message: str
    role: Optional[str] = None

    @classmethod
    def from_json(cls, j: dict) -> "CaseEpisodeSummary":
        return cls(j["case"], j["seed_index"], j["controller_set"], j["ok"], j["cost"],
                   j["reason"], j["message"], j.get("role"))


@dataclass
class SetMemberSummary:
    plugin: str
    joints: list[str]
    parameters: dict[str, Any]
    calibration: Any = None

    @classmethod
    def from_json(cls, j: dict) -> "SetMemberSummary":
        return cls(j["plugin"], list(j["joints"]), j["parameters"], j.get("calibration"))


@dataclass
class ComponentSummary:
    plugin: str
    parameters: dict[str, Any]

    @classmethod
    def from_json(cls, j: dict) -> "ComponentSummary":
        return cls(j["plugin"], j["parameters"])


@dataclass
class ChannelSummary:
    name: str
    effort_limit: float
    position_min: Optional[float] = None
    position_max: Optional[float] = None

    @classmethod
    def from_json(cls, j: dict) -> "ChannelSummary":
        return cls(j["name"], j["effort_limit"], j.get("position_min"), j.get("position_max"))


@dataclass
class EventSummary:
    time: float
    label: str

    @classmethod
    def from_json(cls, j: dict) -> "EventSummary":
        return cls(j["time"], j["label"])


@dataclass
class PlantSummary:
    plugin: str
    parameters: dict[str, Any]
    channels: list[ChannelSummary]
    control_period: float
    duration: float
    events: list[EventSummary]

    @classmethod
    def from_json(cls, j: dict) -> "PlantSummary":
        return cls(j["plugin"], j["parameters"], [ChannelSummary.from_json(c) for c in j["channels"]],
                   j["control_period"], j["duration"],
                   [EventSummary.from_json(e) for e in j["events"]])


@dataclass
class CalibrationSummary:
    member: int
    plugin: str
    report: Any
    parameters: dict[str, Any]
    episodes: int
    wall_seconds: float

    @classmethod
    def from_json(cls, j: dict) -> "CalibrationSummary":
        return cls(j["member"], j["plugin"], j["report"], j["parameters"], j["episodes"],
                   j["wall_seconds"])


@dataclass
class CalibrateStageSummary:
    controllers: list[str]
    results: dict[str, list[CalibrationSummary]]

    @classmethod
    def from_json(cls, j: dict) -> "CalibrateStageSummary":
        return cls(list(j["controllers"]),
                   {k: [CalibrationSummary.from_json(c) for c in v]
                    for k, v in j["results"].items()})


@dataclass
class TuneCasesSummary:
    names: list[str]
    episodes_per_candidate: int
    aggregate: str
    failed_case: Optional[float]  # None: a failed case fails the candidate
    alpha: Optional[float] = None

    @classmethod
    def from_json(cls, j: dict) -> "TuneCasesSummary":
        failed = j["failed_case"]
        return cls(list(j["names"]), j["episodes_per_candidate"], j["aggregate"],
                   failed if isinstance(failed, (int, float)) else None, j.get("alpha"))


@dataclass
class TunedGroupSummary:
    """One joint group of a tune stage: its trials and, when one was feasible, the best."""
    joint: str
    trials: int
    failures: int
    seeded_from: dict[str, Any]
    history: list[Optional[float]]
    best_cost: Optional[float]
    best_trial: Optional[int] = None
    best_parameters: dict[str, float] = field(default_factory=dict)
    parameters: Any = None
    coupled_joints: Optional[list[str]] = None
    note: Optional[str] = None

    @classmethod
    def from_json(cls, j: dict) -> "TunedGroupSummary":
        return cls(j["joint"], j["trials"], j["failures"], j["seeded_from"], list(j["history"]),
                   j["best_cost"], j.get("best_trial"), dict(j.get("best_parameters", {})),
                   j.get("parameters"), j.get("coupled_joints"), j.get("note"))


@dataclass
class TuneStageSummary:
    from_set: str  # the key "from"
    as_set: str  # the key "as"
    candidate: str
    optimizer: str
    evaluations: int
    joints: list[TunedGroupSummary]
    wall_seconds: float
    cases: Optional[TuneCasesSummary] = None

    @classmethod
    def from_json(cls, j: dict) -> "TuneStageSummary":
        return cls(j["from"], j["as"], j["candidate"], j["optimizer"], j["evaluations"],
                   [TunedGroupSummary.from_json(g) for g in j["joints"]], j["wall_seconds"],
                   TuneCasesSummary.from_json(j["cases"]) if "cases" in j else None)


_ROW_KEYS = {"controller_set", "episodes", "failures", "cost_mean", "cost_median", "cost_worst",
             "cost_change_vs_baseline", "wins", "losses", "ties"}


@dataclass
class CaseTableRow:
    controller_set: str
    episodes: int
    failures: int
    cost_mean: Optional[float]
    cost_median: Optional[float]
    cost_worst: Optional[float]
    metric_means: dict[str, float]
    cost_change_vs_baseline: Optional[float] = None
    wins: Optional[int] = None
    losses: Optional[int] = None
    ties: Optional[int] = None

    @classmethod
    def from_json(cls, j: dict) -> "CaseTableRow":
        return cls(j["controller_set"], j["episodes"], j["failures"], j["cost_mean"],
                   j["cost_median"], j["cost_worst"], _other_numbers(j, _ROW_KEYS),
                   j.get("cost_change_vs_baseline"), j.get("wins"), j.get("losses"), j.get("ties"))


@dataclass
class CompareCasesSummary:
    baseline: str
    names: dict[str, list[str]]
    tables: dict[str, list[CaseTableRow]]
    results: list[CaseEpisodeSummary]

    @classmethod
    def from_json(cls, j: dict) -> "CompareCasesSummary":
        return cls(j["baseline"], {k: list(v) for k, v in j["names"].items()},
                   {k: [CaseTableRow.from_json(r) for r in v] for k, v in j["tables"].items()},
                   [CaseEpisodeSummary.from_json(r) for r in j["results"]])


@dataclass
class CompareStageSummary:
    controllers: list[str]
    results: dict[str, EpisodeSummary]
    wall_seconds: float
    cases: Optional[CompareCasesSummary] = None

    @classmethod
    def from_json(cls, j: dict) -> "CompareStageSummary":
        return cls(list(j["controllers"]),
                   {k: EpisodeSummary.from_json(v) for k, v in j["results"].items()},
                   j["wall_seconds"],
                   CompareCasesSummary.from_json(j["cases"]) if "cases" in j else None)


StageBody = Union[CalibrateStageSummary, TuneStageSummary, CompareStageSummary, None]


@dataclass
class StageResult:
    """One stage of a run: ``body`` is what it found, None with ``error`` when it failed."""
    index: int
    stage: str
    body: StageBody
    error: Optional[str] = None

    @classmethod
    def from_json(cls, j: dict) -> "StageResult":
        if j.get("failed", False):
            return cls(j["index"], j["stage"], None, j["error"])
        kind = j["stage"]
        if kind == "calibrate":
            body: StageBody = CalibrateStageSummary.from_json(j)
        elif kind == "compare":
            body = CompareStageSummary.from_json(j)
        else:
            body = TuneStageSummary.from_json(j)
        return cls(j["index"], kind, body)


@dataclass
class RunSummary:
    """A run's summary.json (``simtune run``)."""
    name: str
    description: str
    spec_file: str
    spec_hash: str
    seed: int
    simtune_version: str
    abi_version: int
    plant: PlantSummary
    objective: ComponentSummary
    stages: list[StageResult]
    compare: dict[str, EpisodeSummary]
    sets: dict[str, list[SetMemberSummary]]
    trials: int
    wall_seconds: float
    failed: Optional[bool] = None
    calibration_episodes: Optional[int] = None
    summary_version: int = 1
    raw: dict = field(default_factory=dict, repr=False, compare=False)

    @classmethod
    def from_json(cls, j: dict) -> "RunSummary":
        return cls(j["name"], j["description"], j["spec_file"], j["spec_hash"], j["seed"],
                   j["simtune_version"], j["abi_version"], PlantSummary.from_json(j["plant"]),
                   ComponentSummary.from_json(j["objective"]),
                   [StageResult.from_json(s) for s in j["stages"]],
                   {k: EpisodeSummary.from_json(v) for k, v in j["compare"].items()},
                   _sets(j["sets"]), j["trials"], j["wall_seconds"], j.get("failed"),
                   j.get("calibration_episodes"), j["summary_version"], j)

    def tune_stages(self) -> list[TuneStageSummary]:
        """The bodies of the tune, tune_sequential and tune_coupled stages, in order."""
        return [s.body for s in self.stages if isinstance(s.body, TuneStageSummary)]


_BENCH_ROW_KEYS = {"controller_set", "origin", "trials", "failures", "cost_mean", "cost_median",
                   "cost_worst", "cost_change_vs_baseline"}


@dataclass
class BenchTableRow:
    controller_set: str
    origin: str
    trials: int
    failures: int
    cost_mean: Optional[float]
    cost_median: Optional[float]
    cost_worst: Optional[float]
    metrics: dict[str, float]
    cost_change_vs_baseline: Optional[float] = None

    @classmethod
    def from_json(cls, j: dict) -> "BenchTableRow":
        return cls(j["controller_set"], j["origin"], j["trials"], j["failures"], j["cost_mean"],
                   j["cost_median"], j["cost_worst"], _other_numbers(j, _BENCH_ROW_KEYS),
                   j.get("cost_change_vs_baseline"))


@dataclass
class BenchCaseSummary:
    name: str
    overrides: dict[str, str]

    @classmethod
    def from_json(cls, j: dict) -> "BenchCaseSummary":
        return cls(j["name"], dict(j["overrides"]))


@dataclass
class BenchPlantSummary:
    plugin: str
    channels: list[ChannelSummary]

    @classmethod
    def from_json(cls, j: dict) -> "BenchPlantSummary":
        return cls(j["plugin"], [ChannelSummary.from_json(c) for c in j["channels"]])


@dataclass
class BenchSummary:
    """A bench's summary.json (``simtune bench``)."""
    name: str
    description: str
    suite_file: str
    spec_hash: str
    seed: int
    seeds: int
    simtune_version: str
    plant: BenchPlantSummary
    objective: ComponentSummary
    baseline: str
    cases: list[BenchCaseSummary]
    table: list[BenchTableRow]
    results: list[CaseEpisodeSummary]
    sets: dict[str, list[SetMemberSummary]]
    trials: int
    jobs: int
    wall_seconds: float
    summary_version: int = 1
    raw: dict = field(default_factory=dict, repr=False, compare=False)

    @classmethod
    def from_json(cls, j: dict) -> "BenchSummary":
        return cls(j["name"], j["description"], j["suite_file"], j["spec_hash"], j["seed"],
                   j["seeds"], j["simtune_version"], BenchPlantSummary.from_json(j["plant"]),
                   ComponentSummary.from_json(j["objective"]), j["baseline"],
                   [BenchCaseSummary.from_json(c) for c in j["cases"]],
                   [BenchTableRow.from_json(r) for r in j["table"]],
                   [CaseEpisodeSummary.from_json(r) for r in j["results"]], _sets(j["sets"]),
                   j["trials"], j["jobs"], j["wall_seconds"], j["summary_version"], j)


def read_summary(j: dict) -> Union[RunSummary, BenchSummary]:
    """A summary.json's content as its type, by its ``kind`` key."""
    kind = j.get("kind")
    if kind == "run":
        return RunSummary.from_json(j)
    if kind == "bench":
        return BenchSummary.from_json(j)
    raise ValueError(f"not a simtune summary (kind {kind!r}; expected 'run' or 'bench')")
