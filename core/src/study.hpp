#pragma once
// Studies: the stages of a spec (calibrate, tune, tune_sequential, compare) run in order, every
// trial journaled, results in DIR/summary.json and DIR/traces/.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "episode.hpp"
#include "journal.hpp"
#include "registry.hpp"
#include "spec.hpp"

namespace simtune {

// One controller of a resolved set: a plugin, validated parameters and the channels it drives.
struct ResolvedController {
  const PluginRecord* record = nullptr;
  Parameters params;
  std::vector<std::size_t> channels;
  nlohmann::json calibration;  // report from calibration, if any
};
struct ResolvedSet {
  std::string name;
  std::vector<ResolvedController> members;
};

// Everything one trial needs; built per trial so trials share no mutable state.
struct TrialResult {
  Outcome outcome;
  std::map<std::string, double> metrics;
  EpisodeResult episode;
};

class TrialExecutor;
class TrialFactory;
// Makes the executor for a run from its trial factories and the --jobs value (default: threads).
using ExecutorFactory = std::function<std::unique_ptr<TrialExecutor>(
    std::vector<const TrialFactory*> factories, std::size_t jobs)>;

struct RunOptions {
  std::filesystem::path out_dir;
  bool resume = false;
  std::size_t jobs = 0;  // 0: all cores
  bool progress = true;  // progress line on stderr
  bool write_traces = true;
  ExecutorFactory make_executor;  // empty: local threads
};

// Builds plants, controller sets and objectives from a validated spec, and evaluates trials.
class SIMTUNE_API TrialFactory {
 public:
  TrialFactory(const Spec& spec, const Registry& registry);
  [[nodiscard]] Instance<Plant> make_plant() const;
  [[nodiscard]] const PlantInfo& plant_info() const { return info_; }
  [[nodiscard]] ControllerSet make_controllers(const ResolvedSet& set) const;
  // Resolves a spec's controller set: joint names to channels (throws InputError).
  [[nodiscard]] ResolvedSet resolve(const ControllerSetSpec& set) const;
  // Runs one episode and scores it; never throws for trial-level faults.
  // `objective_joints` (if not empty) restricts an objective with a `joints` parameter.
  [[nodiscard]] TrialResult evaluate(const ResolvedSet& set, std::uint64_t seed, Trace* keep_trace,
                                     const std::vector<std::string>& objective_joints = {}) const;
  [[nodiscard]] const Spec& spec() const { return spec_; }
  [[nodiscard]] const Registry& registry() const { return registry_; }
  [[nodiscard]] EpisodeOptions episode_options() const;
  [[nodiscard]] std::size_t channel_index(const std::string& joint) const;

 private:
  const Spec& spec_;
  const Registry& registry_;
  PlantInfo info_;
};

SIMTUNE_API nlohmann::json describe_set(const ResolvedSet& set, const PlantInfo& info);
// Reads a set written by describe_set (summary.json "sets") back, against the registry.
SIMTUNE_API ResolvedSet set_from_json(const std::string& name, const nlohmann::json& members,
                                      const Registry& registry, const PlantInfo& info,
                                      const std::string& origin);
SIMTUNE_API void write_trace_csv(const Trace& trace, const std::filesystem::path& file);

class SIMTUNE_API Study {
 public:
  Study(const Spec& spec, const Registry& registry, RunOptions options);
  ~Study();
  // Runs every stage; returns the summary (also written to DIR/summary.json). Throws InputError
  // for bad input discovered late (e.g. an unknown joint) and RuntimeFailure for failures that
  // stop the study (e.g. calibration found no oscillation).
  nlohmann::json run();
  // True when something failed (a compare set failed, a tuning stage found no feasible point).
  [[nodiscard]] bool had_failures() const { return had_failures_; }

 private:
  nlohmann::json run_calibrate(std::size_t index, const StageSpec& stage);
  nlohmann::json run_tune(std::size_t index, const StageSpec& stage);
  nlohmann::json run_compare(std::size_t index, const StageSpec& stage);
  void progress(const std::string& line, bool final_line = false) const;
  void write_summary(const nlohmann::json& summary) const;

  const Spec& spec_;
  const Registry& registry_;
  RunOptions options_;
  TrialFactory factory_;
  std::unique_ptr<Journal> journal_;
  std::unique_ptr<TrialExecutor> executor_;
  std::map<std::string, ResolvedSet> sets_;
  std::vector<std::string> set_order_;
  bool had_failures_ = false;
  std::int64_t trial_count_ = 0;
  nlohmann::json compare_ = nlohmann::json::object();
};

}  // namespace simtune
