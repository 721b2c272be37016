#include "simtune/input_reader.hpp"

#include <cmath>
#include <sstream>

#include "errors/number_text.hpp"
#include "simtune/input.hpp"
#include "spec/input_node_yaml.hpp"

namespace simtune {

namespace {

InputNode::Kind kind_of(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return InputNode::Kind::kNull;
    case YAML::NodeType::Scalar:
      return InputNode::Kind::kScalar;
    case YAML::NodeType::Sequence:
      return InputNode::Kind::kList;
    case YAML::NodeType::Map:
      return InputNode::Kind::kMap;
    case YAML::NodeType::Undefined:
      break;
  }
  return InputNode::Kind::kMissing;
}

InputNode::Kind kind_of(YamlDocument::Kind kind) {
  switch (kind) {
    case YamlDocument::Kind::kNull:
      return InputNode::Kind::kNull;
    case YamlDocument::Kind::kScalar:
      return InputNode::Kind::kScalar;
    case YamlDocument::Kind::kList:
      return InputNode::Kind::kList;
    case YamlDocument::Kind::kMap:
      break;
  }
  return InputNode::Kind::kMap;
}

std::string child_path(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

const std::string& empty_text() {
  static const std::string empty;
  return empty;
}

}  // namespace

InputNode input_node(const YAML::Node& node, const std::string& path, const std::string& file,
                     const SourceMark& fallback) {
  auto state = std::make_shared<InputNode::State>();
  state->node = node;
  state->kind = kind_of(node);
  state->path = path;
  const YAML::Mark m = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
  state->mark = m.line >= 0 ? SourceMark{file, m.line + 1, m.column + 1}
                            : SourceMark{file, fallback.line, fallback.column};
  return InputNodeAccess::make(std::move(state));
}

InputNode input_node(std::shared_ptr<const YamlDocument> doc, YamlDocument::Index index,
                     const std::string& path, const std::string& file) {
  auto state = std::make_shared<InputNode::State>();
  const YamlDocument::Node& n = doc->node(index);
  state->kind = kind_of(n.kind);
  if (n.kind == YamlDocument::Kind::kScalar) state->text = std::string(doc->text(index));
  state->path = path;
  state->mark = SourceMark{file, static_cast<int>(n.line) + 1, static_cast<int>(n.column) + 1};
  state->doc = std::move(doc);
  state->index = index;
  return InputNodeAccess::make(std::move(state));
}

YAML::Node yaml_node(const InputNode& node) {
  const InputNode::State* s = InputNodeAccess::state(node);
  if (!s || s->kind == InputNode::Kind::kMissing) return YAML::Node(YAML::NodeType::Undefined);
  return s->doc ? s->doc->to_yaml(s->index) : s->node;
}

InputNode parse_yaml_tree(const std::string& text, const std::string& file) {
  // The structure check first: it stops on texts yaml-cpp 0.7 would loop on, and reports
  // duplicate keys, which yaml-cpp accepts silently.
  if (auto problems = check_yaml_text(text, file); !problems.empty())
    throw InputError(std::move(problems));
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(
        {{{file, e.mark.line + 1, e.mark.column + 1}, "", "not valid YAML: " + e.msg}});
  }
  return input_node(root, "", file, SourceMark{file, 1, 1});
}

// ---- InputNode -----------------------------------------------------------------------------

namespace {

// A missing node at `path`, placed where `near` (the nearest node that exists) is.
InputNode missing_near(const InputNode& near, const std::string& path) {
  return input_node(YAML::Node(YAML::NodeType::Undefined), path, near.mark().file, near.mark());
}

}  // namespace

InputNode::InputNode() = default;
InputNode::~InputNode() = default;
InputNode::InputNode(const InputNode&) = default;
InputNode& InputNode::operator=(const InputNode&) = default;
InputNode::InputNode(InputNode&&) noexcept = default;
InputNode& InputNode::operator=(InputNode&&) noexcept = default;
InputNode::InputNode(std::shared_ptr<const State> state) : state_(std::move(state)) {}

InputNode::Kind InputNode::kind() const { return state_ ? state_->kind : Kind::kMissing; }

const std::string& InputNode::path() const { return state_ ? state_->path : empty_text(); }

SourceMark InputNode::mark() const { return state_ ? state_->mark : SourceMark{}; }

const std::string& InputNode::text() const {
  if (!is_scalar()) return empty_text();
  return state_->doc ? state_->text : state_->node.Scalar();
}

std::string InputNode::shown() const {
  switch (kind()) {
    case Kind::kMissing:
      return "nothing";
    case Kind::kNull:
      return "null";
    case Kind::kScalar:
      return "'" + text() + "'";
    case Kind::kList:
    case Kind::kMap:
      break;
  }
  YAML::Emitter e;
  e << YAML::Flow << yaml_node(*this);
  return e.c_str();
}

std::size_t InputNode::size() const {
  if (!is_list() && !is_map()) return 0;
  return state_->doc ? state_->doc->node(state_->index).count : state_->node.size();
}

InputNode InputNode::operator[](std::string_view key) const {
  // A missing key of a missing map: still at the place of the nearest node that exists.
  if (!is_map()) return missing_near(*this, child_path(path(), key));
  const std::string& file = mark().file;
  if (const YamlDocument* doc = state_->doc.get()) {
    for (std::size_t k = 0; k < doc->node(state_->index).count; ++k) {
      const YamlDocument::Index key_node = doc->key(state_->index, k);
      if (doc->node(key_node).kind == YamlDocument::Kind::kScalar && doc->text(key_node) == key)
        return input_node(state_->doc, doc->value(state_->index, k), child_path(path(), key), file);
    }
    return missing_near(*this, child_path(path(), key));
  }
  // Looked up by walking the entries: yaml-cpp's own lookup converts keys and, on a non-const
  // node, inserts the key it does not find.
  for (auto it = state_->node.begin(); it != state_->node.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key)
      return input_node(it->second, child_path(path(), key), file, mark());
  }
  return missing_near(*this, child_path(path(), key));
}

InputNode InputNode::operator[](std::size_t index) const {
  const std::string item_path = path() + "[" + std::to_string(index) + "]";
  if (!is_list() || index >= size()) return missing_near(*this, item_path);
  if (state_->doc)
    return input_node(state_->doc, state_->doc->item(state_->index, index), item_path, mark().file);
  const YAML::Node& list = state_->node;
  return input_node(list[index], item_path, mark().file, mark());
}

std::vector<InputNode::Entry> InputNode::entries() const {
  std::vector<Entry> out;
  if (!is_map()) return out;
  if (const YamlDocument* doc = state_->doc.get()) {
    const std::size_t count = doc->node(state_->index).count;
    out.reserve(count);
    for (std::size_t k = 0; k < count; ++k) {
      Entry e;
      const YamlDocument::Index key_node = doc->key(state_->index, k);
      if (doc->node(key_node).kind == YamlDocument::Kind::kScalar)
        e.key = std::string(doc->text(key_node));
      const std::string entry_path = e.key.empty() ? path() : child_path(path(), e.key);
      e.key_node = input_node(state_->doc, key_node, entry_path, mark().file);
      e.value = input_node(state_->doc, doc->value(state_->index, k), entry_path, mark().file);
      out.push_back(std::move(e));
    }
    return out;
  }
  for (auto it = state_->node.begin(); it != state_->node.end(); ++it) {
    Entry e;
    e.key = it->first.IsScalar() ? it->first.Scalar() : std::string();
    const std::string entry_path = e.key.empty() ? path() : child_path(path(), e.key);
    e.key_node = input_node(it->first, entry_path, mark().file, mark());
    e.value = input_node(it->second, entry_path, mark().file, e.key_node.mark());
    out.push_back(std::move(e));
  }
  return out;
}

std::vector<InputNode> InputNode::items() const {
  std::vector<InputNode> out;
  out.reserve(size());
  for (std::size_t i = 0; is_list() && i < size(); ++i) out.push_back((*this)[i]);
  return out;
}

namespace {

// A scalar's text read as yaml-cpp reads a scalar node (its notations for numbers and booleans).
template <typename T>
std::optional<T> decoded(const InputNode& n, const YAML::Node& node) {
  T v{};
  if (!n.is_scalar()) return std::nullopt;
  const bool ok = node.IsDefined() && node.IsScalar()
                      ? YAML::convert<T>::decode(node, v)
                      : YAML::convert<T>::decode(YAML::Node(n.text()), v);
  if (!ok) return std::nullopt;
  return v;
}

}  // namespace

std::optional<double> InputNode::as_number() const {
  return decoded<double>(*this, state_ ? state_->node : YAML::Node());
}

std::optional<std::int64_t> InputNode::as_integer() const {
  return decoded<std::int64_t>(*this, state_ ? state_->node : YAML::Node());
}

std::optional<bool> InputNode::as_boolean() const {
  return decoded<bool>(*this, state_ ? state_->node : YAML::Node());
}

// ---- InputReader ---------------------------------------------------------------------------

struct InputReader::Impl {
  std::string what;
  std::vector<Diagnostic> problems;
};

InputReader::InputReader(std::string what) : impl_(std::make_unique<Impl>()) {
  impl_->what = std::move(what);
}
InputReader::~InputReader() = default;

const std::string& InputReader::what() const { return impl_->what; }
const std::vector<Diagnostic>& InputReader::problems() const { return impl_->problems; }
std::vector<Diagnostic>& InputReader::recorded() { return impl_->problems; }
void InputReader::add(Diagnostic problem) { impl_->problems.push_back(std::move(problem)); }

void InputReader::throw_if_problems() const {
  if (!impl_->problems.empty()) throw InputError(impl_->problems);
}

InputNode InputReader::load(const std::string& path) {
  return parse(read_input_file(path, impl_->what), path);
}

InputNode InputReader::parse(const std::string& text, const std::string& file) {
  // The structure check first: it stops on texts yaml-cpp 0.7 would loop on, and reports
  // duplicate keys, which yaml-cpp accepts silently.
  if (auto problems = check_yaml_text(text, file); !problems.empty())
    throw InputError(std::move(problems));
  std::shared_ptr<const YamlDocument> doc;
  try {
    doc = YamlDocument::parse(text);
  } catch (const YAML::Exception& e) {
    throw InputError(
        {{{file, e.mark.line + 1, e.mark.column + 1}, "", "not valid YAML: " + e.msg}});
  }
  return input_node(std::move(doc), 0, "", file);
}

void InputReader::error(const InputNode& at, const std::string& message) {
  impl_->problems.push_back({at.mark(), at.path(), message});
}

void InputReader::error(const InputNode& at, const std::string& key_path,
                        const std::string& message) {
  impl_->problems.push_back({at.mark(), key_path, message});
}

bool InputReader::expect_map(const InputNode& node, std::string_view what) {
  if (node.is_map()) return true;
  error(node, "expected " + std::string(what) + " (a map), found " + node.shown());
  return false;
}

bool InputReader::expect_list(const InputNode& node, std::string_view what) {
  if (node.is_list()) return true;
  error(node, "expected " + std::string(what) + " (a list), found " + node.shown());
  return false;
}

std::vector<InputNode> InputReader::list(const InputNode& node, std::string_view what) {
  if (node.missing() || !expect_list(node, what)) return {};
  return node.items();
}

void InputReader::only_keys(const InputNode& map, const std::vector<std::string>& allowed) {
  for (const InputNode::Entry& e : map.entries()) {
    if (e.key.empty()) {
      error(e.key_node, "expected a key name, found " + e.key_node.shown());
      continue;
    }
    bool known = false;
    for (const auto& a : allowed) known = known || a == e.key;
    if (!known) error(e.key_node, "unknown key '" + e.key + "'; allowed: " + joined(allowed));
  }
}

namespace {

// Whether `value` (the value of `key` in `map`) is there; a missing required key is a problem.
// `kind` (nullptr for a text) is what the key takes, said after the message.
bool present(InputReader& r, const InputNode& map, const InputNode& value, std::string_view key,
             Need need, const char* kind) {
  if (!value.missing()) return true;
  if (need == kRequired)
    r.error(map, value.path(),
            "required key '" + std::string(key) + "' is missing" +
                (kind ? " (" + std::string(kind) + ")" : std::string()));
  return false;
}

}  // namespace

std::optional<std::string> InputReader::text(const InputNode& map, std::string_view key,
                                             Need need) {
  const InputNode v = map[key];
  if (!present(*this, map, v, key, need, nullptr)) return std::nullopt;
  if (!v.is_scalar()) {
    error(v, "expected a single value, found " + v.shown());
    return std::nullopt;
  }
  return v.text();
}

std::optional<double> InputReader::number_at(const InputNode& node, const NumberRange& range) {
  const std::optional<double> v = node.as_number();
  if (!v || !std::isfinite(*v)) {
    error(node, std::string(v ? "expected a finite number, found " : "expected a number, found ") +
                    node.shown());
    return std::nullopt;
  }
  if (*v < range.lower || *v > range.upper) {
    error(node, out_of_range_message(number_text(*v) + (range.unit.empty() ? "" : " " + range.unit),
                                     range_text(range)));
    return std::nullopt;
  }
  return v;
}

std::optional<double> InputReader::number(const InputNode& map, std::string_view key, Need need,
                                          const NumberRange& range) {
  const InputNode v = map[key];
  if (!present(*this, map, v, key, need, "a number")) return std::nullopt;
  return number_at(v, range);
}

std::optional<std::int64_t> InputReader::integer(const InputNode& map, std::string_view key,
                                                 Need need, std::int64_t lower,
                                                 std::int64_t upper) {
  const InputNode v = map[key];
  if (!present(*this, map, v, key, need, "an integer")) return std::nullopt;
  const std::optional<std::int64_t> n = v.as_integer();
  if (!n) {
    error(v, "expected an integer, found " + v.shown());
    return std::nullopt;
  }
  if (*n < lower || *n > upper) {
    std::string allowed;
    if (lower != std::numeric_limits<std::int64_t>::min() &&
        upper != std::numeric_limits<std::int64_t>::max())
      allowed = std::to_string(lower) + " to " + std::to_string(upper);
    else if (lower != std::numeric_limits<std::int64_t>::min())
      allowed = ">= " + std::to_string(lower);
    else
      allowed = "<= " + std::to_string(upper);
    error(v, out_of_range_message(std::to_string(*n), allowed));
    return std::nullopt;
  }
  return n;
}

std::optional<bool> InputReader::boolean(const InputNode& map, std::string_view key, Need need) {
  const InputNode v = map[key];
  if (!present(*this, map, v, key, need, "true or false")) return std::nullopt;
  const std::optional<bool> b = v.as_boolean();
  if (!b) error(v, "expected true or false, found " + v.shown());
  return b;
}

std::optional<std::string> InputReader::choice(const InputNode& map, std::string_view key,
                                               Need need, const std::vector<std::string>& allowed,
                                               std::string_view what) {
  const InputNode v = map[key];
  if (!present(*this, map, v, key, need, nullptr)) return std::nullopt;
  if (!v.is_scalar()) {
    error(v, "expected one of " + joined(allowed) + ", found " + v.shown());
    return std::nullopt;
  }
  for (const auto& a : allowed)
    if (a == v.text()) return v.text();
  error(v, "unknown " + std::string(what.empty() ? key : what) + " '" + v.text() +
               "'; allowed: " + joined(allowed));
  return std::nullopt;
}

std::optional<std::vector<double>> InputReader::numbers(const InputNode& node, std::size_t count) {
  if (!node.is_list() || node.size() != count) {
    error(node, "expected a list of " + std::to_string(count) + " numbers, found " + node.shown());
    return std::nullopt;
  }
  std::vector<double> out;
  bool all = true;
  for (const InputNode& item : node.items()) {
    const std::optional<double> v = number_at(item);
    all = all && v.has_value();
    out.push_back(v.value_or(0.0));
  }
  if (!all) return std::nullopt;
  return out;
}

std::vector<std::string> InputReader::names(const InputNode& node) {
  std::vector<std::string> out;
  if (node.is_scalar()) {
    out.push_back(node.text());
  } else if (node.is_list()) {
    for (const InputNode& item : node.items()) {
      if (item.is_scalar())
        out.push_back(item.text());
      else
        error(item, "expected a name, found " + item.shown());
    }
  } else {
    error(node, "expected a name or a list of names, found " + node.shown());
  }
  return out;
}

std::string InputReader::number_text(double value) {
  std::ostringstream s;
  s.precision(6);
  s << value;
  return s.str();
}

std::string InputReader::joined(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

std::string InputReader::range_text(const NumberRange& range) {
  const bool has_lower = std::isfinite(range.lower);
  const bool has_upper = std::isfinite(range.upper);
  const std::string unit = range.unit.empty() ? "" : " " + range.unit;
  if (has_lower && has_upper)
    return "[" + number_text(range.lower) + ", " + number_text(range.upper) + "]" + unit;
  if (has_lower) return ">= " + number_text(range.lower) + unit;
  if (has_upper) return "<= " + number_text(range.upper) + unit;
  return "any finite number";
}

}  // namespace simtune
