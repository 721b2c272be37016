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
  return {{"factory", task.factory},
          {"set_name", task.set.name},
          {"set", describe_set(task.set, info)},
          {"seed", task.seed},
          {"objective_joints", task.objective_joints}};
}

TrialTask task_from_json(const nlohmann::json& j, const Registry& registry, const PlantInfo& info) {
  TrialTask t;
  t.factory = j.at("factory").get<std::size_t>();
  t.set = resolve_set(j.at("set_name").get<std::string>(), j.at("set").get<SetSummary>(), registry,
                      info, "task");
  t.seed = j.at("seed").get<std::uint64_t>();
  t.objective_joints = j.at("objective_joints").get<std::vector<std::string>>();
  return t;
}

nlohmann::json result_to_json(const TrialResult& r) {
  return {{"ok", r.outcome.ok},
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
  return r;
}

}  // namespace simtune
