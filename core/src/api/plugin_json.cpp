#include "api/plugin_json.hpp"

#include "params/params_json.hpp"
#include "simtune/optimizer.hpp"

namespace simtune {

nlohmann::json plugins_json(const Registry& registry) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : registry.plugins())
    out.push_back({{"name", r.name},
                   {"kind", kind_name(r.kind)},
                   {"version", r.version},
                   {"summary", r.summary},
                   {"library", r.library}});
  return out;
}

nlohmann::json describe_problem(const Registry& registry, const PluginRecord& record,
                                const PluginArgument& arg) {
  if (record.kind != plugin_detail::kind_of<Problem>()) return nullptr;
  const Parameters params = parameters_from_settings(record.schema, arg.settings, arg.plugin);
  auto problem = registry.create<Problem>(record, params);
  nlohmann::json dims = nlohmann::json::array();
  for (const auto& d : problem->space().dimensions())
    dims.push_back({{"name", d.name},
                    {"lower", d.lower},
                    {"upper", d.upper},
                    {"scale", d.log ? "log" : "linear"}});
  nlohmann::json out = {{"parameters", to_json(params)}, {"dimensions", dims}};
  const auto minimum = problem->known_minimum();
  out["known_minimum"] = minimum ? nlohmann::json(*minimum) : nlohmann::json(nullptr);
  return out;
}

nlohmann::json describe_record_json(const PluginRecord& r, const nlohmann::json& problem) {
  nlohmann::json params = nlohmann::json::array();
  for (const auto& p : r.schema.params()) {
    nlohmann::json j = {{"name", p.name},
                        {"type", to_string(p.type)},
                        {"default", to_json(p.default_value)},
                        {"required", p.required()},
                        {"unit", p.unit},
                        {"doc", p.doc},
                        {"tunable", p.tunable},
                        {"scale", p.scale == Scale::kLog ? "log" : "linear"}};
    if (p.min) j["min"] = *p.min;
    if (p.max) j["max"] = *p.max;
    if (!p.allowed.empty()) j["allowed"] = p.allowed;
    if (!p.relative_to.empty()) j["relative_to"] = p.relative_to;
    if (!p.seeded_by.empty()) j["seeded_by"] = p.seeded_by;
    params.push_back(j);
  }
  nlohmann::json out = {{"name", r.name},       {"kind", kind_name(r.kind)},
                        {"version", r.version}, {"summary", r.summary},
                        {"library", r.library}, {"parameters", params}};
  if (!problem.is_null()) out["problem"] = problem;
  return out;
}

nlohmann::json describe_json(const Registry& registry, const std::string& name) {
  const PluginArgument arg = parse_plugin_argument(name, "describe");
  const PluginRecord* r = registry.find_any(arg.plugin);
  if (!r) {
    std::string available;
    for (const auto& p : registry.plugins()) available += (available.empty() ? "" : ", ") + p.name;
    throw InputError({{{}, "", "no plugin named '" + arg.plugin + "'; available: " + available}});
  }
  if (!arg.settings.empty() && r->kind != plugin_detail::kind_of<Problem>())
    throw InputError(
        {{{},
          "",
          "parameters after the name (" + name + ") are read only for Problem plugins; " + r->name +
              " is of kind " + kind_name(r->kind)}});
  nlohmann::json problem;
  try {
    problem = describe_problem(registry, *r, arg);
  } catch (const ParameterError& e) {
    throw InputError({{{}, e.key(), name + ": " + e.what()}});
  }
  return describe_record_json(*r, problem);
}

}  // namespace simtune
