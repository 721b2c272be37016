#include "params/params_json.hpp"

namespace simtune {

nlohmann::json to_json(const Value& value) {
  struct Visitor {
    nlohmann::json operator()(std::monostate) const { return nullptr; }
    nlohmann::json operator()(bool b) const { return b; }
    nlohmann::json operator()(std::int64_t i) const { return i; }
    nlohmann::json operator()(double d) const { return d; }
    nlohmann::json operator()(const std::string& s) const { return s; }
    nlohmann::json operator()(const std::vector<double>& v) const { return v; }
    nlohmann::json operator()(const std::vector<std::string>& v) const { return v; }
  };
  return std::visit(Visitor{}, value);
}

nlohmann::json to_json(const Parameters& params) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [name, e] : params.entries()) out[name] = to_json(e.value);
  return out;
}

Parameters parameters_from_json(const nlohmann::json& object, const Schema& schema,
                                const std::string& origin, const std::string& key_prefix) {
  std::vector<Diagnostic> problems;
  Parameters given;
  const SourceMark mark{origin, 0, 0};
  if (!object.is_object()) throw InputError({{mark, key_prefix, "expected a JSON object"}});
  for (const auto& [name, v] : object.items()) {
    const ParamSpec* spec = schema.find(name);
    if (!spec) {
      problems.push_back({mark, key_prefix + name, "unknown parameter"});
      continue;
    }
    Value value;
    try {
      switch (spec->type) {
        case ParamType::kReal:
          value = v.get<double>();
          break;
        case ParamType::kInteger:
          value = v.get<std::int64_t>();
          break;
        case ParamType::kBool:
          value = v.get<bool>();
          break;
        case ParamType::kString:
        case ParamType::kEnum:
        case ParamType::kPath:
          value = v.get<std::string>();
          break;
        case ParamType::kRealList:
          if (v.is_number())
            value = std::vector<double>{v.get<double>()};
          else
            value = v.get<std::vector<double>>();
          break;
        case ParamType::kStringList:
          value = v.get<std::vector<std::string>>();
          break;
      }
    } catch (const nlohmann::json::exception&) {
      problems.push_back(
          {mark, key_prefix + name,
           std::string("expected ") + to_string(spec->type) + ", found " + v.dump()});
      continue;
    }
    if (v.is_null() && !spec->required()) continue;
    given.set(name, std::move(value), mark);
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  try {
    return complete(schema, std::move(given), key_prefix);
  } catch (const InputError& e) {
    // Values out of bounds, missing required keys: located in the file they came from.
    std::vector<Diagnostic> located = e.diagnostics();
    for (auto& d : located)
      if (d.mark.file.empty()) d.mark = mark;
    throw InputError(std::move(located));
  }
}

}  // namespace simtune
