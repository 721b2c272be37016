#pragma once
// Controller sets, trial tasks and trial results as JSON: summary.json "sets", the run
// directories that later commands reuse, and the wire format of executors that cross process
// boundaries (isolated children, MPI ranks).
#include <nlohmann/json.hpp>
#include <string>

#include "trial/trial.hpp"

namespace simtune {

SIMTUNE_API nlohmann::json describe_set(const ResolvedSet& set, const PlantInfo& info);
// Reads a set written by describe_set (summary.json "sets") back, against the registry.
SIMTUNE_API ResolvedSet set_from_json(const std::string& name, const nlohmann::json& members,
                                      const Registry& registry, const PlantInfo& info,
                                      const std::string& origin);

// Wire format of a task (factory index, set, seed, objective joints) and of a trial's result.
// task_from_json rebuilds the set against the registry.
SIMTUNE_API nlohmann::json task_to_json(const TrialTask& task, const PlantInfo& info);
SIMTUNE_API TrialTask task_from_json(const nlohmann::json& j, const Registry& registry,
                                     const PlantInfo& info);
SIMTUNE_API nlohmann::json result_to_json(const TrialResult& r);
SIMTUNE_API TrialResult result_from_json(const nlohmann::json& j);

}  // namespace simtune
