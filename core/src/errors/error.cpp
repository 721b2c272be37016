#include "simtune/error.hpp"

#include <sstream>

namespace simtune {

std::string SourceMark::str() const {
  if (file.empty() && line == 0) return {};
  std::ostringstream out;
  out << (file.empty() ? "<input>" : file);
  if (line > 0) out << ':' << line << ':' << column;
  return out.str();
}

std::string Diagnostic::str() const {
  std::string out = mark.str();
  if (!out.empty()) out += ": ";
  if (!key_path.empty()) out += key_path + ": ";
  return out + message;
}

namespace {
std::string join_diagnostics(const std::vector<Diagnostic>& diagnostics) {
  std::string out;
  for (const auto& d : diagnostics) {
    if (!out.empty()) out += '\n';
    out += d.str();
  }
  return out;
}
}  // namespace

InputError::InputError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(join_diagnostics(diagnostics)), diagnostics_(std::move(diagnostics)) {}
InputError::~InputError() = default;

ParameterError::ParameterError(std::string key, const std::string& message)
    : std::runtime_error(message), key_(std::move(key)) {}
ParameterError::~ParameterError() = default;

RuntimeFailure::RuntimeFailure(const std::string& message) : std::runtime_error(message) {}
RuntimeFailure::~RuntimeFailure() = default;

}  // namespace simtune
