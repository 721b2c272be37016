#include "plugin/plugin_argument.hpp"

#include <charconv>
#include <cstdlib>
#include <sstream>

namespace simtune {
namespace {

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, separator)) out.push_back(item);
  return out;
}

bool read_real(const std::string& text, double& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size();
}

bool read_integer(const std::string& text, std::int64_t& out) {
  const auto* last = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), last, out);
  return !text.empty() && ec == std::errc() && ptr == last;
}

// Empty string when the text was read into `value`, else what was expected.
std::string read_value(const ParamSpec& spec, const std::string& text, Value& value) {
  switch (spec.type) {
    case ParamType::kReal: {
      double v = 0;
      if (!read_real(text, v)) return "a number";
      value = v;
      return {};
    }
    case ParamType::kInteger: {
      std::int64_t v = 0;
      if (!read_integer(text, v)) return "an integer";
      value = v;
      return {};
    }
    case ParamType::kBool:
      if (text != "true" && text != "false") return "true or false";
      value = text == "true";
      return {};
    case ParamType::kRealList: {
      std::vector<double> list;
      for (const auto& item : split(text, ';')) {
        double v = 0;
        if (!read_real(item, v)) return "numbers separated by ';'";
        list.push_back(v);
      }
      value = list;
      return {};
    }
    case ParamType::kStringList:
      value = split(text, ';');
      return {};
    case ParamType::kString:
    case ParamType::kEnum:
    case ParamType::kPath:
      value = text;
      return {};
  }
  return "a value";
}

}  // namespace

PluginArgument parse_plugin_argument(const std::string& text, const std::string& origin) {
  PluginArgument arg;
  arg.text = text;
  const auto colon = text.find(':');
  arg.plugin = text.substr(0, colon);
  if (arg.plugin.empty())
    throw InputError({{{}, origin, "'" + text + "': expected NAME or NAME:key=value,..."}});
  if (colon == std::string::npos) return arg;
  std::vector<Diagnostic> problems;
  for (const auto& item : split(text.substr(colon + 1), ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      problems.push_back({{}, origin, "'" + item + "' in '" + text + "': expected key=value"});
      continue;
    }
    arg.settings.emplace_back(item.substr(0, eq), item.substr(eq + 1));
  }
  if (!problems.empty()) throw InputError(problems);
  return arg;
}

Parameters parameters_from_settings(
    const Schema& schema, const std::vector<std::pair<std::string, std::string>>& settings,
    const std::string& origin) {
  std::vector<Diagnostic> problems;
  Parameters given;
  for (const auto& [key, text] : settings) {
    const ParamSpec* spec = schema.find(key);
    if (!spec) {
      given.set(key, text);  // complete() reports it with the known keys
      continue;
    }
    Value value;
    const std::string expected = read_value(*spec, text, value);
    if (!expected.empty()) {
      problems.push_back({{}, origin + "." + key, "'" + text + "' is not " + expected});
      continue;
    }
    given.set(key, value);
  }
  try {
    Parameters out = complete(schema, given, origin + ".");
    if (problems.empty()) return out;
  } catch (const InputError& e) {
    for (const auto& d : e.diagnostics()) problems.push_back(d);
  }
  throw InputError(problems);
}

}  // namespace simtune
