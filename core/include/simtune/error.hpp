#pragma once
// Errors with context. Exceptions are used at boundaries (spec, plugin load, model load); the
// episode loop uses status values instead.
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "simtune/export.hpp"

namespace simtune {

// Where a value came from: a file and a 1-based line and column (0 when unknown).
struct SourceMark {
  SourceMark() = default;
  SourceMark(std::string file_, int line_, int column_)
      : file(std::move(file_)), line(line_), column(column_) {}
  std::string file;
  int line = 0;
  int column = 0;
  [[nodiscard]] SIMTUNE_API std::string str() const;  // "file:line:column" or "" when unknown
};

// One problem found in user input: where, which key, what was found, what is allowed.
struct Diagnostic {
  Diagnostic() = default;
  Diagnostic(SourceMark mark_, std::string key_path_, std::string message_)
      : mark(std::move(mark_)), key_path(std::move(key_path_)), message(std::move(message_)) {}
  SourceMark mark;
  std::string key_path;  // e.g. "study[1].candidate.search.tau_p"
  std::string message;   // what is wrong, including the value found and what is allowed
  [[nodiscard]] SIMTUNE_API std::string str() const;
};

// Many diagnostics at once: validation reports every error, not just the first.
class SIMTUNE_API InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<Diagnostic> diagnostics);
  ~InputError() override;
  [[nodiscard]] const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

// Thrown by a plugin's constructor when a parameter combination is invalid (e.g. kp_min > kp_max).
// The core adds the parameter's source mark and key path.
class SIMTUNE_API ParameterError : public std::runtime_error {
 public:
  ParameterError(std::string key, const std::string& message);
  ~ParameterError() override;
  [[nodiscard]] const std::string& key() const { return key_; }

 private:
  std::string key_;
};

// A runtime failure of a plugin or an experiment that is not the user's input (e.g. Ziegler-Nichols
// found no sustained oscillation). The message says why and what to change.
class SIMTUNE_API RuntimeFailure : public std::runtime_error {
 public:
  explicit RuntimeFailure(const std::string& message);
  ~RuntimeFailure() override;
};

}  // namespace simtune
