#pragma once
// The stages of a study, one file each (calibrate_stage.cpp, tune_stage.cpp, compare_stage.cpp),
// and what they share. Internal to study/: Study (study.cpp) runs them in the spec's order.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "errors/number_text.hpp"
#include "exec/executor.hpp"
#include "plugin/registry.hpp"
#include "spec/spec.hpp"
#include "store/journal.hpp"
#include "store/summary.hpp"
#include "trial/trial.hpp"
#include "trial/trial_factories.hpp"

namespace simtune {

struct RunOptions;

// A resumed run whose journal does not match what the run now does (the optimiser proposes
// another point than the one recorded): refused like a changed input, and, like one, before the
// run writes anything (its summary.json stays the one the run wrote).
class ResumeRefused : public RuntimeFailure {
 public:
  using RuntimeFailure::RuntimeFailure;
};

// What stages change as a run goes on: the controller sets known so far (in the order they were
// named or made), whether something failed, and the compare results.
struct StudyState {
  std::map<std::string, ResolvedSet> sets;
  std::vector<std::string> set_order;
  bool had_failures = false;
  std::int64_t calibration_episodes = 0;  // episodes run by calibrations (not journal trials)
  std::map<std::string, EpisodeSummary> compare;  // the latest compare result of each set

  // Adds a set or replaces the one of that name (keeping its place).
  void put(ResolvedSet set);
};

// What a stage reads: the run's spec, plugins, trial factory, journal and executor, and which
// stage of the spec it is.
struct StageContext {
  const ValidatedSpec& spec;
  const Registry& registry;
  const TrialFactory& factory;  // the spec's own plant: factories.front()
  const TrialFactories& factories;
  Journal& journal;
  TrialExecutor& executor;
  const RunOptions& options;
  std::size_t index;
  const StageSpec& stage;

  // "[2/3 tune]", or "[2/3 tune elbow]" with a detail: where a progress line comes from.
  [[nodiscard]] std::string tag(const std::string& detail = "") const;
  // A progress line on stderr (rewritten in place on a terminal), if the run shows progress.
  void progress(const std::string& line, bool final_line) const;
};

CalibrateStageSummary run_calibrate_stage(const StageContext& context, StudyState& state);
TuneStageSummary run_tune_stage(const StageContext& context, StudyState& state);
CompareStageSummary run_compare_stage(const StageContext& context, StudyState& state);

// One episode of a stage's cases: case `case_index` (its trial factory) on seed `seed_index`;
// `label` names it in the journal ("case", or "case#k" when a case has several seeds).
struct CaseEpisode {
  std::size_t case_index;
  std::size_t factory;
  std::int64_t seed_index;
  std::string label;
};
// `first_factory`: the factory of the stage's first case (TrialFactories::first_case).
std::vector<CaseEpisode> case_episodes(const StageSpec& stage, std::size_t first_factory);

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0);

}  // namespace simtune
