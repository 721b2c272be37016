#pragma once
// The episode loop: runs a plant with a controller set at the plant's control rate and records a
// Trace. Divergence, saturation, plugin faults and timeouts end the episode as a failed outcome
// with a reason; they never crash. After setup the loop allocates nothing and does no I/O.
#include <chrono>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "plugin/instance.hpp"
#include "simtune/controller.hpp"
#include "simtune/optimizer.hpp"
#include "simtune/plant.hpp"
#include "simtune/trace.hpp"

namespace simtune {

// Controllers assigned to groups of channels. Entries run in order; an entry may take over
// channels of an earlier entry (`overrides`), which is how a tuning stage puts a candidate on one
// joint of a baseline set without rebuilding the rest.
class SIMTUNE_API ControllerSet {
 public:
  struct Member {
    std::string name;  // plugin name, for messages
    Instance<Controller> controller;
    std::vector<std::size_t> channels;
  };

  void add(std::string name, Instance<Controller> controller, std::vector<std::size_t> channels);
  // Binds every member; checks that every channel has exactly one final owner. Throws
  // RuntimeFailure naming the unassigned channels.
  void bind(const PlantInfo& info);
  void reset();
  void update(const Observation& obs, std::span<double> effort);
  [[nodiscard]] const std::vector<std::string>& telemetry_names() const { return telemetry_names_; }
  void telemetry(std::span<double> out) const;
  [[nodiscard]] std::vector<Member>& members() { return members_; }
  [[nodiscard]] const std::vector<Member>& members() const { return members_; }
  // Which member finally drives channel c.
  [[nodiscard]] std::size_t owner(std::size_t channel) const { return owner_[channel]; }

 private:
  std::vector<Member> members_;
  std::vector<std::size_t> owner_;
  std::vector<std::string> telemetry_names_;
  std::vector<std::size_t> telemetry_offset_;
  std::vector<std::size_t> telemetry_count_;
  std::vector<double> scratch_;  // efforts of one member before the owner filter
};

// What a spec's or a suite's `episode:` block sets (docs/spec.md), with its defaults: the one
// place they are declared.
struct EpisodeSettings {
  std::int64_t record_every = 1;       // record one sample per this many control ticks
  double max_saturation_time = 1e300;  // [s] continuous saturation before the trial fails
  // [rad] The loop's own divergence guard, for every plant: an observed position this far beyond
  // its channel's limits ends the episode as diverged. A plant may guard its own model more
  // tightly on its true state (the Simbody plant's divergence.joint_margin, 0.5 rad), which then
  // fires first; this one stops a runaway plant that has no guard (docs/architecture.md).
  double divergence_margin = std::numbers::pi;
  double trial_timeout = 0;  // [s] wall time per trial; 0 = none
};

// One episode's settings: the spec's, and what the caller decides (its length, recording).
struct EpisodeOptions : EpisodeSettings {
  double duration = 0;  // [s]; 0 = the plant's scenario duration
  bool record = true;
};

struct EpisodeResult {
  bool ok = true;
  FailureReason reason = FailureReason::kNone;
  std::string message;
  double end_time = 0;  // simulated time reached [s]
  std::int64_t ticks = 0;
  double wall_seconds = 0;
  nlohmann::json plant_stats = nlohmann::json::object();
};

// Prepares `trace` (column layout and capacity) for an episode of `plant` with `controllers`.
SIMTUNE_API void prepare_trace(Trace& trace, const PlantInfo& info, const ControllerSet& set,
                               const EpisodeOptions& options);

SIMTUNE_API EpisodeResult run_episode(Plant& plant, ControllerSet& controllers,
                                      const EpisodeOptions& options, std::uint64_t seed,
                                      Trace* trace);

}  // namespace simtune
