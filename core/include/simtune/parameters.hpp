#pragma once
// Parameter schemas and validated parameter sets.
//
// A plugin describes its parameters with a Schema (name, type, default, unit, bounds, allowed
// values, one-line doc, tunable or not). The core validates user input against it, reports every
// error at once with its key path, fills defaults, and hands the plugin a Parameters object whose
// values are guaranteed to have the declared types and to lie inside the declared bounds.
// Nested YAML maps are addressed with dotted names: "tuning.method" is `tuning: {method: ...}`.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "simtune/error.hpp"
#include "simtune/export.hpp"

namespace simtune {

enum class ParamType {
  kReal,        // double
  kInteger,     // std::int64_t
  kBool,        // bool
  kString,      // free text
  kEnum,        // one of `allowed`
  kPath,        // a file path; relative paths are resolved against the spec file's folder
  kRealList,    // list of doubles; a single number is accepted and broadcast by the plugin
  kStringList,  // list of strings
};
SIMTUNE_API const char* to_string(ParamType type);

enum class Scale { kLinear, kLog };

using Value = std::variant<std::monostate, bool, std::int64_t, double, std::string,
                           std::vector<double>, std::vector<std::string>>;
SIMTUNE_API std::string to_string(const Value& value);  // YAML-like rendering for messages

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kReal;
  Value default_value;        // monostate: required
  std::string unit;           // SI unit ("N*m/rad", "s", ""), shown by `simtune describe`
  std::string doc;            // one line
  std::optional<double> min;  // inclusive bounds for numbers (each element for lists)
  std::optional<double> max;
  std::vector<std::string> allowed;  // for kEnum (and optional for kString)
  bool tunable = false;              // may appear in a `search:` block
  Scale scale = Scale::kLinear;      // suggested scale when tuned
  // Description only: the linear gain ("kp", "ki", "kd") this parameter is a multiple of when its
  // plugin reads it relative to the seeded gains (nonlinear_pid's `relative: true`); printed by
  // `simtune describe` and checked to be one of those names, otherwise not acted on by the core
  // (seeding is `seeded_by`).
  std::string relative_to;
  // The linear gain ("kp", "ki" or "kd") that a tune stage writes into this parameter when the
  // candidate replaces a controller exposing linear gains (ExposesLinearGains); empty = none.
  std::string seeded_by;

  // Fluent setters so schemas read like tables.
  ParamSpec& with_unit(std::string u) {
    unit = std::move(u);
    return *this;
  }
  ParamSpec& with_bounds(std::optional<double> lo, std::optional<double> hi) {
    min = lo;
    max = hi;
    return *this;
  }
  ParamSpec& with_allowed(std::vector<std::string> values) {
    allowed = std::move(values);
    return *this;
  }
  ParamSpec& make_tunable(Scale s = Scale::kLinear) {
    tunable = true;
    scale = s;
    return *this;
  }
  ParamSpec& with_seeded_by(std::string gain) {
    seeded_by = std::move(gain);
    return *this;
  }
  ParamSpec& with_relative_to(std::string gain) {
    relative_to = std::move(gain);
    return *this;
  }
  [[nodiscard]] bool required() const {
    return std::holds_alternative<std::monostate>(default_value);
  }
};

// Each builder adds one parameter; a name declared twice throws std::logic_error("duplicate
// parameter 'name'"), which the loader reports as the schema's failure.
class SIMTUNE_API Schema {
 public:
  ParamSpec& real(std::string name, std::optional<double> def, std::string doc);
  ParamSpec& integer(std::string name, std::optional<std::int64_t> def, std::string doc);
  ParamSpec& boolean(std::string name, bool def, std::string doc);
  ParamSpec& string(std::string name, std::optional<std::string> def, std::string doc);
  ParamSpec& choice(std::string name, std::string def, std::vector<std::string> allowed,
                    std::string doc);
  ParamSpec& path(std::string name, std::optional<std::string> def, std::string doc);
  ParamSpec& real_list(std::string name, std::optional<std::vector<double>> def, std::string doc);
  ParamSpec& string_list(std::string name, std::optional<std::vector<std::string>> def,
                         std::string doc);

  [[nodiscard]] const std::vector<ParamSpec>& params() const { return params_; }
  [[nodiscard]] const ParamSpec* find(const std::string& name) const;

 private:
  ParamSpec& add(ParamSpec spec);
  std::vector<ParamSpec> params_;
};

// A validated set of parameters: every schema entry has a value of the declared type.
class SIMTUNE_API Parameters {
 public:
  struct Entry {
    Value value;
    SourceMark mark;  // where the user wrote it (empty when it is a default)
    bool defaulted = false;
  };

  void set(const std::string& name, Value value, SourceMark mark = {}, bool defaulted = false);
  [[nodiscard]] bool has(const std::string& name) const;
  [[nodiscard]] const Entry& entry(const std::string& name) const;  // throws ParameterError

  [[nodiscard]] double real(const std::string& name) const;
  [[nodiscard]] std::int64_t integer(const std::string& name) const;
  [[nodiscard]] bool boolean(const std::string& name) const;
  [[nodiscard]] const std::string& string(const std::string& name) const;  // also enum and path
  [[nodiscard]] const std::vector<double>& reals(const std::string& name) const;
  [[nodiscard]] const std::vector<std::string>& strings(const std::string& name) const;
  // A real list read per channel: n values, or one value broadcast to n. Throws ParameterError
  // naming the key if the list has another length.
  [[nodiscard]] std::vector<double> reals_for(const std::string& name, std::size_t n) const;

  [[nodiscard]] const std::map<std::string, Entry>& entries() const { return entries_; }

 private:
  std::map<std::string, Entry> entries_;
};

// Checks a value against a spec; returns an empty string when valid, else why not (mentions the
// value found and what is allowed). Used by the spec loader and when a tuner sets tunables.
SIMTUNE_API std::string check_value(const ParamSpec& spec, const Value& value);

// Fills defaults and checks every value and required key; throws InputError with all problems.
SIMTUNE_API Parameters complete(const Schema& schema, Parameters given,
                                const std::string& key_prefix = "");

}  // namespace simtune
