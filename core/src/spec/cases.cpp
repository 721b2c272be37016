#include "spec/cases.hpp"

#include "spec/spec.hpp"
#include "spec/spec_reader.hpp"

namespace simtune {

namespace fs = std::filesystem;

namespace {

std::string prefixed(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

}  // namespace

std::string flow_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

void flatten_yaml(const YAML::Node& node, const std::string& prefix,
                  std::vector<std::pair<std::string, YAML::Node>>& out) {
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = prefix + it->first.Scalar();
    if (it->second.IsMap())
      flatten_yaml(it->second, key + ".", out);
    else
      out.emplace_back(key, it->second);
  }
}

void override_parameter(std::vector<std::pair<std::string, YAML::Node>>& raw,
                        const std::string& key, const YAML::Node& value) {
  for (auto& [k, v] : raw)
    if (k == key) {
      v.reset(value);
      return;
    }
  raw.emplace_back(key, value);
}

std::string case_value_text(const YAML::Node& n) {
  if (n.IsScalar()) {
    const std::string s = n.Scalar();
    if (s.find('/') != std::string::npos || (s.size() > 5 && s.substr(s.size() - 5) == ".yaml"))
      return fs::path(s).stem().string();
    return s;
  }
  return flow_text(n);
}

std::vector<CaseSpec> read_cases(SpecReader& r, const YAML::Node& root, const std::string& path) {
  const std::string& file = r.file();
  std::vector<CaseSpec> cases;
  const fs::path dir = fs::absolute(fs::path(file)).lexically_normal().parent_path();
  if (const YAML::Node grid = root["grid"]; grid.IsDefined()) {
    if (!grid.IsMap()) {
      r.error(grid, prefixed(path, "grid"), "expected a map of parameter: [values]");
    } else {
      std::vector<std::pair<std::string, YAML::Node>> axes;
      flatten_yaml(grid, "", axes);
      std::vector<CaseSpec> combos(1);
      for (const auto& [key, values] : axes) {
        if (!values.IsSequence() || values.size() == 0) {
          r.error(values, prefixed(path, "grid." + key),
                  "expected a non-empty list of values, found " + flow_text(values));
          continue;
        }
        std::vector<CaseSpec> next;
        for (const auto& c : combos)
          for (std::size_t i = 0; i < values.size(); ++i) {
            CaseSpec n = c;
            n.name += (n.name.empty() ? "" : ",") + key + "=" + case_value_text(values[i]);
            n.mark = mark_of(values[i], file);
            n.overrides.emplace_back(key, values[i]);
            next.push_back(std::move(n));
          }
        combos = std::move(next);
      }
      for (auto& c : combos)
        if (!c.overrides.empty()) cases.push_back(std::move(c));
    }
  }
  if (const YAML::Node list = root["cases"]; list.IsDefined()) {
    if (!list.IsSequence()) {
      r.error(list, prefixed(path, "cases"), "expected a list of {name, plant: {...}}");
    } else {
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string cpath = prefixed(path, "cases[" + std::to_string(i) + "]");
        CaseSpec c;
        c.mark = mark_of(list[i], file);
        if (!list[i].IsMap() || !list[i]["name"].IsDefined() || !list[i]["name"].IsScalar()) {
          r.add({c.mark, cpath, "expected {name: ..., plant: {parameter: value}}"});
          continue;
        }
        r.check_keys(list[i], cpath, {"name", "plant", "controller"});
        c.name = list[i]["name"].Scalar();
        // A case's name keys its journal rows, results and seeds; "" is the key of what is not
        // a case (a tune candidate's aggregate, a compare stage's plain episode).
        if (c.name.empty())
          r.error(list[i]["name"], cpath + ".name",
                  "a case's name is empty; every case needs a name of its own (it keys the "
                  "case's results and episode seeds)");
        if (list[i]["plant"].IsDefined()) {
          if (!list[i]["plant"].IsMap())
            r.expect_map(list[i]["plant"], cpath + ".plant", "the case's plant parameters");
          else
            flatten_yaml(list[i]["plant"], "", c.overrides);
        }
        if (const YAML::Node belief = list[i]["controller"]; belief.IsDefined()) {
          if (!belief.IsMap()) {
            r.expect_map(belief, cpath + ".controller", "the case's controller parameters");
          } else {
            std::vector<std::pair<std::string, YAML::Node>> flat;
            flatten_yaml(belief, "", flat);
            for (auto& [key, value] : flat)
              c.controller_overrides.push_back(
                  {key, value, mark_of(value, file), cpath + ".controller." + key, dir});
          }
        }
        cases.push_back(std::move(c));
      }
    }
  }
  for (auto& c : cases) c.dir = dir;
  // Case names key the journal and the results: two cases of one name would overwrite each other.
  for (std::size_t i = 0; i < cases.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (cases[j].name == cases[i].name) {
        r.add({cases[i].mark, prefixed(path, "cases"),
               "duplicate case name '" + cases[i].name + "' (first at line " +
                   std::to_string(cases[j].mark.line) + "); every case needs its own name"});
        break;
      }
  return cases;
}

}  // namespace simtune
