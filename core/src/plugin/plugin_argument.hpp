#pragma once
// A plugin named on a command line with its parameters: "NAME" or "NAME:key=value,key=value"
// (bench_optimizers --problem, simtune describe). List values separate their items with ';'.
#include <string>
#include <utility>
#include <vector>

#include "simtune/export.hpp"
#include "simtune/parameters.hpp"

namespace simtune {

struct PluginArgument {
  std::string text;    // as given
  std::string plugin;  // NAME
  std::vector<std::pair<std::string, std::string>> settings;
};

// Throws InputError naming `origin` (e.g. "--problem") when a setting is not key=value.
SIMTUNE_API PluginArgument parse_plugin_argument(const std::string& text,
                                                 const std::string& origin);

// Reads every setting with the type its schema entry declares, fills defaults and validates
// (simtune::complete). Throws InputError listing every unknown key and unreadable value, with
// the value found and what is allowed.
SIMTUNE_API Parameters parameters_from_settings(
    const Schema& schema, const std::vector<std::pair<std::string, std::string>>& settings,
    const std::string& origin);

}  // namespace simtune
