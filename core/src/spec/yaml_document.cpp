#include "spec/yaml_document.hpp"

#include <yaml-cpp/anchor.h>
#include <yaml-cpp/eventhandler.h>

#include <limits>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace simtune {

// Builds the document from the parser's events. Every node gets its index when it starts (the
// root is 0); the children of the open lists and maps wait on one stack (`pending_`, each open
// collection remembering where its own begin) and are moved into `children_` in one piece when
// their collection ends, so nothing is allocated per collection.
class YamlDocument::Builder final : public YAML::EventHandler {
 public:
  explicit Builder(YamlDocument& doc) : doc_(doc) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    attach(add(Kind::kNull, mark, anchor));
  }
  void OnAlias(const YAML::Mark&, YAML::anchor_t anchor) override {
    // The parser refuses an alias whose anchor it has not seen, so the anchor is known here.
    attach(anchors_.at(anchor - 1));
  }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                const std::string& value) override {
    const Index i = add(Kind::kScalar, mark, anchor);
    Node& n = doc_.nodes_[i];
    n.first = checked(doc_.text_.size());
    n.count = checked(value.size());
    doc_.text_ += value;
    keep_tag(i, tag);
    attach(i);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value style) override {
    open(Kind::kList, mark, tag, anchor, style);
  }
  void OnSequenceEnd() override { close(1); }
  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value style) override {
    open(Kind::kMap, mark, tag, anchor, style);
  }
  void OnMapEnd() override { close(2); }

 private:
  struct Open {
    Index node;
    std::size_t pending_begin;
  };

  static std::uint32_t checked(std::size_t n) {
    if (n > std::numeric_limits<std::uint32_t>::max())
      throw std::length_error("YAML document larger than 4 GiB");
    return static_cast<std::uint32_t>(n);
  }

  Index add(Kind kind, const YAML::Mark& mark, YAML::anchor_t anchor) {
    const Index i = checked(doc_.nodes_.size());
    Node n;
    n.kind = kind;
    n.line = static_cast<std::uint32_t>(mark.line < 0 ? 0 : mark.line);
    n.column = static_cast<std::uint32_t>(mark.column < 0 ? 0 : mark.column);
    doc_.nodes_.push_back(n);
    if (anchor != YAML::NullAnchor) {
      // yaml-cpp numbers anchors 1, 2, ... in the order it meets them.
      if (anchors_.size() < anchor) anchors_.resize(static_cast<std::size_t>(anchor), 0);
      anchors_[anchor - 1] = i;
    }
    return i;
  }

  void keep_tag(Index i, const std::string& tag) {
    // "?" (a plain scalar or collection) and "!" (a quoted scalar) are what the parser gives
    // untagged nodes; the emitter writes neither.
    if (!tag.empty() && tag != "?" && tag != "!") doc_.tags_.emplace_back(i, tag);
  }

  void attach(Index i) {
    if (!open_.empty()) pending_.push_back(i);
  }

  void open(Kind kind, const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
            YAML::EmitterStyle::value style) {
    const Index i = add(kind, mark, anchor);
    doc_.nodes_[i].style = static_cast<std::uint8_t>(style);
    keep_tag(i, tag);
    attach(i);
    open_.push_back({i, pending_.size()});
  }

  void close(std::size_t per_entry) {
    const Open o = open_.back();
    open_.pop_back();
    Node& n = doc_.nodes_[o.node];
    n.first = checked(doc_.children_.size());
    n.count = checked((pending_.size() - o.pending_begin) / per_entry);
    doc_.children_.insert(doc_.children_.end(),
                          pending_.begin() + static_cast<std::ptrdiff_t>(o.pending_begin),
                          pending_.end());
    pending_.resize(o.pending_begin);
  }

  YamlDocument& doc_;
  std::vector<Open> open_;
  std::vector<Index> pending_;
  std::vector<Index> anchors_;
};

std::shared_ptr<const YamlDocument> YamlDocument::parse(const std::string& text) {
  auto doc = std::make_shared<YamlDocument>();
  std::istringstream in(text);
  YAML::Parser parser(in);
  Builder builder(*doc);
  if (!parser.HandleNextDocument(builder) || doc->nodes_.empty()) {
    // yaml-cpp's Load() gives a null node for a text without a document.
    doc->nodes_.assign(1, Node{});
    doc->children_.clear();
    doc->text_.clear();
  }
  doc->nodes_.shrink_to_fit();
  doc->children_.shrink_to_fit();
  doc->text_.shrink_to_fit();
  return doc;
}

namespace {

// A node's copy in yaml-cpp's tree; a node referred to twice (an alias) is built once and shared,
// as in yaml-cpp's own tree, so that the emitter writes it as an anchor and an alias again.
class ToYaml {
 public:
  ToYaml(const YamlDocument& doc,
         const std::vector<std::pair<YamlDocument::Index, std::string>>& tags)
      : doc_(doc), tags_(tags) {}

  YAML::Node build(YamlDocument::Index i) {
    if (auto it = built_.find(i); it != built_.end()) return it->second;
    const YamlDocument::Node& n = doc_.node(i);
    YAML::Node out;
    switch (n.kind) {
      case YamlDocument::Kind::kNull:
        out = YAML::Node(YAML::NodeType::Null);
        break;
      case YamlDocument::Kind::kScalar:
        out = YAML::Node(std::string(doc_.text(i)));
        break;
      case YamlDocument::Kind::kList:
        out = YAML::Node(YAML::NodeType::Sequence);
        for (std::size_t k = 0; k < n.count; ++k) out.push_back(build(doc_.item(i, k)));
        break;
      case YamlDocument::Kind::kMap:
        out = YAML::Node(YAML::NodeType::Map);
        for (std::size_t k = 0; k < n.count; ++k)
          out.force_insert(build(doc_.key(i, k)), build(doc_.value(i, k)));
        break;
    }
    if (n.kind == YamlDocument::Kind::kList || n.kind == YamlDocument::Kind::kMap)
      out.SetStyle(static_cast<YAML::EmitterStyle::value>(n.style));
    for (const auto& [index, tag] : tags_)
      if (index == i) out.SetTag(tag);
    built_.emplace(i, out);
    return out;
  }

 private:
  const YamlDocument& doc_;
  const std::vector<std::pair<YamlDocument::Index, std::string>>& tags_;
  std::unordered_map<YamlDocument::Index, YAML::Node> built_;
};

}  // namespace

YAML::Node YamlDocument::to_yaml(Index i) const { return ToYaml(*this, tags_).build(i); }

std::size_t YamlDocument::memory_bytes() const {
  std::size_t tag_bytes = 0;
  for (const auto& t : tags_) tag_bytes += sizeof(t) + t.second.capacity();
  return sizeof(*this) + nodes_.capacity() * sizeof(Node) + children_.capacity() * sizeof(Index) +
         text_.capacity() + tag_bytes;
}

}  // namespace simtune
