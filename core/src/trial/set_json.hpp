#pragma once
// Controller sets, trial tasks and trial results as JSON: summary.json "sets", the run
// directories that later commands reuse, and the wire format of executors that cross process
// boundaries (isolated children, MPI ranks).
#include <nlohmann/json.hpp>
#include <string>

#include "store/summary.hpp"
#include "trial/trial.hpp"

namespace simtune {

SIMTUNE_API SetSummary describe_set(const ResolvedSet& set, const PlantInfo& info);
// Rebuilds a set that describe_set described (summary.json "sets") against the registry; throws
// InputError naming `origin` and the key path of what it cannot use.
SIMTUNE_API ResolvedSet resolve_set(const std::string& name, const SetSummary& members,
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
