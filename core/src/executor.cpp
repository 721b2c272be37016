#include "executor.hpp"

#include "parallel.hpp"

namespace simtune {

TrialExecutor::~TrialExecutor() = default;

LocalExecutor::LocalExecutor(std::vector<const TrialFactory*> factories, std::size_t jobs)
    : factories_(std::move(factories)), jobs_(jobs == 0 ? default_jobs() : jobs) {}

void LocalExecutor::evaluate(std::span<TrialTask> tasks) {
  parallel_for(tasks.size(), jobs_, [&](std::size_t i) {
    TrialTask& t = tasks[i];
    t.result = factories_.at(t.factory)->evaluate(t.set, t.seed, nullptr, t.objective_joints);
  });
}

std::unique_ptr<TrialExecutor> make_local_executor(std::vector<const TrialFactory*> factories,
                                                   std::size_t jobs) {
  return std::make_unique<LocalExecutor>(std::move(factories), jobs);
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
  t.set = set_from_json(j.at("set_name").get<std::string>(), j.at("set"), registry, info, "task");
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
