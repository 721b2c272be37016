#include "episode/episode.hpp"

#include <cmath>
#include <exception>

#include "simtune/error.hpp"

namespace simtune {

namespace {

// Called from a catch block: describes the exception in flight, naming the plugin and the call
// ("controller 'pid' update threw: ..."), whatever its type, so that a plugin throwing something
// not derived from std::exception is contained too.
std::string in_flight(const char* kind, const std::string& name, const char* call) {
  const std::string who = std::string(kind) + " '" + name + "' " + call;
  try {
    throw;
  } catch (const std::exception& e) {
    return who + " threw: " + e.what();
  } catch (...) {
    return who + " threw an exception not derived from std::exception";
  }
}

// A ParameterError stays one (the trial then fails as invalid_parameters, not as a fault).
[[noreturn]] void rethrow_naming(const char* kind, const std::string& name, const char* call) {
  try {
    throw;
  } catch (const ParameterError& e) {
    throw ParameterError(e.key(), std::string(kind) + " '" + name + "' " + call +
                                      " rejected its parameters: " + e.what());
  } catch (...) {
    throw RuntimeFailure(in_flight(kind, name, call));
  }
}

}  // namespace

void ControllerSet::add(std::string name, Instance<Controller> controller,
                        std::vector<std::size_t> channels) {
  members_.push_back({std::move(name), std::move(controller), std::move(channels)});
}

void ControllerSet::bind(const PlantInfo& info) {
  const std::size_t n = info.channels.size();
  owner_.assign(n, members_.size());
  for (std::size_t m = 0; m < members_.size(); ++m)
    for (std::size_t c : members_[m].channels) {
      if (c >= n)
        throw RuntimeFailure("controller '" + members_[m].name + "' names channel " +
                             std::to_string(c) + " of a plant with " + std::to_string(n) +
                             " channels");
      owner_[c] = m;
    }
  std::string unassigned;
  for (std::size_t c = 0; c < n; ++c)
    if (owner_[c] == members_.size())
      unassigned += (unassigned.empty() ? "" : ", ") + info.channels[c].name;
  if (!unassigned.empty())
    throw RuntimeFailure("no controller drives joint(s) " + unassigned +
                         "; every joint of the plant needs one (use joints: all)");
  telemetry_names_.clear();
  telemetry_offset_.clear();
  telemetry_count_.clear();
  for (auto& m : members_) {
    try {
      m.controller->bind(info, m.channels);
    } catch (...) {
      rethrow_naming("controller", m.name, "bind");
    }
    auto names = m.controller->telemetry_names();
    telemetry_offset_.push_back(telemetry_names_.size());
    telemetry_count_.push_back(names.size());
    for (auto& s : names) telemetry_names_.push_back(std::move(s));
  }
  scratch_.assign(n, 0.0);
}

void ControllerSet::reset() {
  for (auto& m : members_) {
    try {
      m.controller->reset();
    } catch (...) {
      rethrow_naming("controller", m.name, "reset");
    }
  }
}

void ControllerSet::update(const Observation& obs, std::span<double> effort) {
  for (std::size_t m = 0; m < members_.size(); ++m) {
    try {
      members_[m].controller->update(obs, scratch_);
    } catch (...) {
      rethrow_naming("controller", members_[m].name, "update");
    }
    for (std::size_t c : members_[m].channels)
      if (owner_[c] == m) effort[c] = scratch_[c];
  }
}

void ControllerSet::telemetry(std::span<double> out) const {
  for (std::size_t m = 0; m < members_.size(); ++m) {
    try {
      members_[m].controller->telemetry(out.subspan(telemetry_offset_[m], telemetry_count_[m]));
    } catch (...) {
      rethrow_naming("controller", members_[m].name, "telemetry");
    }
  }
}

void prepare_trace(Trace& trace, const PlantInfo& info, const ControllerSet& set,
                   const EpisodeOptions& options) {
  const std::size_t n = info.channels.size();
  const double duration = options.duration > 0 ? options.duration : info.duration;
  const auto ticks = static_cast<std::size_t>(std::llround(duration / info.control_period));
  const std::size_t capacity = ticks / static_cast<std::size_t>(options.record_every) + 2;
  trace = Trace{};
  trace.control_period = info.control_period;
  trace.duration = duration;
  trace.events = info.events;
  for (const auto& c : info.channels) {
    trace.channels.push_back(c.name);
    trace.effort_limit.push_back(c.effort_limit);
  }
  auto shape = [&](std::vector<std::vector<double>>& m, std::size_t rows) {
    m.assign(rows, {});
    for (auto& r : m) r.reserve(capacity);
  };
  trace.time.reserve(capacity);
  shape(trace.q, n);
  shape(trace.qd, n);
  shape(trace.q_ref, n);
  shape(trace.effort, n);
  trace.telemetry_names = set.telemetry_names();
  shape(trace.telemetry, trace.telemetry_names.size());
  // The measured extras, then the ground truth (observe_truth): the trace keeps both.
  trace.extra_names = info.extra_names;
  trace.extra_names.insert(trace.extra_names.end(), info.truth_names.begin(),
                           info.truth_names.end());
  shape(trace.extras, trace.extra_names.size());
}

namespace {

FailureReason reason_of(StepCode code) {
  switch (code) {
    case StepCode::kOk:
      return FailureReason::kNone;
    case StepCode::kNonFinite:
      return FailureReason::kNonFinite;
    case StepCode::kJointLimit:
      return FailureReason::kDiverged;
    case StepCode::kCollision:
      return FailureReason::kCollision;
    case StepCode::kIntegrator:
      return FailureReason::kIntegrator;
    case StepCode::kPlantError:
      return FailureReason::kPlantError;
  }
  return FailureReason::kPlantError;
}

void record_sample(Trace& trace, const Observation& obs, std::span<const double> truth,
                   std::span<const double> effort, std::span<double> telemetry,
                   const ControllerSet& set) {
  trace.time.push_back(obs.time);
  for (std::size_t c = 0; c < obs.q.size(); ++c) {
    trace.q[c].push_back(obs.q[c]);
    trace.qd[c].push_back(obs.qd[c]);
    trace.q_ref[c].push_back(obs.q_ref[c]);
    trace.effort[c].push_back(effort[c]);
  }
  set.telemetry(telemetry);
  for (std::size_t k = 0; k < telemetry.size(); ++k) trace.telemetry[k].push_back(telemetry[k]);
  for (std::size_t k = 0; k < obs.extras.size(); ++k) trace.extras[k].push_back(obs.extras[k]);
  const std::size_t measured = obs.extras.size();
  for (std::size_t k = 0; k < truth.size(); ++k) trace.extras[measured + k].push_back(truth[k]);
}

}  // namespace

EpisodeResult run_episode(Plant& plant, ControllerSet& controllers, const EpisodeOptions& options,
                          std::uint64_t seed, Trace* trace) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  EpisodeResult result;
  auto fail = [&](FailureReason why, std::string message) {
    result.ok = false;
    result.reason = why;
    result.message = std::move(message);
  };

  const PlantInfo& info = plant.info();
  const std::size_t n = info.channels.size();
  const double dt = info.control_period;
  const double duration = options.duration > 0 ? options.duration : info.duration;
  const auto ticks = static_cast<std::int64_t>(std::llround(duration / dt));

  Observation obs;
  obs.resize(info);
  // Ground truth for the trace only; the controllers get `obs`, which holds none.
  std::vector<double> truth(info.truth_names.size(), 0.0);
  std::vector<double> effort(n, 0.0);
  std::vector<double> saturated_since(n, -1.0);
  std::vector<double> telemetry(controllers.telemetry_names().size(), 0.0);

  try {
    plant.reset(seed);
  } catch (...) {
    fail(FailureReason::kPlantError, in_flight("plant", info.name, "reset"));
    return result;
  }
  try {
    controllers.reset();
  } catch (const std::exception& e) {
    fail(FailureReason::kControllerError, e.what());
    return result;
  }

  std::int64_t k = 0;
  // Everything inside this loop works on preallocated buffers: no allocation, no I/O.
  for (; k <= ticks; ++k) {
    try {
      plant.observe(obs);
    } catch (...) {
      fail(FailureReason::kPlantError, in_flight("plant", info.name, "observe"));
      break;
    }
    for (std::size_t c = 0; c < n; ++c) {
      const double q = obs.q[c];
      if (!std::isfinite(q) || !std::isfinite(obs.qd[c])) {
        fail(FailureReason::kNonFinite,
             "joint '" + info.channels[c].name + "' state became non-finite");
        break;
      }
      if (q < info.channels[c].position_min - options.divergence_margin ||
          q > info.channels[c].position_max + options.divergence_margin) {
        fail(FailureReason::kDiverged, "joint '" + info.channels[c].name + "' at " +
                                           std::to_string(q) + " rad, far outside its limits");
        break;
      }
    }
    if (!result.ok) break;

    // Update the controllers; a throwing or NaN-producing controller fails the trial.
    std::size_t culprit = controllers.members().size();
    try {
      controllers.update(obs, effort);
    } catch (const std::exception& e) {
      fail(FailureReason::kControllerError, e.what());
      break;
    }
    for (std::size_t c = 0; c < n; ++c) {
      if (!std::isfinite(effort[c])) {
        culprit = controllers.owner(c);
        break;
      }
      const double lim = info.channels[c].effort_limit;
      if (effort[c] > lim) effort[c] = lim;
      if (effort[c] < -lim) effort[c] = -lim;
      if (std::abs(effort[c]) >= lim * (1.0 - 1e-9)) {
        if (saturated_since[c] < 0) saturated_since[c] = obs.time;
        if (obs.time - saturated_since[c] > options.max_saturation_time) {
          fail(FailureReason::kSaturation, "joint '" + info.channels[c].name +
                                               "' saturated at its effort limit for more than " +
                                               std::to_string(options.max_saturation_time) + " s");
          break;
        }
      } else {
        saturated_since[c] = -1.0;
      }
    }
    if (culprit < controllers.members().size()) {
      fail(FailureReason::kControllerError,
           "controller '" + controllers.members()[culprit].name + "' produced a non-finite effort");
      break;
    }
    if (!result.ok) break;

    if (trace && options.record && k % options.record_every == 0) {
      try {
        plant.observe_truth(truth);
      } catch (...) {
        fail(FailureReason::kPlantError, in_flight("plant", info.name, "observe_truth"));
        break;
      }
      try {
        record_sample(*trace, obs, truth, effort, telemetry, controllers);
      } catch (const std::exception& e) {
        fail(FailureReason::kControllerError, e.what());
        break;
      }
    }
    if (k == ticks) break;  // the last sample is recorded at t = duration

    StepStatus status;
    try {
      status = plant.step(effort);
    } catch (...) {
      fail(FailureReason::kPlantError, in_flight("plant", info.name, "step"));
      break;
    }
    if (!status.ok()) {
      fail(reason_of(status.code), status.detail);
      break;
    }
    // Checked every tick (a clock read costs tens of ns, a plant step microseconds or more), so
    // a trial overruns its budget by at most one tick.
    if (options.trial_timeout > 0) {
      const double wall = std::chrono::duration<double>(Clock::now() - start).count();
      if (wall > options.trial_timeout) {
        fail(FailureReason::kTimeout, "trial exceeded its wall-time budget of " +
                                          std::to_string(options.trial_timeout) + " s");
        break;
      }
    }
  }
  result.ticks = k;
  result.end_time = obs.time;
  result.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  try {
    result.plant_stats = plant.episode_stats();
  } catch (...) {
    result.plant_stats = nlohmann::json::object();  // the statistics are lost, not the trial
  }
  return result;
}

}  // namespace simtune
