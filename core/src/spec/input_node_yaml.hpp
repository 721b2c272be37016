#pragma once
// The core's side of InputNode: the document behind it. A node is either a node of a compact
// YamlDocument (what InputReader::load() and parse() give, so that a plugin's large inputs take
// memory in proportion to their text) or a yaml-cpp node: the spec and suite loaders keep yaml-cpp
// nodes for plugin parameters (read later against the plugin's schema) and walk them with the same
// InputReader as everything else through the functions below.
#include <yaml-cpp/yaml.h>

#include <string>

#include "simtune/input_reader.hpp"
#include "spec/yaml_document.hpp"

namespace simtune {

struct InputNode::State {
  std::shared_ptr<const YamlDocument> doc;  // a compact document's node: the document ...
  YamlDocument::Index index = 0;            // ... and the node's index in it
  YAML::Node node;                          // else a yaml-cpp node (it keeps its tree alive)
  Kind kind = Kind::kMissing;
  std::string path;
  SourceMark mark;
  std::string text;  // a compact scalar's text (InputNode::text() returns a reference)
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

// Node `index` of `doc` at key path `path` of `file`.
InputNode input_node(std::shared_ptr<const YamlDocument> doc, YamlDocument::Index index,
                     const std::string& path, const std::string& file);

// The yaml-cpp node behind an InputNode (an undefined node for a missing one; a copy of the
// subtree, without marks, for a compact document's node).
SIMTUNE_API YAML::Node yaml_node(const InputNode& node);

// What InputReader::parse() did before it built compact documents: `text` (checked as parse()
// checks it) as a yaml-cpp tree, whose nodes carry their marks for the spec and suite loaders.
SIMTUNE_API InputNode parse_yaml_tree(const std::string& text, const std::string& file);

}  // namespace simtune
