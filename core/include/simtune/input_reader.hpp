#pragma once
// The diagnosing YAML reader: the one simtune reads its specs, suites and the plant's scenarios
// with, offered to plugins for their own data files. It reads a file the way read_yaml_input()
// does (a regular file under the size limit; duplicate keys, syntax errors and deep nesting
// refused with their lines), then lets a plugin walk the document and collect every problem of
// one pass, each with its file, line, column and key path, before it throws them together:
//
//   simtune::InputReader r("gain table");
//   const simtune::InputNode root = r.load(path);
//   r.only_keys(root, {"table_version", "rows"});
//   const double version = r.number(root, "table_version", simtune::kRequired).value_or(0);
//   for (const simtune::InputNode& row : r.list(root["rows"], "a list of rows")) { ... }
//   r.throw_if_problems();  // one InputError with every problem, in the order found
//
// No yaml-cpp type appears here: a plugin neither links yaml-cpp nor depends on its version.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "simtune/error.hpp"
#include "simtune/export.hpp"

namespace simtune {

// One node of a YAML document, read-only, with its place: its file, line and column and its key
// path from the document's root ("base.segments[2].type"; "" for the root). A key that is not
// in a map gives a missing node that keeps the path it would have and the map's place, so that
// "required key 'x' is missing" can point at the map.
class SIMTUNE_API InputNode {
 public:
  enum class Kind { kMissing, kNull, kScalar, kList, kMap };
  struct Entry;

  InputNode();  // a missing node with no place
  ~InputNode();
  InputNode(const InputNode&);
  InputNode& operator=(const InputNode&);
  InputNode(InputNode&&) noexcept;
  InputNode& operator=(InputNode&&) noexcept;

  [[nodiscard]] Kind kind() const;
  [[nodiscard]] bool missing() const { return kind() == Kind::kMissing; }
  [[nodiscard]] bool is_null() const { return kind() == Kind::kNull; }
  [[nodiscard]] bool is_scalar() const { return kind() == Kind::kScalar; }
  [[nodiscard]] bool is_list() const { return kind() == Kind::kList; }
  [[nodiscard]] bool is_map() const { return kind() == Kind::kMap; }

  [[nodiscard]] const std::string& path() const;
  [[nodiscard]] SourceMark mark() const;
  // A scalar's text as written (without quotes); "" for anything else.
  [[nodiscard]] const std::string& text() const;
  // The node as messages show it: 'text' for a scalar, flow style ([1, 2], {a: 1}) for a list or
  // a map, null, or "nothing" for a missing node.
  [[nodiscard]] std::string shown() const;

  // Entries of a map or a list; 0 for anything else.
  [[nodiscard]] std::size_t size() const;
  // The value of `key` when this is a map holding it, else a missing node.
  [[nodiscard]] InputNode operator[](std::string_view key) const;
  // Item `index` when this is a list longer than that, else a missing node.
  [[nodiscard]] InputNode operator[](std::size_t index) const;
  // A map's entries in the file's order; empty for anything else.
  [[nodiscard]] std::vector<Entry> entries() const;
  // A list's items in order; empty for anything else.
  [[nodiscard]] std::vector<InputNode> items() const;

  // A scalar read as a number (YAML's notations, .inf and .nan included), an integer (no
  // fraction, in range of int64) or a boolean (true/false, yes/no, on/off); nullopt when it is
  // not one.
  [[nodiscard]] std::optional<double> as_number() const;
  [[nodiscard]] std::optional<std::int64_t> as_integer() const;
  [[nodiscard]] std::optional<bool> as_boolean() const;

  struct State;  // defined by the core; holds the parsed document alive

 private:
  explicit InputNode(std::shared_ptr<const State> state);
  std::shared_ptr<const State> state_;
  friend struct InputNodeAccess;
};

// One entry of a map: its key as text ("" when the key is itself a list or a map, which simtune's
// inputs never use), the key's own node (for its place) and the value.
struct InputNode::Entry {
  std::string key;
  InputNode key_node;
  InputNode value;
};

enum class Need { kOptional, kRequired };
inline constexpr Need kOptional = Need::kOptional;
inline constexpr Need kRequired = Need::kRequired;

// A closed interval of allowed values, with the unit messages give after a number.
struct NumberRange {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  std::string unit;  // "s", "rad", "m/s^2", ... or ""
};

// Walks one input file and collects its problems. Each accessor returns nullopt (or an empty
// list) after it recorded a problem, so that a caller goes on and every problem of the file is
// reported at once.
class SIMTUNE_API InputReader {
 public:
  // `what` names the kind of file in messages ("scenario", "gain table", ...).
  explicit InputReader(std::string what);
  ~InputReader();
  InputReader(const InputReader&) = delete;
  InputReader& operator=(const InputReader&) = delete;

  // Reads and parses a YAML file (read_yaml_input()'s checks); a file that cannot be read as
  // YAML throws InputError at once, since nothing can be walked. Returns the document's root.
  InputNode load(const std::string& path);
  // The same for a text already in memory; `file` names it in diagnostics.
  InputNode parse(const std::string& text, const std::string& file);

  // Records a problem at `at` (its mark; its key path unless `key_path` is given).
  void error(const InputNode& at, const std::string& message);
  void error(const InputNode& at, const std::string& key_path, const std::string& message);
  // Records a problem found some other way (a check across several nodes, a referenced file).
  void add(Diagnostic problem);

  // True when `node` is a map; else records "expected <what> (a map), found ..." and returns
  // false. The same for a list; list() returns its items, or none after a problem (a missing
  // node is no problem for list(): it has no items).
  bool expect_map(const InputNode& node, std::string_view what);
  bool expect_list(const InputNode& node, std::string_view what);
  std::vector<InputNode> list(const InputNode& node, std::string_view what);
  // Records every key of `map` not in `allowed` ("unknown key 'k'; allowed: a, b") and every key
  // that is not a name. A node that is not a map is left to expect_map().
  void only_keys(const InputNode& map, const std::vector<std::string>& allowed);

  // The value of `key` in `map`. Missing: nullopt, and a problem when required. Present but of
  // the wrong type or out of range: nullopt and a problem naming the value found and what is
  // allowed.
  std::optional<std::string> text(const InputNode& map, std::string_view key, Need need);
  std::optional<double> number(const InputNode& map, std::string_view key, Need need,
                               const NumberRange& range = {});
  std::optional<std::int64_t> integer(
      const InputNode& map, std::string_view key, Need need,
      std::int64_t lower = std::numeric_limits<std::int64_t>::min(),
      std::int64_t upper = std::numeric_limits<std::int64_t>::max());
  std::optional<bool> boolean(const InputNode& map, std::string_view key, Need need);
  // A text that must be one of `allowed`; `what` names it in messages ("unknown segment type
  // 'jump'; allowed: ..."), the key's name when empty.
  std::optional<std::string> choice(const InputNode& map, std::string_view key, Need need,
                                    const std::vector<std::string>& allowed,
                                    std::string_view what = {});
  // A node as a number in range (for list items and map values read by the caller).
  std::optional<double> number_at(const InputNode& node, const NumberRange& range = {});
  // A list of exactly `count` numbers ([x, y, z]); nullopt and a problem otherwise.
  std::optional<std::vector<double>> numbers(const InputNode& node, std::size_t count);
  // One name or a list of names.
  std::vector<std::string> names(const InputNode& node);

  [[nodiscard]] const std::string& what() const;
  [[nodiscard]] const std::vector<Diagnostic>& problems() const;
  [[nodiscard]] bool ok() const { return problems().empty(); }
  // Throws InputError with every problem recorded; returns when there is none.
  void throw_if_problems() const;

  // How messages write a number (up to 6 significant digits: 0.0025, 1e+06) and a list of names.
  static std::string number_text(double value);
  static std::string joined(const std::vector<std::string>& words);
  // What a range allows, as messages say it: "[0, 1] s", ">= 1", "<= 5 rad".
  static std::string range_text(const NumberRange& range);

 protected:
  // The problems recorded so far, for a reader of one file kind built on this one.
  std::vector<Diagnostic>& recorded();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace simtune
