#pragma once
// What `simtune run` and `simtune bench` write to DIR/summary.json, as types: the one place that
// knows the file's keys. Writers fill these objects and write them with write_summary; readers
// (the CLI's tables, the bench loader) read them back with from_json. The layout is
// docs/schemas/run_summary.schema.json and bench_summary.schema.json, at summary_version
// kSummaryVersion. Values that belong to a plugin (parameters, a calibration report, metrics,
// the gains a candidate was seeded with) stay JSON: their keys are the plugin's.
//
// Each type has one to_json and one from_json (found by nlohmann::json through ADL, so that
// vectors and maps of them convert too); from_json throws nlohmann::json::exception on a missing
// key or a wrong type.
#include <any>
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "simtune/export.hpp"
#include "store/journal.hpp"

namespace simtune {

// The version of summary.json's layout: raised when a key is removed, renamed or changes type.
inline constexpr int kSummaryVersion = 1;

// One episode's outcome: cost none when it failed (reason and message say why).
struct EpisodeSummary {
  bool ok = false;
  std::optional<double> cost;
  std::string reason;
  std::string message;
  nlohmann::json metrics = nlohmann::json::object();

  static EpisodeSummary of(const TrialRecord& record);
};

// One episode of one set on one case (a compare stage's cases, a bench's results).
struct CaseEpisodeSummary {
  std::string case_name;
  std::optional<std::string> role;  // compare stages: train, held_out or cases; bench: none
  std::int64_t seed_index = 0;
  std::string controller_set;
  bool ok = false;
  std::optional<double> cost;
  std::string reason;
  std::string message;

  // From a case episode's record (record.case_name, controller_set, outcome).
  static CaseEpisodeSummary of(const TrialRecord& record, std::int64_t seed_index,
                               std::optional<std::string> role);
};

// One controller of a set, as `simtune bench --controllers DIR` reads it back.
struct SetMemberSummary {
  std::string plugin;
  std::vector<std::string> joints;
  nlohmann::json parameters = nlohmann::json::object();
  nlohmann::json calibration;  // null: not calibrated
};
using SetSummary = std::vector<SetMemberSummary>;
using SetsSummary = std::map<std::string, SetSummary>;

// The "sets" of a run or bench summary; throws nlohmann::json::exception when there are none or
// one is malformed.
SIMTUNE_API SetsSummary sets_of_summary(const nlohmann::json& summary);

struct ComponentSummary {
  std::string plugin;
  nlohmann::json parameters = nlohmann::json::object();
};

struct ChannelSummary {
  std::string name;
  double effort_limit = 0;
  double position_min = 0;
  double position_max = 0;
};

struct EventSummary {
  double time = 0;
  std::string label;
};

struct PlantSummary {
  std::string plugin;
  nlohmann::json parameters = nlohmann::json::object();
  std::vector<ChannelSummary> channels;
  double control_period = 0;
  double duration = 0;
  std::vector<EventSummary> events;
};

// A calibrate stage: per set, each calibrated member's report and parameters.
struct CalibrationSummary {
  std::size_t member = 0;
  std::string plugin;
  nlohmann::json report;
  nlohmann::json parameters = nlohmann::json::object();
  std::int64_t episodes = 0;
  double wall_seconds = 0;
};
struct CalibrateStageSummary {
  std::vector<std::string> controllers;
  std::map<std::string, std::vector<CalibrationSummary>> results;
};

// A multi-case tune stage's training cases.
struct TuneCasesSummary {
  std::vector<std::string> names;
  std::size_t episodes_per_candidate = 0;
  std::string aggregate;
  std::optional<double> alpha;        // cvar only
  std::optional<double> failed_case;  // the cost a failed case counts with; none: it fails
};

// One joint group of a tune stage: its trials and, when one was feasible, the best.
struct TunedGroupSummary {
  std::string joint;  // the group's joints joined by '+'
  std::int64_t trials = 0;
  std::int64_t failures = 0;
  nlohmann::json seeded_from = nlohmann::json::object();
  std::vector<std::optional<double>> history;  // cost per trial, none when it failed
  std::optional<double> best_cost;
  std::optional<std::int64_t> best_trial;
  std::map<std::string, double> best_parameters;  // the searched values ("<joint>.<name>" coupled)
  // Every parameter of the best candidate; of a tune_coupled stage, one object per joint.
  nlohmann::json parameters;
  std::optional<std::vector<std::string>> coupled_joints;  // tune_coupled: a candidate per joint
  std::optional<std::string> note;
};
struct TuneStageSummary {
  std::string from;
  std::string as;
  std::string candidate;
  std::string optimizer;
  std::int64_t evaluations = 0;
  std::optional<TuneCasesSummary> cases;
  std::vector<TunedGroupSummary> joints;
  double wall_seconds = 0;
};

// One row of a table of sets over cases (study/case_table.hpp says what each column is).
struct CaseTableRow {
  std::string controller_set;
  std::int64_t episodes = 0;
  std::int64_t failures = 0;
  std::optional<double> cost_mean, cost_median, cost_worst;
  std::map<std::string, double> metric_means;  // "<family>_mean" columns
  std::optional<double> cost_change_vs_baseline;
  std::optional<std::int64_t> wins, losses, ties;  // every set but the baseline
};

// A compare stage on cases: a table per role against the baseline (the stage's first set).
struct CompareCasesSummary {
  std::string baseline;
  std::map<std::string, std::vector<std::string>> names;  // role -> case names
  std::map<std::string, std::vector<CaseTableRow>> tables;
  std::vector<CaseEpisodeSummary> results;
};
struct CompareStageSummary {
  std::vector<std::string> controllers;
  std::map<std::string, EpisodeSummary> results;  // on the run's own episode
  std::optional<CompareCasesSummary> cases;
  double wall_seconds = 0;
};

// One stage of a run: its index and kind, and what it found, or the error that stopped the run.
struct StageResult {
  std::size_t index = 0;
  std::string stage;  // the spec's stage kind
  // What it found, of its kind's summary type (CalibrateStageSummary, TuneStageSummary,
  // CompareStageSummary, a registered kind's own); empty: the stage failed.
  std::any body;
  std::optional<std::string> error;  // set when it failed
};

struct RunSummary {
  std::string name;
  std::string description;
  std::string spec_file;
  std::string spec_hash;
  std::uint64_t seed = 0;
  std::string simtune_version;
  int abi_version = 0;
  PlantSummary plant;
  ComponentSummary objective;
  std::vector<StageResult> stages;
  std::map<std::string, EpisodeSummary> compare;  // the last compare result of each set
  SetsSummary sets;
  std::int64_t trials = 0;
  double wall_seconds = 0;
  std::optional<bool> failed;                        // written when the run ends
  std::optional<std::int64_t> calibration_episodes;  // written when the run ends
};

// One row of a bench table: a set over every case and seed.
struct BenchTableRow {
  std::string controller_set;
  std::string origin;
  std::int64_t trials = 0;
  std::int64_t failures = 0;
  std::optional<double> cost_mean, cost_median, cost_worst;
  std::optional<double> cost_change_vs_baseline;
  std::map<std::string, double> metrics;  // "<metric>_mean", "<metric>_max"
};

struct BenchCaseSummary {
  std::string name;
  std::map<std::string, std::string> overrides;  // key -> the value as YAML flow text
};

struct BenchPlantSummary {
  std::string plugin;
  std::vector<ChannelSummary> channels;  // name and effort_limit only
};

struct BenchSummary {
  std::string name;
  std::string description;
  std::string suite_file;
  std::string spec_hash;
  std::uint64_t seed = 0;
  std::int64_t seeds = 1;
  std::string simtune_version;
  BenchPlantSummary plant;
  ComponentSummary objective;
  std::string baseline;
  std::vector<BenchCaseSummary> cases;
  std::vector<BenchTableRow> table;
  std::vector<CaseEpisodeSummary> results;
  SetsSummary sets;
  std::int64_t trials = 0;
  std::size_t jobs = 1;
  double wall_seconds = 0;
};

#define SIMTUNE_SUMMARY_JSON(T)                                \
  SIMTUNE_API void to_json(nlohmann::json& j, const T& value); \
  SIMTUNE_API void from_json(const nlohmann::json& j, T& value);
SIMTUNE_SUMMARY_JSON(EpisodeSummary)
SIMTUNE_SUMMARY_JSON(CaseEpisodeSummary)
SIMTUNE_SUMMARY_JSON(SetMemberSummary)
SIMTUNE_SUMMARY_JSON(ComponentSummary)
SIMTUNE_SUMMARY_JSON(ChannelSummary)
SIMTUNE_SUMMARY_JSON(EventSummary)
SIMTUNE_SUMMARY_JSON(PlantSummary)
SIMTUNE_SUMMARY_JSON(CalibrationSummary)
SIMTUNE_SUMMARY_JSON(CalibrateStageSummary)
SIMTUNE_SUMMARY_JSON(TuneCasesSummary)
SIMTUNE_SUMMARY_JSON(TunedGroupSummary)
SIMTUNE_SUMMARY_JSON(TuneStageSummary)
SIMTUNE_SUMMARY_JSON(CaseTableRow)
SIMTUNE_SUMMARY_JSON(CompareCasesSummary)
SIMTUNE_SUMMARY_JSON(CompareStageSummary)
SIMTUNE_SUMMARY_JSON(StageResult)
SIMTUNE_SUMMARY_JSON(RunSummary)
SIMTUNE_SUMMARY_JSON(BenchTableRow)
SIMTUNE_SUMMARY_JSON(BenchCaseSummary)
SIMTUNE_SUMMARY_JSON(BenchPlantSummary)
SIMTUNE_SUMMARY_JSON(BenchSummary)
#undef SIMTUNE_SUMMARY_JSON

// Writes DIR/summary.json atomically (through summary.json.tmp and a rename): a reader, or a run
// killed mid-write, sees the previous summary or the new one, never half of one. Throws
// RuntimeFailure naming the file when it cannot be written completely.
SIMTUNE_API void write_summary(const std::filesystem::path& dir, const RunSummary& summary);
SIMTUNE_API void write_summary(const std::filesystem::path& dir, const BenchSummary& summary);

}  // namespace simtune
