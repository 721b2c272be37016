#pragma once
// The core's side of InputNode: the yaml-cpp node behind it. The spec and suite loaders keep
// yaml-cpp nodes for plugin parameters (read later against the plugin's schema) and walk them with
// the same InputReader as everything else through these two functions.
#include <yaml-cpp/yaml.h>

#include <string>

#include "simtune/input_reader.hpp"

namespace simtune {

struct InputNode::State {
  YAML::Node node;  // keeps the parsed document alive
  Kind kind = Kind::kMissing;
  std::string path;
  SourceMark mark;
};

struct InputNodeAccess {
  static InputNode make(std::shared_ptr<const InputNode::State> state) {
    return InputNode(std::move(state));
  }
  static const InputNode::State* state(const InputNode& n) { return n.state_.get(); }
};

// `node` at key path `path` of `file`. A missing (undefined) node has no place of its own:
// `fallback` (the map it is missing from) gives it one. Exported: SpecReader's inline helpers call
// it, and a stage kind registered outside libsimtune reads its keys through them.
SIMTUNE_API InputNode input_node(const YAML::Node& node, const std::string& path,
                                 const std::string& file, const SourceMark& fallback = {});

// The yaml-cpp node behind an InputNode (an undefined node for a missing one).
SIMTUNE_API YAML::Node yaml_node(const InputNode& node);

}  // namespace simtune
