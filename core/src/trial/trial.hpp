#pragma once
// A trial: a fresh plant, fresh controllers, one episode and a fresh objective. The factory builds
// them from a validated spec; trials share no mutable state, so executors may run them anywhere.
#include <cstddef>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "episode/episode.hpp"
#include "plugin/registry.hpp"
#include "spec/spec.hpp"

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

// What one trial produced.
struct TrialResult {
  Outcome outcome;
  std::map<std::string, double> metrics;
  EpisodeResult episode;
  // The episode's trace, when the task asked for it (TrialTask::keep_trace).
  std::optional<Trace> trace;
  // Of a calibration experiment (TrialTask::experiment): what Calibratable::run_experiment
  // returned, and how many episodes (plant resets) it ran, also when it failed.
  nlohmann::json experiment_result;
  std::int64_t experiment_episodes = 0;
  // A trial that ended before or outside its episode (a crashed child, a lost rank, a throw).
  static TrialResult failed(FailureReason why, std::string message) {
    TrialResult r;
    r.outcome = Outcome::failure(why, message);
    r.episode.ok = false;
    r.episode.reason = why;
    r.episode.message = std::move(message);
    return r;
  }
};

// One trial handed to an executor.
struct TrialTask {
  std::size_t factory = 0;  // index into the executor's factories (a bench case; 0 in studies)
  ResolvedSet set;
  std::uint64_t seed = 0;
  // When not empty, the objective scores only these joints (a tune stage's tuned joints);
  // applies to objectives whose schema has a `joints` parameter.
  std::vector<std::string> objective_joints;
  // The result keeps the episode's trace (compare stages, bench traces).
  bool keep_trace = false;
  // When set, the task is not an episode but experiment `*experiment` of the calibration of
  // set.members[0] (its only member), with `seed` as the Experiment's seed: a calibrate stage
  // hands a controller's independent experiments to the executor like trials.
  std::optional<std::size_t> experiment;
  TrialResult result;  // filled by the executor
};

// Builds plants, controller sets and objectives from a validated spec, and evaluates trials.
// Keeps a reference to the spec: it must outlive the factory.
class SIMTUNE_API TrialFactory {
 public:
  TrialFactory(const ValidatedSpec& spec, const Registry& registry);
  [[nodiscard]] Instance<Plant> make_plant() const;
  [[nodiscard]] const PlantInfo& plant_info() const { return info_; }
  [[nodiscard]] ControllerSet make_controllers(const ResolvedSet& set) const;
  // Resolves a spec's controller set: joint names to channels (throws InputError).
  [[nodiscard]] ResolvedSet resolve(const ControllerSetSpec& set) const;
  // Runs one episode and scores it; never throws for trial-level faults.
  // `objective_joints` (if not empty) restricts an objective with a `joints` parameter.
  [[nodiscard]] TrialResult evaluate(const ResolvedSet& set, std::uint64_t seed, Trace* keep_trace,
                                     const std::vector<std::string>& objective_joints = {}) const;
  // Experiment `index` of `member`'s calibration on fresh plants of this factory, with
  // `experiment_seed` as the Experiment's seed; never throws (a failure is a failed outcome with
  // the message, and the episodes run so far are counted).
  [[nodiscard]] TrialResult run_calibration_experiment(const ResolvedController& member,
                                                       std::size_t index,
                                                       std::uint64_t experiment_seed) const;
  [[nodiscard]] const Spec& spec() const { return spec_; }
  [[nodiscard]] const Registry& registry() const { return registry_; }
  [[nodiscard]] EpisodeOptions episode_options() const;
  [[nodiscard]] std::size_t channel_index(const std::string& joint) const;
  // Samples a full episode records (at ticks 0, record_every, 2 record_every, ...).
  [[nodiscard]] std::size_t recorded_samples() const;

 private:
  // Throws InputError at the plant's key if an episode records fewer samples than the objective
  // needs (Objective::samples_needed).
  void check_episode_records_enough() const;

  const Spec& spec_;
  const Registry& registry_;
  PlantInfo info_;
};

// Evaluates one task: factories[task.factory] runs the task's set on its seed, the objective on
// the task's objective joints. Every executor evaluates trials through this function only, so
// where a trial runs (a thread, an isolated child, an MPI rank) cannot change its result. Never
// throws: a bad factory index or an exception out of the factory is a failed trial.
SIMTUNE_API TrialResult evaluate_task(std::span<const TrialFactory* const> factories,
                                      const TrialTask& task) noexcept;

}  // namespace simtune
