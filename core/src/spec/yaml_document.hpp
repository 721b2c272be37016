#pragma once
// A parsed YAML document held compactly: what InputReader::load() and parse() give plugins (the
// plant's scenarios, a plugin's own data files). yaml-cpp's node tree costs about 400 bytes per
// node (a scenario of 10^5 moves took 430 MB for a 6 MB file); this one is built straight from the
// parser's events into three flat arrays, about 24 bytes per node plus the scalars' text, so the
// memory a document takes stays a small multiple of its size whatever its shape.
//
// It keeps what InputNode answers: each node's kind, place (line, column), a scalar's text, a
// list's items and a map's entries in the file's order. An alias is a second reference to the
// node its anchor names (never a copy, as in yaml-cpp's own tree). The core's spec and suite
// loaders keep yaml-cpp's tree (they hand yaml-cpp nodes to the parameter readers); to_yaml()
// gives one for a node of this document where a yaml-cpp node is needed (the flow text of a
// message, the core's yaml_node()).
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "simtune/export.hpp"

namespace simtune {

class SIMTUNE_API YamlDocument {
 public:
  enum class Kind : std::uint8_t { kNull, kScalar, kList, kMap };

  using Index = std::uint32_t;

  struct Node {
    Kind kind = Kind::kNull;
    std::uint8_t style = 0;    // a list's or a map's YAML::EmitterStyle::value (block, flow)
    std::uint32_t line = 0;    // 0-based, as yaml-cpp's marks
    std::uint32_t column = 0;  // 0-based
    // Scalar: offset and length of its text in text_. List: offset of its items in children_
    // and their count. Map: offset of its entries in children_ (key, value, key, value, ...) and
    // the number of entries.
    std::uint32_t first = 0;
    std::uint32_t count = 0;
  };

  // The first document of `text` (an empty text is one null node), or nullptr when the text holds
  // no document. Throws what yaml-cpp's parser throws (YAML::Exception).
  static std::shared_ptr<const YamlDocument> parse(const std::string& text);

  [[nodiscard]] Index root() const { return 0; }
  [[nodiscard]] const Node& node(Index i) const { return nodes_[i]; }
  [[nodiscard]] std::string_view text(Index i) const {
    const Node& n = nodes_[i];
    return {text_.data() + n.first, n.count};
  }
  [[nodiscard]] Index item(Index list, std::size_t k) const {
    return children_[nodes_[list].first + k];
  }
  [[nodiscard]] Index key(Index map, std::size_t k) const {
    return children_[nodes_[map].first + 2 * k];
  }
  [[nodiscard]] Index value(Index map, std::size_t k) const {
    return children_[nodes_[map].first + 2 * k + 1];
  }

  // The node as yaml-cpp's tree would hold it (kind, text, tags, order), without marks.
  [[nodiscard]] YAML::Node to_yaml(Index i) const;

  // Bytes this document holds (its arrays' capacity), for the tests that keep it proportional
  // to the text.
  [[nodiscard]] std::size_t memory_bytes() const;

 private:
  class Builder;
  std::vector<Node> nodes_;
  std::vector<Index> children_;
  std::string text_;
  // The tags written in the file (rare in simtune's inputs), by node; "!" for a quoted scalar, as
  // yaml-cpp records it, so that to_yaml() emits what yaml-cpp's own tree would.
  std::vector<std::pair<Index, std::string>> tags_;
};

}  // namespace simtune
