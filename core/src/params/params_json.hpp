#pragma once
// Parameters <-> JSON, for the journal, summaries and run directories that later commands reuse.
#include <nlohmann/json.hpp>
#include <string>

#include "simtune/export.hpp"
#include "simtune/parameters.hpp"

namespace simtune {

SIMTUNE_API nlohmann::json to_json(const Value& value);
SIMTUNE_API nlohmann::json to_json(const Parameters& params);
// Reads values back with the schema's types; throws InputError naming `origin` (the file) and
// the key path, `key_prefix` + the parameter's name ("sets.tuned[0].parameters.kp").
SIMTUNE_API Parameters parameters_from_json(const nlohmann::json& object, const Schema& schema,
                                            const std::string& origin,
                                            const std::string& key_prefix = "");

}  // namespace simtune
