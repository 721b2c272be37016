// The table of the core's stage kinds: each row says how its kind is read, validated, checked,
// run, written to and read from summary.json, and printed (spec/stage_kind.hpp). A new kind is
// one more row and its functions; register_stage_kind adds one from outside the core.
#include <algorithm>
#include <deque>
#include <ostream>
#include <stdexcept>

#include "spec/stage_kind.hpp"
#include "spec/stage_readers.hpp"
#include "store/summary.hpp"
#include "study/stages.hpp"
#include "study/study.hpp"
#include "text/tables.hpp"

namespace simtune {

namespace {

using cli::format_number;
using cli::Table;

// The calibration tables the controllers' reports hold (a report's `table` member).
void print_calibration(std::ostream& out, const StageResult& result) {
  const auto& cal = std::any_cast<const CalibrateStageSummary&>(result.body);
  for (const auto& [set, members] : cal.results)
    for (const CalibrationSummary& m : members) {
      const auto& rep = m.report;
      if (!rep.is_object() || !rep.contains("table")) continue;
      const Table t = cli::report_table(rep["table"]);
      if (t.header.empty()) continue;
      out << "\nCalibration of " << set << " (" << m.plugin << "):\n" << t.str();
    }
}

// A tune stage's best point per joint group; `how` says what its evaluations were.
void print_tuning(std::ostream& out, const StageResult& result, const char* how) {
  const auto& tune = std::any_cast<const TuneStageSummary&>(result.body);
  Table t;
  t.header = {"joint", "best J", "trial", "failures", "best parameters"};
  t.right_align = {false, true, true, true, false};
  for (const TunedGroupSummary& j : tune.joints) {
    std::string params;
    for (const auto& [k, v] : j.best_parameters)
      params += (params.empty() ? "" : ", ") + k + "=" + format_number(v, 4);
    t.rows.push_back({j.joint, j.best_cost ? format_number(*j.best_cost) : "-",
                      j.best_trial ? std::to_string(*j.best_trial + 1) : "-",
                      std::to_string(j.failures), params});
  }
  out << "\nTuning (" << tune.candidate << " with " << tune.optimizer << ", " << tune.evaluations
      << how << ", set " << tune.as << "):\n"
      << t.str();
}
void print_tuning_per_joint(std::ostream& out, const StageResult& result) {
  print_tuning(out, result, " evaluations per joint");
}
void print_tuning_coupled(std::ostream& out, const StageResult& result) {
  print_tuning(out, result, " evaluations of one search over the joints");
}

// Every joint a tune stage names is one of the plant's, and its optimiser can search the
// stage's space within its budget.
void check_tune_stage(const StageCheck& c, std::vector<Diagnostic>& problems) {
  const StageSpec& st = c.spec->study[c.index];
  const PlantInfo& info = c.factory.plant_info();
  for (const auto& j : st.as<TuneStageSpec>().joints)
    if (c.factory.channel_index(j) == info.channels.size()) {
      std::string known;
      for (const auto& ch : info.channels) known += (known.empty() ? "" : ", ") + ch.name;
      problems.push_back({st.mark, st.key_path + ".joints",
                          "unknown joint '" + j + "'; the plant's joints are: " + known});
    }
  check_optimizer_fits(c.registry, c.spec, c.index, problems);
}

// A tune stage's candidate and optimiser.
std::vector<const ComponentSpec*> tune_components(const StageSpec& st) {
  const TuneStageSpec& tune = st.as<TuneStageSpec>();
  return {&tune.candidate, &tune.optimizer};
}

std::any run_calibrate(const StageContext& c, StudyState& s) { return run_calibrate_stage(c, s); }
std::any run_tune(const StageContext& c, StudyState& s) { return run_tune_stage(c, s); }
std::any run_compare(const StageContext& c, StudyState& s) { return run_compare_stage(c, s); }

// name, tunes, needs_objective, read, validate, check, components, run, summary to JSON and
// back, print
const StageKind kCoreStageKinds[] = {
    {"calibrate", false, false, read_calibrate_stage, nullptr, nullptr, nullptr, run_calibrate,
     summary_json<CalibrateStageSummary>, summary_of_json<CalibrateStageSummary>,
     print_calibration},
    {"tune", true, true, read_tune_stage, validate_tune_stage, check_tune_stage, tune_components,
     run_tune, summary_json<TuneStageSummary>, summary_of_json<TuneStageSummary>,
     print_tuning_per_joint},
    {"tune_sequential", true, true, read_tune_sequential_stage, validate_tune_stage,
     check_tune_stage, tune_components, run_tune, summary_json<TuneStageSummary>,
     summary_of_json<TuneStageSummary>, print_tuning_per_joint},
    {"tune_coupled", true, true, read_tune_coupled_stage, validate_tune_stage, check_tune_stage,
     tune_components, run_tune, summary_json<TuneStageSummary>, summary_of_json<TuneStageSummary>,
     print_tuning_coupled},
    {"compare", false, true, read_compare_stage, nullptr, nullptr, nullptr, run_compare,
     summary_json<CompareStageSummary>, summary_of_json<CompareStageSummary>, nullptr},
};

// Kinds added by register_stage_kind; a deque, so that the StageSpecs pointing at a row stay
// valid as more are added.
std::deque<StageKind>& registered_kinds() {
  static std::deque<StageKind> kinds;
  return kinds;
}

}  // namespace

const StageKind* find_stage_kind(std::string_view name) {
  for (const StageKind& k : kCoreStageKinds)
    if (name == k.name) return &k;
  for (const StageKind& k : registered_kinds())
    if (name == k.name) return &k;
  return nullptr;
}

std::vector<std::string> stage_kind_names() {
  std::vector<std::string> names;
  for (const StageKind& k : kCoreStageKinds) names.emplace_back(k.name);
  for (const StageKind& k : registered_kinds()) names.emplace_back(k.name);
  return names;
}

void register_stage_kind(const StageKind& kind) {
  if (!kind.name || !kind.read || !kind.run || !kind.summary_to_json || !kind.summary_from_json)
    throw std::logic_error(
        "a stage kind needs a name, read, run, summary_to_json and summary_from_json");
  if (find_stage_kind(kind.name))
    throw std::logic_error(std::string("stage kind '") + kind.name + "' is already registered");
  registered_kinds().push_back(kind);
}

}  // namespace simtune
