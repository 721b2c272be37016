#include "trial/set_json.hpp"

#include <cmath>

#include "params/params_json.hpp"

namespace simtune {

SetSummary describe_set(const ResolvedSet& set, const PlantInfo& info) {
  SetSummary members;
  for (const auto& m : set.members) {
    SetMemberSummary& entry = members.emplace_back();
    entry.plugin = m.record->name;
    for (std::size_t c : m.channels) entry.joints.push_back(info.channels[c].name);
    entry.parameters = to_json(m.params);
    entry.calibration = m.calibration;
  }
  return members;
}

ResolvedSet resolve_set(const std::string& name, const SetSummary& members,
                        const Registry& registry, const PlantInfo& info,
                        const std::string& origin) {
  ResolvedSet set;
  set.name = name;
  for (std::size_t i = 0; i < members.size(); ++i) {
    const SetMemberSummary& m = members[i];
    const std::string path = "sets." + name + "[" + std::to_string(i) + "]";
    ResolvedController rc;
    try {
      rc.record = &registry.find(SIMTUNE_KIND_CONTROLLER, m.plugin);
    } catch (const PluginLoadError& e) {
      throw InputError({{{origin, 0, 0}, path + ".plugin", e.what()}});
    }
    rc.params =
        parameters_from_json(m.parameters, rc.record->schema, origin, path + ".parameters.");
    for (const auto& jn : m.joints) {
      std::size_t c = 0;
      while (c < info.channels.size() && info.channels[c].name != jn) ++c;
      if (c == info.channels.size())
        throw InputError({{{origin, 0, 0},
                           path + ".joints",
                           "joint '" + jn + "' does not exist in this plant"}});
      rc.channels.push_back(c);
    }
    set.members.push_back(std::move(rc));
  }
  return set;
}

nlohmann::json task_to_json(const TrialTask& task, const PlantInfo& info) {
  nlohmann::json j = {{"factory", task.factory},
                      {"set_name", task.set.name},
                      {"set", describe_set(task.set, info)},
                      {"seed", task.seed},
                      {"objective_joints", task.objective_joints},
                      {"keep_trace", task.keep_trace}};
  if (task.experiment) j["experiment"] = *task.experiment;
  return j;
}

namespace {

// A trace crosses a process boundary whole: doubles exactly (JSON numbers round-trip, CBOR
// carries them as binary doubles), so a compare stage's trace file is the same wherever its
// episode ran.
nlohmann::json trace_to_json(const Trace& t) {
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : t.events) events.push_back({{"time", e.time}, {"label", e.label}});
  return {{"channels", t.channels},
          {"effort_limit", t.effort_limit},
          {"control_period", t.control_period},
          {"duration", t.duration},
          {"events", std::move(events)},
          {"time", t.time},
          {"q", t.q},
          {"qd", t.qd},
          {"q_ref", t.q_ref},
          {"effort", t.effort},
          {"telemetry_names", t.telemetry_names},
          {"telemetry", t.telemetry},
          {"extra_names", t.extra_names},
          {"extras", t.extras}};
}

// A non-finite sample (a diverged episode's last state) is written as null by JSON.
std::vector<double> samples_from_json(const nlohmann::json& j) {
  std::vector<double> out;
  out.reserve(j.size());
  for (const auto& v : j) out.push_back(v.is_number() ? v.get<double>() : std::nan(""));
  return out;
}
std::vector<std::vector<double>> columns_from_json(const nlohmann::json& j) {
  std::vector<std::vector<double>> out;
  for (const auto& column : j) out.push_back(samples_from_json(column));
  return out;
}

Trace trace_from_json(const nlohmann::json& j) {
  Trace t;
  j.at("channels").get_to(t.channels);
  t.effort_limit = samples_from_json(j.at("effort_limit"));
  t.control_period = j.at("control_period").get<double>();
  t.duration = j.at("duration").get<double>();
  for (const auto& e : j.at("events"))
    t.events.push_back({e.at("time").get<double>(), e.at("label").get<std::string>()});
  t.time = samples_from_json(j.at("time"));
  t.q = columns_from_json(j.at("q"));
  t.qd = columns_from_json(j.at("qd"));
  t.q_ref = columns_from_json(j.at("q_ref"));
  t.effort = columns_from_json(j.at("effort"));
  j.at("telemetry_names").get_to(t.telemetry_names);
  t.telemetry = columns_from_json(j.at("telemetry"));
  j.at("extra_names").get_to(t.extra_names);
  t.extras = columns_from_json(j.at("extras"));
  return t;
}

}  // namespace

TrialTask task_from_json(const nlohmann::json& j, const Registry& registry, const PlantInfo& info) {
  TrialTask t;
  t.factory = j.at("factory").get<std::size_t>();
  t.set = resolve_set(j.at("set_name").get<std::string>(), j.at("set").get<SetSummary>(), registry,
                      info, "task");
  t.seed = j.at("seed").get<std::uint64_t>();
  t.objective_joints = j.at("objective_joints").get<std::vector<std::string>>();
  t.keep_trace = j.value("keep_trace", false);
  if (j.contains("experiment")) t.experiment = j.at("experiment").get<std::size_t>();
  return t;
}

nlohmann::json result_to_json(const TrialResult& r) {
  nlohmann::json j = {{"ok", r.outcome.ok},
                      {"cost", r.outcome.cost},
                      {"reason", to_string(r.outcome.reason)},
                      {"message", r.outcome.message},
                      {"metrics", r.metrics},
                      {"episode",
                       {{"ok", r.episode.ok},
                        {"reason", to_string(r.episode.reason)},
                        {"message", r.episode.message},
                        {"end_time", r.episode.end_time},
                        {"ticks", r.episode.ticks},
                        {"wall_seconds", r.episode.wall_seconds},
                        {"plant_stats", r.episode.plant_stats}}}};
  if (r.trace) j["trace"] = trace_to_json(*r.trace);
  if (!r.experiment_result.is_null()) j["experiment_result"] = r.experiment_result;
  if (r.experiment_episodes != 0) j["experiment_episodes"] = r.experiment_episodes;
  return j;
}

TrialResult result_from_json(const nlohmann::json& j) {
  TrialResult r;
  r.outcome.ok = j.at("ok").get<bool>();
  r.outcome.cost = j.at("cost").is_number() ? j.at("cost").get<double>() : 0.0;
  r.outcome.reason = failure_reason_from_string(j.at("reason").get<std::string>())
                         .value_or(FailureReason::kPlantError);
  r.outcome.message = j.at("message").get<std::string>();
  for (const auto& [k, v] : j.at("metrics").items())
    r.metrics[k] = v.is_number() ? v.get<double>() : std::nan("");
  const auto& e = j.at("episode");
  r.episode.ok = e.at("ok").get<bool>();
  r.episode.reason =
      failure_reason_from_string(e.at("reason").get<std::string>()).value_or(FailureReason::kNone);
  r.episode.message = e.at("message").get<std::string>();
  r.episode.end_time = e.at("end_time").get<double>();
  r.episode.ticks = e.at("ticks").get<std::int64_t>();
  r.episode.wall_seconds = e.at("wall_seconds").get<double>();
  r.episode.plant_stats = e.at("plant_stats");
  if (j.contains("trace")) r.trace = trace_from_json(j.at("trace"));
  if (j.contains("experiment_result")) r.experiment_result = j.at("experiment_result");
  r.experiment_episodes = j.value("experiment_episodes", std::int64_t{0});
  return r;
}

}  // namespace simtune
