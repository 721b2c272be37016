#pragma once
// The plugins as data: what `simtune plugins --json` and `simtune describe --json` print, and
// what the study API's Plugins::list and describe return (one builder for both).
#include <nlohmann/json.hpp>
#include <string>

#include "plugin/plugin_argument.hpp"
#include "plugin/registry.hpp"

namespace simtune {

// [{name, kind, version, summary, library}, ...] in the registry's order.
SIMTUNE_API nlohmann::json plugins_json(const Registry& registry);
// A Problem plugin's search space and known minimum, built with the parameters given after the
// name (`synthetic:function=levy10`): {parameters, dimensions, known_minimum}; null when the
// plugin is not a Problem. Throws what building it throws.
SIMTUNE_API nlohmann::json describe_problem(const Registry& registry, const PluginRecord& record,
                                            const PluginArgument& arg);
// {name, kind, version, summary, library, parameters: [...], problem?}.
SIMTUNE_API nlohmann::json describe_record_json(const PluginRecord& record,
                                                const nlohmann::json& problem);
// describe_record_json of `name` ("NAME" or "NAME:key=value,..."); throws InputError for an
// unknown name, parameters given to a plugin that is not a Problem, or parameters it rejects.
SIMTUNE_API nlohmann::json describe_json(const Registry& registry, const std::string& name);

}  // namespace simtune
