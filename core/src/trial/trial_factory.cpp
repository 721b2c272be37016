#include <algorithm>
#include <cmath>
#include <cstdint>

#include "errors/number_text.hpp"
#include "trial/trial.hpp"

namespace simtune {

TrialFactory::TrialFactory(const ValidatedSpec& validated, const Registry& registry)
    : spec_(*validated), registry_(registry) {
  const Spec& spec = spec_;
  try {
    info_ = make_plant()->info();
  } catch (const ParameterError& e) {
    SourceMark mark = spec.plant.mark;
    if (spec.plant.params.has(e.key()) && spec.plant.params.entry(e.key()).mark.line > 0)
      mark = spec.plant.params.entry(e.key()).mark;
    throw InputError({{mark, spec.plant.key_path + "." + e.key(), e.what()}});
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError({{spec.plant.mark, spec.plant.key_path,
                       "plant '" + spec.plant.plugin + "' could not be built: " + e.what()}});
  }
  check_episode_records_enough();
}

// Recorded samples of a full episode: ticks k = 0..K with k % record_every == 0, counting only
// the control periods that end within the duration (the loop rounds the duration to whole ticks,
// so an episode shorter than one period would otherwise count a tick past its end: 0.005 s at
// 0.01 s ran one tick, recorded two samples and scored J = 0).
std::size_t TrialFactory::recorded_samples() const {
  const double ticks = std::floor(info_.duration / info_.control_period * (1 + 1e-9));
  if (!std::isfinite(ticks) || ticks < 0) return 0;
  const auto every =
      static_cast<std::uint64_t>(std::max<std::int64_t>(1, spec_.episode.record_every));
  return static_cast<std::size_t>(static_cast<std::uint64_t>(ticks) / every + 1);
}

void TrialFactory::check_episode_records_enough() const {
  if (!spec_.objective.record) return;
  std::size_t needed = 2;
  try {
    needed = std::max(
        needed,
        registry_.create<Objective>(spec_.objective.plugin_record(), spec_.objective.params)
            ->samples_needed());
  } catch (const std::exception&) {
    // An objective that cannot be built is reported where objectives are checked.
  }
  const std::size_t recorded = recorded_samples();
  if (recorded >= needed) return;
  throw InputError(
      {{spec_.plant.mark, spec_.plant.key_path,
        "an episode of " + short_number(info_.duration) + " s at a control period of " +
            short_number(info_.control_period) + " s (record_every " +
            std::to_string(spec_.episode.record_every) + ") records " + std::to_string(recorded) +
            " sample(s), but objective '" + spec_.objective.plugin + "' needs at least " +
            std::to_string(needed) +
            ": lengthen the episode or raise the control rate (a cost over no interval would be "
            "0 and win)"}});
}

Instance<Plant> TrialFactory::make_plant() const {
  return registry_.create<Plant>(spec_.plant.plugin_record(), spec_.plant.params);
}

std::size_t TrialFactory::channel_index(const std::string& joint) const {
  for (std::size_t i = 0; i < info_.channels.size(); ++i)
    if (info_.channels[i].name == joint) return i;
  return info_.channels.size();
}

EpisodeOptions TrialFactory::episode_options() const {
  EpisodeOptions o;
  static_cast<EpisodeSettings&>(o) = spec_.episode;
  return o;
}

ResolvedSet TrialFactory::resolve(const ControllerSetSpec& set) const {
  std::vector<Diagnostic> problems;
  ResolvedSet out;
  out.name = set.name;
  std::vector<int> owner(info_.channels.size(), -1);
  std::string known;
  for (const auto& c : info_.channels) known += (known.empty() ? "" : ", ") + c.name;
  for (std::size_t i = 0; i < set.entries.size(); ++i) {
    const auto& e = set.entries[i];
    ResolvedController rc;
    rc.record = e.component.record;
    rc.params = e.component.params;
    if (e.all_joints) {
      for (std::size_t c = 0; c < info_.channels.size(); ++c) rc.channels.push_back(c);
    } else {
      for (const auto& j : e.joints) {
        const std::size_t c = channel_index(j);
        if (c == info_.channels.size()) {
          problems.push_back({e.joints_mark, e.component.key_path + ".joints",
                              "unknown joint '" + j + "'; the plant's joints are: " + known});
          continue;
        }
        rc.channels.push_back(c);
      }
    }
    for (std::size_t c : rc.channels) {
      if (owner[c] >= 0)
        problems.push_back({e.joints_mark, e.component.key_path + ".joints",
                            "joint '" + info_.channels[c].name + "' is already driven by " +
                                set.name + "[" + std::to_string(owner[c]) +
                                "]; each joint has one controller"});
      owner[c] = static_cast<int>(i);
    }
    // Build it once so that parameter combinations the plugin rejects are reported here, with
    // the line of the offending key, rather than as failed trials later.
    if (rc.record) {
      try {
        auto probe = registry_.create<Controller>(*rc.record, rc.params);
        probe->bind(info_, rc.channels);
      } catch (const ParameterError& ex) {
        SourceMark mark = e.component.mark;
        if (rc.params.has(ex.key()) && rc.params.entry(ex.key()).mark.line > 0)
          mark = rc.params.entry(ex.key()).mark;
        problems.push_back({mark, e.component.key_path + "." + ex.key(), ex.what()});
      } catch (const std::exception& ex) {
        problems.push_back(
            {e.component.mark, e.component.key_path,
             "controller '" + e.component.plugin + "' could not be built: " + ex.what()});
      }
    }
    out.members.push_back(std::move(rc));
  }
  std::string missing;
  for (std::size_t c = 0; c < owner.size(); ++c)
    if (owner[c] < 0) missing += (missing.empty() ? "" : ", ") + info_.channels[c].name;
  if (!missing.empty())
    problems.push_back({set.mark, "controllers." + set.name,
                        "no controller drives joint(s) " + missing + " (use joints: all)"});
  if (!problems.empty()) throw InputError(std::move(problems));
  return out;
}

ControllerSet TrialFactory::make_controllers(const ResolvedSet& set) const {
  ControllerSet cs;
  for (const auto& m : set.members) {
    Instance<Controller> controller;
    Parameters params;
    if (!spec_.controller_overrides.empty()) {
      // The case's beliefs (checked when the run was validated; a value a member's schema refuses
      // is a failed trial, never a silently unchanged controller).
      std::vector<Diagnostic> problems;
      params = with_controller_overrides(m.params, m.record->schema, spec_.controller_overrides,
                                         problems);
      if (!problems.empty())
        throw ParameterError(problems.front().key_path, problems.front().message);
    }
    const Parameters& used = spec_.controller_overrides.empty() ? m.params : params;
    try {
      controller = registry_.create<Controller>(*m.record, used);
    } catch (const ParameterError&) {
      throw;
    } catch (const std::exception& e) {
      throw RuntimeFailure("controller '" + m.record->name + "' could not be built: " + e.what());
    } catch (...) {
      throw RuntimeFailure("controller '" + m.record->name +
                           "' could not be built: it threw an exception not derived from "
                           "std::exception");
    }
    cs.add(m.record->name, std::move(controller), m.channels);
  }
  return cs;
}

TrialResult TrialFactory::evaluate(const ResolvedSet& set, std::uint64_t seed, Trace* keep_trace,
                                   const std::vector<std::string>& objective_joints) const {
  TrialResult r;
  auto failed = [&](FailureReason why, std::string msg) {
    r.outcome = Outcome::failure(why, std::move(msg));
    return r;
  };
  Instance<Plant> plant;
  try {
    plant = make_plant();
  } catch (const std::exception& e) {
    return failed(FailureReason::kPlantError,
                  "plant '" + spec_.plant.plugin + "' could not be built: " + e.what());
  } catch (...) {
    return failed(FailureReason::kPlantError, "plant '" + spec_.plant.plugin +
                                                  "' could not be built: it threw an exception "
                                                  "not derived from std::exception");
  }
  ControllerSet cs;
  try {
    cs = make_controllers(set);
  } catch (const ParameterError& e) {
    return failed(FailureReason::kInvalidParameters,
                  std::string("parameter '") + e.key() + "': " + e.what());
  } catch (const std::exception& e) {
    return failed(FailureReason::kControllerError, e.what());
  }
  try {
    cs.bind(plant->info());
  } catch (const ParameterError& e) {
    return failed(FailureReason::kInvalidParameters, e.what());
  } catch (const std::exception& e) {
    return failed(FailureReason::kControllerError, e.what());
  }
  const EpisodeOptions opts = episode_options();
  Trace trace;
  prepare_trace(trace, plant->info(), cs, opts);
  r.episode = run_episode(*plant, cs, opts, seed, &trace);
  r.metrics["episode.wall_seconds"] = r.episode.wall_seconds;
  r.metrics["episode.end_time"] = r.episode.end_time;
  for (const auto& [k, v] : r.episode.plant_stats.items())
    if (v.is_number()) r.metrics["plant." + k] = v.get<double>();
  if (!r.episode.ok) {
    r.outcome = Outcome::failure(r.episode.reason, r.episode.message + " (at t = " +
                                                       short_number(r.episode.end_time) + " s)");
  } else {
    try {
      Parameters objective_params = spec_.objective.params;
      if (!objective_joints.empty() &&
          spec_.objective.plugin_record().schema.find(kObjectiveJointsParameter))
        objective_params.set(kObjectiveJointsParameter, objective_joints);
      auto objective =
          registry_.create<Objective>(spec_.objective.plugin_record(), objective_params);
      Score score = objective->evaluate(trace);
      if (!std::isfinite(score.cost)) {
        r.outcome = Outcome::failure(
            FailureReason::kObjectiveError,
            "objective '" + spec_.objective.plugin + "' returned a non-finite cost");
      } else {
        r.outcome = Outcome::success(score.cost);
      }
      for (const auto& [k, v] : score.metrics) r.metrics[k] = v;
    } catch (const std::exception& e) {
      r.outcome = Outcome::failure(FailureReason::kObjectiveError,
                                   "objective '" + spec_.objective.plugin + "' threw: " + e.what());
    } catch (...) {
      r.outcome = Outcome::failure(FailureReason::kObjectiveError,
                                   "objective '" + spec_.objective.plugin +
                                       "' threw an exception not derived from std::exception");
    }
  }
  if (keep_trace) *keep_trace = std::move(trace);
  return r;
}

TrialResult evaluate_task(std::span<const TrialFactory* const> factories,
                          const TrialTask& task) noexcept {
  try {
    if (task.factory >= factories.size())
      return TrialResult::failed(FailureReason::kPlantError,
                                 "no trial factory #" + std::to_string(task.factory) +
                                     " (there are " + std::to_string(factories.size()) + ")");
    const TrialFactory& factory = *factories[task.factory];
    if (task.experiment) {
      if (task.set.members.size() != 1)
        return TrialResult::failed(FailureReason::kControllerError,
                                   "a calibration experiment's task names " +
                                       std::to_string(task.set.members.size()) +
                                       " controllers, not one");
      return factory.run_calibration_experiment(task.set.members.front(), *task.experiment,
                                                task.seed);
    }
    if (!task.keep_trace)
      return factory.evaluate(task.set, task.seed, nullptr, task.objective_joints);
    Trace trace;
    TrialResult r = factory.evaluate(task.set, task.seed, &trace, task.objective_joints);
    r.trace = std::move(trace);
    return r;
  } catch (const std::exception& e) {
    return TrialResult::failed(FailureReason::kPlantError, std::string("trial threw: ") + e.what());
  } catch (...) {
    return TrialResult::failed(FailureReason::kPlantError,
                               "trial threw an exception not derived from std::exception");
  }
}

}  // namespace simtune
