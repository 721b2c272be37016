#pragma once
// Cases: named variants of a plant (a scenario, a payload, a noise level), each a set of plant
// parameter overrides. A suite's `grid:` (every combination) and `cases:` (an explicit list) are
// read here, for suites (simtune bench) and for the `cases:` of tune and compare stages alike.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "simtune/error.hpp"

namespace simtune {

struct ComponentSpec;

// A controller parameter set by a case's `controller:` block: what every controller that declares
// the parameter believes in that case (a model-based controller's payload, say), whatever the
// set's own value. Controllers that do not declare it are left as they are.
struct ParameterOverride {
  std::string key;  // the parameter's name ("payload.mass")
  YAML::Node value;
  SourceMark mark;
  std::string key_path;       // where it was written ("cases[3].controller.payload.mass")
  std::filesystem::path dir;  // a relative path value is resolved against it
};

struct CaseSpec {
  std::string name;
  SourceMark mark;
  std::vector<std::pair<std::string, YAML::Node>> overrides;  // plant parameters
  std::vector<ParameterOverride> controller_overrides;
  std::filesystem::path dir;  // relative paths among the overrides are resolved against it
  std::string role;           // compare stages: "train" or "held_out"; "" elsewhere
};

class SpecReader;

// Reads the `grid:` and `cases:` keys of `node` (a suite's root or an inline case block) in
// that order: the grid's every combination, then the list. Problems (a grid axis without values,
// a case without a name, unknown keys in a case, duplicate names) go to the reader of the file,
// with `path` as the key-path prefix ("" for a suite, "study[1].cases" for a stage).
std::vector<CaseSpec> read_cases(SpecReader& r, const YAML::Node& node, const std::string& path);

// Nested maps as dotted keys ("payload.mass"), as plugins' parameters are named.
void flatten_yaml(const YAML::Node& node, const std::string& prefix,
                  std::vector<std::pair<std::string, YAML::Node>>& out);
// Sets `key` among a component's raw parameters to `value` (replacing or appending). The entry is
// rebound, not assigned: assigning a yaml-cpp Node writes through to the node it refers to, which
// the spec's own plant and every other case share.
void override_parameter(std::vector<std::pair<std::string, YAML::Node>>& raw,
                        const std::string& key, const YAML::Node& value);
// A value as one line: a scalar as written, anything else in YAML's flow style.
std::string flow_text(const YAML::Node& n);

// A case's value of a parameter as written (a path by its file stem), for case names and tables.
std::string case_value_text(const YAML::Node& n);

}  // namespace simtune
