#pragma once
// The reader of specs and suites: InputReader (the one diagnosing reader of every simtune input)
// plus what these two file kinds add: components (`plugin:` and its parameters, kept as YAML until
// the plugin's schema reads them) and typed numbers named in messages. Its methods take yaml-cpp
// nodes with their key paths, as the spec loader walks them; each problem is recorded by
// InputReader, in its words.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "errors/number_text.hpp"
#include "simtune/input_reader.hpp"
#include "spec/input_node_yaml.hpp"
#include "spec/spec.hpp"

namespace simtune {

class SpecReader : public InputReader {
 public:
  explicit SpecReader(std::string file, std::string what = "spec")
      : InputReader(std::move(what)), problems(recorded()), file_(std::move(file)) {}

  // Every problem recorded so far (InputReader's own list).
  std::vector<Diagnostic>& problems;

  InputNode node(const YAML::Node& node, const std::string& path) const {
    return input_node(node, path, file_);
  }

  using InputReader::error;
  void error(const YAML::Node& at, const std::string& path, const std::string& message) {
    InputReader::error(node(at, path), path, message);
  }

  bool expect_map(const YAML::Node& n, const std::string& path, const std::string& what) {
    return InputReader::expect_map(node(n, path), what);
  }

  void check_keys(const YAML::Node& n, const std::string& path,
                  const std::vector<std::string>& allowed) {
    only_keys(node(n, path), allowed);
  }

  static std::string join_path(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  std::optional<std::string> scalar(const YAML::Node& map, const std::string& key,
                                    const std::string& path, bool required) {
    return text(node(map, path), key, required ? kRequired : kOptional);
  }

  // A number converted to T (an integer type or double); `what` is what messages say it must be
  // ("a positive integer").
  template <class T>
  std::optional<T> number(const YAML::Node& map, const std::string& key, const std::string& path,
                          bool required, const char* what) {
    const InputNode v = node(map, path)[key];
    if (v.missing()) {
      if (required)
        InputReader::error(node(map, path), v.path(), "required key '" + key + "' is missing");
      return std::nullopt;
    }
    T value{};
    if (!v.is_scalar() || !YAML::convert<T>::decode(yaml_node(v), value)) {
      InputReader::error(v, std::string("expected ") + what + ", found " + v.shown());
      return std::nullopt;
    }
    return value;
  }

  // The episodes per case of a suite or an inline case block (`seeds:`, default 1).
  std::int64_t seeds(const YAML::Node& map, const std::string& path) {
    const auto n =
        number<std::int64_t>(map, "seeds", path, false, "a positive integer (episodes per case)");
    if (!n) return 1;
    if (*n < 1) {
      error(map["seeds"], join_path(path, "seeds"),
            out_of_range_message(std::to_string(*n), ">= 1 (episodes per case)"));
      return 1;
    }
    return *n;
  }

  std::vector<std::string> names(const YAML::Node& n, const std::string& path) {
    return InputReader::names(node(n, path));
  }

  // `plugin:` plus parameters; `core_keys` are read by the core, not the plugin.
  ComponentSpec component(const YAML::Node& n, const std::string& path,
                          const std::vector<std::string>& core_keys) {
    ComponentSpec c;
    c.key_path = path;
    c.mark = mark_of(n, file_);
    if (!expect_map(n, path, "a component with 'plugin:' and its parameters")) return c;
    if (auto p = scalar(n, "plugin", path, true)) c.plugin = *p;
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (key == "plugin") continue;
      bool is_core = false;
      for (const auto& k : core_keys) is_core = is_core || k == key;
      if (is_core) continue;
      if (it->second.IsMap())
        flatten_yaml(it->second, key + ".", c.raw);
      else
        c.raw.emplace_back(key, it->second);
    }
    return c;
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace simtune
