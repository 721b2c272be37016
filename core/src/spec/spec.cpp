#include "spec/spec.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "errors/number_text.hpp"
#include "params/params_json.hpp"
#include "simtune/input.hpp"
#include "spec/file_names.hpp"
#include "spec/spec_reader.hpp"
#include "spec/stage_kind.hpp"
#include "spec/stage_readers.hpp"

namespace simtune {

namespace fs = std::filesystem;

const PluginRecord& ComponentSpec::plugin_record() const {
  if (!record)
    throw std::logic_error(key_path + " (plugin '" + plugin +
                           "') is used before validate_spec found its plugin");
  return *record;
}

const char* StageSpec::kind_name() const { return kind ? kind->name : "?"; }

const char* to_string(Aggregate a) {
  switch (a) {
    case Aggregate::kNone:
      return "none";
    case Aggregate::kMean:
      return "mean";
    case Aggregate::kMax:
      return "max";
    case Aggregate::kCvar:
      return "cvar";
  }
  return "?";
}

SourceMark mark_of(const YAML::Node& node, const std::string& file) {
  const YAML::Mark m = node.Mark();
  if (m.line < 0) return SourceMark{file, 0, 0};
  return SourceMark{file, m.line + 1, m.column + 1};
}

std::string fnv1a_hex(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  std::ostringstream out;
  out << std::hex;
  out.width(16);
  out.fill('0');
  out << h;
  return out.str();
}

namespace {

// A value as messages show it, and a list of names: InputNode's and InputReader's way.
std::string render(const YAML::Node& node) { return input_node(node, "", "").shown(); }

std::string join(const std::vector<std::string>& items) { return InputReader::joined(items); }

// One source of cases for a stage: a suite file (its cases and seeds; its plant must be the
// spec's plant plugin, whose parameters the cases override), `{suite: FILE, only: [names]}` for
// some of a suite's cases, or an inline block in the suite format (`grid:`, `cases:`, `seeds:`).
std::vector<PlantCase> read_case_source(SpecReader& r, const YAML::Node& node,
                                        const std::string& path, const Spec& spec,
                                        const std::string& role, StageSpec& st) {
  std::vector<Diagnostic>& problems = r.problems;
  std::vector<CaseSpec> cases;
  std::int64_t seeds = 1;
  YAML::Node suite_node;  // a default Node is defined (null): `from_suite` says whether it is set
  bool from_suite = false;
  if (node.IsScalar()) {
    suite_node = node;
    from_suite = true;
  } else if (node.IsMap() && node["suite"].IsDefined()) {
    r.check_keys(node, path, {"suite", "only"});
    suite_node = node["suite"];
    from_suite = true;
  } else if (node.IsMap()) {
    r.check_keys(node, path, {"grid", "cases", "seeds"});
    cases = read_cases(r, node, path);
    seeds = r.seeds(node, path);
    if (cases.empty() && !node["grid"].IsDefined() && !node["cases"].IsDefined())
      r.error(node, path, "an inline case block needs 'grid:' or 'cases:' (the suite format)");
  } else {
    r.error(node, path,
            "expected a suite file, {suite: FILE, only: [case names]} or an inline block with "
            "grid:/cases:/seeds:, found " +
                render(node));
    return {};
  }
  if (from_suite) {
    if (!suite_node.IsScalar()) {
      r.error(suite_node, path, "expected a suite file name, found " + render(suite_node));
      return {};
    }
    fs::path file = suite_node.Scalar();
    if (file.is_relative()) file = (spec.dir / file).lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
      r.error(suite_node, path,
              "suite file not found: " + file.string() +
                  " (relative paths are resolved against the spec file's folder)");
      return {};
    }
    try {
      SpecReader sr(file.string(), "suite");
      const std::string text = read_input_file(file.string(), "suite");
      st.case_files.emplace_back(file.string(), fnv1a_hex(text));
      const YAML::Node root = yaml_node(parse_yaml_tree(text, file.string()));
      if (!root.IsMap() || !root["suite_version"].IsDefined()) {
        r.error(suite_node, path, file.string() + " is not a suite (no suite_version)");
        return {};
      }
      const YAML::Node plant = root["plant"];
      if (plant.IsMap() && plant["plugin"].IsDefined() && !spec.plant.plugin.empty() &&
          plant["plugin"].Scalar() != spec.plant.plugin)
        r.error(suite_node, path,
                "the suite's plant is '" + plant["plugin"].Scalar() + "' but the spec's is '" +
                    spec.plant.plugin + "'; a stage's cases override the spec's plant");
      cases = read_cases(sr, root, "");
      seeds = sr.seeds(root, "");
      problems.insert(problems.end(), sr.problems.begin(), sr.problems.end());
      if (cases.empty()) r.error(suite_node, path, file.string() + " has no cases");
    } catch (const InputError& e) {
      for (const auto& d : e.diagnostics()) problems.push_back(d);
      return {};
    }
    if (node.IsMap() && node["only"].IsDefined()) {
      std::vector<CaseSpec> picked;
      const YAML::Node only = node["only"];
      const std::vector<std::string> wanted = r.names(only, path + ".only");
      for (std::size_t k = 0; k < wanted.size(); ++k) {
        bool found = false;
        for (const auto& c : cases)
          if (c.name == wanted[k]) {
            picked.push_back(c);
            found = true;
          }
        if (!found) {
          std::vector<std::string> known;
          for (const auto& c : cases) known.push_back(c.name);
          r.error(only.IsSequence() ? only[k] : only, path + ".only",
                  "unknown case '" + wanted[k] + "' in " + file.filename().string() +
                      "; its cases: " + join(known));
        }
      }
      cases = std::move(picked);
    }
  }
  std::vector<PlantCase> out;
  for (auto& c : cases) {
    PlantCase pc;
    static_cast<CaseSpec&>(pc) = std::move(c);
    pc.role = role;
    pc.seeds = seeds;
    out.push_back(std::move(pc));
  }
  return out;
}

// A tune_coupled stage puts one candidate on each of its joints, all in one search space: it
// needs two joints or more, each named once (a joint named twice would get two candidates).
void check_coupled_joints(SpecReader& r, const YAML::Node& s, const std::string& path,
                          const std::vector<std::string>& joints) {
  const YAML::Node at = s["joints"].IsDefined() ? s["joints"] : s;
  if (s["joints"].IsDefined() && joints.size() < 2)
    r.error(at, path + ".joints",
            "a 'tune_coupled' stage tunes one candidate per joint in one search space and needs "
            "at least two joints, found " +
                std::to_string(joints.size()) + "; for one joint use stage: tune");
  std::set<std::string> seen;
  for (const auto& j : joints)
    if (!seen.insert(j).second)
      r.error(at, path + ".joints",
              "joint '" + j +
                  "' is named twice; a 'tune_coupled' stage puts one candidate on "
                  "each joint");
}

// A tune stage's `cases:`, `aggregate:`, `alpha:` and `failed_case_cost:`, checked together.
void read_tune_cases(SpecReader& r, const YAML::Node& s, const std::string& path, const Spec& spec,
                     StageSpec& st, TuneStageSpec& t) {
  const YAML::Node cases = s["cases"];
  bool cases_read = true;  // false: the cases had problems, so their count says nothing
  if (cases.IsDefined()) {
    st.cases_mark = mark_of(cases, r.file());
    const std::size_t before = r.problems.size();
    st.cases = read_case_source(r, cases, path + ".cases", spec, "train", st);
    cases_read = r.problems.size() == before;
  }
  std::int64_t episodes = 0;
  for (const auto& c : st.cases) episodes += c.seeds;
  const YAML::Node agg = s["aggregate"];
  if (auto a = r.scalar(s, "aggregate", path, false)) {
    if (*a == "mean")
      t.aggregate = Aggregate::kMean;
    else if (*a == "max")
      t.aggregate = Aggregate::kMax;
    else if (*a == "cvar")
      t.aggregate = Aggregate::kCvar;
    else
      r.error(agg, path + ".aggregate", "unknown value '" + *a + "'; allowed: mean, max, cvar");
    if (!cases.IsDefined())
      r.error(agg, path + ".aggregate",
              "an aggregate needs cases: name the training cases with 'cases:'");
    else if (cases_read && episodes == 1)
      r.error(agg, path + ".aggregate",
              "an aggregate over a single case (one case, one seed) is that case's cost; drop "
              "'aggregate:' or add cases");
  } else if (cases_read && episodes > 1) {
    r.error(cases, path + ".aggregate",
            "required key 'aggregate' is missing: " + std::to_string(episodes) +
                " episodes per candidate (cases x seeds) need one of mean, max, cvar");
  }
  if (auto alpha = r.number<double>(s, "alpha", path, false, "a number")) {
    if (t.aggregate != Aggregate::kCvar)
      r.error(s["alpha"], path + ".alpha", "'alpha' is the level of aggregate: cvar only");
    else if (!(*alpha > 0 && *alpha <= 1))
      r.error(
          s["alpha"], path + ".alpha",
          out_of_range_message(render(s["alpha"]), "0 < alpha <= 1 (the worst fraction averaged)"));
    t.alpha = *alpha;
  } else if (t.aggregate == Aggregate::kCvar) {
    r.error(agg, path + ".alpha",
            "aggregate: cvar needs 'alpha' (0 < alpha <= 1: the mean of the worst alpha fraction "
            "of the episodes)");
  }
  if (auto p = r.number<double>(s, "failed_case_cost", path, false, "a number")) {
    if (!cases.IsDefined())
      r.error(s["failed_case_cost"], path + ".failed_case_cost",
              "'failed_case_cost' applies to the cases of a multi-case stage; name them with "
              "'cases:'");
    else if (!std::isfinite(*p))
      r.error(s["failed_case_cost"], path + ".failed_case_cost", "expected a finite number");
    t.failed_case_cost = *p;
  }
}

// A compare stage's `cases:`: one source (every case a plain case), or `{train: SOURCE,
// held_out: SOURCE}` with roles.
void read_compare_cases(SpecReader& r, const YAML::Node& s, const std::string& path,
                        const Spec& spec, StageSpec& st) {
  const YAML::Node cases = s["cases"];
  if (!cases.IsDefined()) return;
  st.cases_mark = mark_of(cases, r.file());
  const std::string cpath = path + ".cases";
  if (cases.IsMap() && (cases["train"].IsDefined() || cases["held_out"].IsDefined())) {
    r.check_keys(cases, cpath, {"train", "held_out"});
    for (const char* role : {"train", "held_out"})
      if (cases[role].IsDefined())
        for (auto& c : read_case_source(r, cases[role], cpath + "." + role, spec, role, st))
          st.cases.push_back(std::move(c));
  } else {
    st.cases = read_case_source(r, cases, cpath, spec, "", st);
  }
  for (std::size_t i = 0; i < st.cases.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (st.cases[i].name == st.cases[j].name) {
        r.error(cases, cpath,
                "case '" + st.cases[i].name +
                    "' appears twice among the stage's cases; every case needs its own name");
        break;
      }
}

}  // namespace

void read_episode_settings(const YAML::Node& ep, const std::string& file, EpisodeSettings& out,
                           std::vector<Diagnostic>& problems) {
  SpecReader r(file);
  if (r.expect_map(ep, "episode", "episode settings")) {
    r.check_keys(ep, "episode",
                 {"record_every", "max_saturation_time", "divergence_margin", "trial_timeout"});
    if (auto v = r.number<std::int64_t>(ep, "record_every", "episode", false, "an integer")) {
      if (*v < 1)
        r.error(ep["record_every"], "episode.record_every",
                out_of_range_message(std::to_string(*v), ">= 1"));
      else
        out.record_every = *v;
    }
    auto positive = [&](const char* key, double& target) {
      if (auto v = r.number<double>(ep, key, "episode", false, "a number")) {
        if (!(*v >= 0))
          r.error(ep[key], std::string("episode.") + key,
                  out_of_range_message(short_number(*v), ">= 0 s"));
        else
          target = *v;
      }
    };
    positive("max_saturation_time", out.max_saturation_time);
    positive("divergence_margin", out.divergence_margin);
    positive("trial_timeout", out.trial_timeout);
  }
  problems.insert(problems.end(), r.problems.begin(), r.problems.end());
}

namespace {

// The spec file's bytes, checked and parsed; fills the spec's file, folder and hash.
// The document of `file_in`, or, when `given` is set, that text as if it were the file's.
YAML::Node read_document(const fs::path& file_in, Spec& spec, const std::string* given = nullptr) {
  std::error_code ec;
  if (!given && !fs::exists(file_in, ec))
    throw InputError({{{file_in.string(), 0, 0}, "", "spec file does not exist"}});
  spec.file = fs::absolute(file_in, ec).lexically_normal();
  spec.dir = spec.file.parent_path();
  const std::string file = file_in.string();
  const std::string text = given ? *given : read_input_file(file, "spec");
  spec.hash = fnv1a_hex(text);
  return yaml_node(parse_yaml_tree(text, file));
}

// The top-level keys, spec_version, name, description and seed. A root that is not a map ends
// the reading: nothing else can be found in it.
void read_header(SpecReader& r, const YAML::Node& root, Spec& spec) {
  if (!root.IsMap()) {
    r.error(root, "",
            "a spec is a YAML map with spec_version, plant, controllers, objective, "
            "study; found " +
                render(root));
    throw InputError(r.problems);
  }
  r.check_keys(root, "",
               {"spec_version", "name", "description", "seed", "plant", "controllers", "objective",
                "episode", "study"});
  if (auto v = r.number<int>(root, "spec_version", "", true, "an integer")) {
    if (*v != kSpecVersion)
      r.error(root["spec_version"], "spec_version",
              "unsupported spec_version " + std::to_string(*v) + "; this simtune reads " +
                  std::to_string(kSpecVersion));
  }
  spec.name = r.scalar(root, "name", "", false).value_or(spec.file.stem().string());
  if (const std::string why = file_name_problem(spec.name); !why.empty())
    r.error(root["name"].IsDefined() ? root["name"] : root, "name",
            file_name_error("a spec's name (the spec file's name when 'name' is not given)", why));
  spec.description = r.scalar(root, "description", "", false).value_or("");
  if (auto s = r.number<std::uint64_t>(root, "seed", "", false, "a non-negative integer"))
    spec.seed = *s;
}

// `plant:` (required), `objective:` (required by tune and compare stages: validate_spec says so)
// and `episode:`.
void read_plant_objective_episode(SpecReader& r, const YAML::Node& root, Spec& spec) {
  if (root["plant"].IsDefined())
    spec.plant = r.component(root["plant"], "plant", {});
  else
    r.error(root, "plant", "required key 'plant' is missing");
  if (root["objective"].IsDefined())
    spec.objective = r.component(root["objective"], "objective", {});
  if (const YAML::Node ep = root["episode"]; ep.IsDefined())
    read_episode_settings(ep, r.file(), spec.episode, r.problems);
}

// One controller of a set: its component and `joints:` ('all' or a list of joint names).
ControllerEntry read_controller_entry(SpecReader& r, const YAML::Node& node,
                                      const std::string& path) {
  ControllerEntry e;
  e.component = r.component(node, path, {"joints"});
  if (!node.IsMap()) return e;
  const YAML::Node j = node["joints"];
  if (!j.IsDefined()) {
    r.error(node, path + ".joints",
            "required key 'joints' is missing (use 'all' or a list of joint names)");
  } else {
    e.joints_mark = mark_of(j, r.file());
    if (j.IsScalar() && j.Scalar() == "all")
      e.all_joints = true;
    else
      e.joints = r.names(j, path + ".joints");
  }
  return e;
}

// `controllers:`, a map from set name to a controller or a list of them.
void read_controller_sets(SpecReader& r, const YAML::Node& root, Spec& spec) {
  const YAML::Node sets = root["controllers"];
  if (!sets.IsDefined()) {
    r.error(root, "controllers", "required key 'controllers' is missing");
    return;
  }
  if (!r.expect_map(sets, "controllers", "named controller sets")) return;
  for (auto it = sets.begin(); it != sets.end(); ++it) {
    ControllerSetSpec set;
    set.name = it->first.Scalar();
    set.mark = mark_of(it->first, r.file());
    const std::string path = "controllers." + set.name;
    if (const std::string why = file_name_problem(set.name); !why.empty())
      r.error(it->first, path, file_name_error("a controller set's name", why));
    // A single controller may be written without a list. Collected into a vector, not by
    // assigning a new sequence to the node: yaml-cpp assigns through the node into the
    // document, which made the set contain itself (rendered "&1 [*1]") and lose its line.
    // (`it->second` is a member of a temporary: held by value before iterating over it.)
    const YAML::Node value = it->second;
    std::vector<YAML::Node> list;
    if (value.IsMap()) {
      list.push_back(value);
    } else if (value.IsSequence()) {
      for (const auto& entry : value) list.push_back(entry);
    }
    if (list.empty()) {
      r.error(value, path,
              "expected a controller (a map with 'plugin:') or a non-empty list of them, found " +
                  render(value));
      continue;
    }
    for (std::size_t i = 0; i < list.size(); ++i)
      set.entries.push_back(
          read_controller_entry(r, list[i], path + "[" + std::to_string(i) + "]"));
    spec.controllers.push_back(std::move(set));
  }
}

// Names that key a stage's journal rows (its sets, its joints) must each appear once: a name
// given twice would make two results of one key, the second read back as the first.
void check_named_once(SpecReader& r, const YAML::Node& at, const std::string& path,
                      const std::vector<std::string>& names, const char* what, const char* why) {
  std::set<std::string> seen;
  for (std::size_t k = 0; k < names.size(); ++k)
    if (!seen.insert(names[k]).second) {
      r.error(at.IsSequence() && k < at.size() ? at[k] : at, path,
              std::string(what) + " '" + names[k] + "' is named twice; " + why);
      return;
    }
}

}  // namespace

std::vector<std::string> read_stage_sets(StudyReader& in, const YAML::Node& s,
                                         const std::string& path) {
  const YAML::Node sets = s["controllers"];
  if (!sets.IsDefined()) {
    in.r.error(s, path + ".controllers", "required key 'controllers' is missing");
    return {};
  }
  std::vector<std::string> names = in.r.names(sets, path + ".controllers");
  for (std::size_t k = 0; k < names.size(); ++k)
    in.check_set(sets.IsSequence() ? sets[k] : sets, path + ".controllers", names[k]);
  // A set's name keys its journal rows, results and trace file within the stage.
  check_named_once(in.r, sets, path + ".controllers", names, "controller set",
                   "a stage runs each set once");
  return names;
}

void read_calibrate_stage(StudyReader& in, const YAML::Node& s, StageSpec& st) {
  in.r.check_keys(s, st.key_path, {"stage", "controllers"});
  st.body = CalibrateStageSpec{read_stage_sets(in, s, st.key_path)};
}

void read_compare_stage(StudyReader& in, const YAML::Node& s, StageSpec& st) {
  in.r.check_keys(s, st.key_path, {"stage", "controllers", "cases"});
  read_compare_cases(in.r, s, st.key_path, in.spec, st);
  st.body = CompareStageSpec{read_stage_sets(in, s, st.key_path)};
}

namespace {

// A tune stage's `cost_on:` (tuned_joints, the default, or all_joints).
void read_cost_on(SpecReader& r, const YAML::Node& s, const std::string& path, TuneStageSpec& t) {
  const auto c = r.scalar(s, "cost_on", path, false);
  if (!c) return;
  if (*c == "tuned_joints")
    t.objective_on_tuned_joints = true;
  else if (*c == "all_joints")
    t.objective_on_tuned_joints = false;
  else
    r.error(s["cost_on"], path + ".cost_on",
            "unknown value '" + *c + "'; allowed: tuned_joints, all_joints");
}

// A tune stage's `from:` (a known set) and `as:` (a new set's name, default "tuned"), which later
// stages may name.
void read_from_and_as(StudyReader& in, const YAML::Node& s, const std::string& path,
                      TuneStageSpec& t) {
  SpecReader& r = in.r;
  if (auto f = r.scalar(s, "from", path, true)) {
    t.from = *f;
    in.check_set(s["from"], path + ".from", t.from);
  }
  t.output = r.scalar(s, "as", path, false).value_or("tuned");
  const YAML::Node at = s["as"].IsDefined() ? s["as"] : s;
  if (const std::string why = file_name_problem(t.output); !why.empty())
    r.error(at, path + ".as", file_name_error("a controller set's name", why));
  if (in.known_sets.count(t.output) && t.output != t.from)
    r.error(at, path + ".as",
            "controller set '" + t.output + "' already exists; name the tuned set with 'as:'");
  in.known_sets.insert(t.output);
}

// One `name: [lower, upper]` or `name: [lower, upper, linear|log]` of a candidate's search; none
// when its shape is wrong (a box with a problem is kept, with its problem reported).
std::optional<SearchParamSpec> read_search_range(SpecReader& r, const std::string& name,
                                                 const YAML::Node& range, const std::string& path) {
  SearchParamSpec p;
  p.name = name;
  p.mark = mark_of(range, r.file());
  const bool shape_ok = range.IsSequence() && (range.size() == 2 || range.size() == 3);
  double lo = 0, hi = 0;
  if (!shape_ok || !YAML::convert<double>::decode(range[0], lo) ||
      !YAML::convert<double>::decode(range[1], hi)) {
    r.error(range, path, "expected [lower, upper] or [lower, upper, log], found " + render(range));
    return std::nullopt;
  }
  if (range.size() == 3) {
    const std::string scale = range[2].Scalar();
    if (scale == "log")
      p.log = true;
    else if (scale != "linear")
      r.error(range[2], path, "unknown scale '" + scale + "'; allowed: linear, log");
  }
  p.lower = lo;
  p.upper = hi;
  if (!std::isfinite(lo) || !std::isfinite(hi))
    r.error(range, path,
            "range " + render(range) +
                " has a bound that is not a finite number; a search needs a box");
  else if (!(lo < hi))
    r.error(range, path,
            "empty range " + render(range) + "; the lower bound must be below the upper bound");
  else if (p.log && lo <= 0)
    r.error(range, path, "log range " + render(range) + " needs a positive lower bound");
  return p;
}

// A candidate's `search:` block, a map of parameter ranges.
void read_search(SpecReader& r, const YAML::Node& cand, const std::string& path, TuneStageSpec& t) {
  const YAML::Node search = cand["search"];
  if (!search.IsDefined()) {
    r.error(cand, path, "required key 'search' is missing (parameter: [lower, upper])");
    return;
  }
  if (!r.expect_map(search, path, "parameter ranges")) return;
  for (auto it = search.begin(); it != search.end(); ++it) {
    const std::string name = it->first.Scalar();
    if (auto p = read_search_range(r, name, it->second, path + "." + name))
      t.search.push_back(std::move(*p));
  }
  if (search.size() == 0) r.error(search, path, "the search block is empty");
}

// A tune stage's `candidate:`: the controller placed on the tuned joints, with `search:` and
// `seed_from_baseline:` read by the core.
void read_candidate(SpecReader& r, const YAML::Node& s, const std::string& stage_path,
                    TuneStageSpec& t) {
  const std::string path = stage_path + ".candidate";
  const YAML::Node cand = s["candidate"];
  if (!cand.IsDefined()) {
    r.error(s, path, "required key 'candidate' is missing");
    return;
  }
  t.candidate = r.component(cand, path, {"search", "seed_from_baseline"});
  if (!cand.IsMap()) return;
  if (auto b = r.number<bool>(cand, "seed_from_baseline", path, false, "true or false"))
    t.seed_from_baseline = *b;
  read_search(r, cand, path + ".search", t);
}

// A positive integer setting of the optimiser block (`evaluations:`, `batch:`).
void read_optimizer_count(SpecReader& r, const YAML::Node& opt, const std::string& path,
                          const char* key, std::int64_t& target) {
  auto n = r.number<std::int64_t>(opt, key, path, false, "an integer");
  if (!n) return;
  if (*n < 1) r.error(opt[key], path + "." + key, out_of_range_message(std::to_string(*n), ">= 1"));
  target = *n;
}

// A tune stage's `optimizer:`: the optimiser component, with `evaluations:` and `batch:` read
// by the core.
void read_optimizer(SpecReader& r, const YAML::Node& s, const std::string& stage_path,
                    TuneStageSpec& t) {
  const std::string path = stage_path + ".optimizer";
  const YAML::Node opt = s["optimizer"];
  if (!opt.IsDefined()) {
    r.error(s, path, "required key 'optimizer' is missing");
    return;
  }
  t.optimizer = r.component(opt, path, {"evaluations", "batch"});
  if (!opt.IsMap()) return;
  read_optimizer_count(r, opt, path, "evaluations", t.evaluations);
  read_optimizer_count(r, opt, path, "batch", t.batch);
}

// stage: tune (one controller on its joints), stage: tune_sequential (joint by joint) and
// stage: tune_coupled (one candidate per joint, in one search space).
void read_tune_stage(StudyReader& in, const YAML::Node& s, StageSpec& st, TuneMode mode) {
  SpecReader& r = in.r;
  const std::string& path = st.key_path;
  r.check_keys(s, path,
               {"stage", "from", "as", "joints", "candidate", "optimizer", "cost_on", "cases",
                "aggregate", "alpha", "failed_case_cost"});
  TuneStageSpec t;
  t.mode = mode;
  read_tune_cases(r, s, path, in.spec, st, t);
  read_cost_on(r, s, path, t);
  read_from_and_as(in, s, path, t);
  if (!s["joints"].IsDefined())
    r.error(s, path + ".joints", "required key 'joints' is missing");
  else
    t.joints = r.names(s["joints"], path + ".joints");
  if (mode == TuneMode::kCoupled) check_coupled_joints(r, s, path, t.joints);
  if (mode == TuneMode::kSequential && s["joints"].IsDefined())
    check_named_once(r, s["joints"], path + ".joints", t.joints, "joint",
                     "its trials are keyed by the joint within the stage (for a second pass, "
                     "add another tune_sequential stage)");
  read_candidate(r, s, path, t);
  read_optimizer(r, s, path, t);
  st.body = std::move(t);
}

}  // namespace

void read_tune_stage(StudyReader& in, const YAML::Node& s, StageSpec& st) {
  read_tune_stage(in, s, st, TuneMode::kTogether);
}
void read_tune_sequential_stage(StudyReader& in, const YAML::Node& s, StageSpec& st) {
  read_tune_stage(in, s, st, TuneMode::kSequential);
}
void read_tune_coupled_stage(StudyReader& in, const YAML::Node& s, StageSpec& st) {
  read_tune_stage(in, s, st, TuneMode::kCoupled);
}

void StudyReader::check_set(const YAML::Node& at, const std::string& path,
                            const std::string& name) {
  if (known_sets.count(name)) return;
  std::vector<std::string> names(known_sets.begin(), known_sets.end());
  r.error(at, path, "unknown controller set '" + name + "'; defined so far: " + join(names));
}

namespace {

// One element of `study:`; none when it is not a stage of a known kind.
std::optional<StageSpec> read_stage(StudyReader& in, const YAML::Node& s, const std::string& path) {
  SpecReader& r = in.r;
  StageSpec st;
  st.key_path = path;
  st.mark = mark_of(s, r.file());
  if (!r.expect_map(s, path, "a stage")) return std::nullopt;
  const auto kind = r.scalar(s, "stage", path, true);
  if (!kind) return std::nullopt;
  if (const StageKind* k = find_stage_kind(*kind)) {
    st.kind = k;
    k->read(in, s, st);
    return st;
  }
  r.error(s["stage"], path + ".stage",
          "unknown stage '" + *kind + "'; allowed: " + join(stage_kind_names()));
  return std::nullopt;
}

// `study:`, the list of stages, in order.
void read_study(SpecReader& r, const YAML::Node& root, Spec& spec) {
  const YAML::Node study = root["study"];
  if (!study.IsDefined()) {
    r.error(root, "study", "required key 'study' is missing (a list of stages)");
    return;
  }
  if (!study.IsSequence()) {
    r.error(study, "study", "expected a list of stages, found " + render(study));
    return;
  }
  StudyReader in{r, spec, {}};
  for (const auto& s : spec.controllers) in.known_sets.insert(s.name);
  for (std::size_t i = 0; i < study.size(); ++i)
    if (auto st = read_stage(in, study[i], "study[" + std::to_string(i) + "]"))
      spec.study.push_back(std::move(*st));
}

}  // namespace

namespace {
Spec read_spec(const fs::path& file_in, const std::string* text) {
  Spec spec;
  SpecReader r(file_in.string());
  const YAML::Node root = read_document(file_in, spec, text);
  read_header(r, root, spec);
  read_plant_objective_episode(r, root, spec);
  read_controller_sets(r, root, spec);
  read_study(r, root, spec);
  if (!r.problems.empty()) throw InputError(r.problems);
  return spec;
}
}  // namespace

Spec load_spec(const fs::path& file_in) { return read_spec(file_in, nullptr); }

Spec load_spec_text(const std::string& text, const fs::path& file) {
  return read_spec(file, &text);
}

std::vector<ValidatedSpec> stage_case_specs(const ValidatedSpec& validated) {
  const Spec& spec = *validated;
  std::vector<ValidatedSpec> out;
  for (const auto& st : spec.study)
    for (const auto& c : st.cases) {
      Spec s;
      s.file = spec.file;
      s.dir = spec.dir;
      s.hash = spec.hash;
      s.name = spec.name;
      s.seed = spec.seed;
      s.plant = c.plant;
      s.objective = spec.objective;
      s.episode = spec.episode;
      s.controller_overrides = c.controller_overrides;
      out.push_back(ValidatedSpec(std::move(s)));
    }
  return out;
}

namespace {

// One parameter's value as `node` writes it, checked against `spec` (a relative path resolved
// against `base_dir`); nullopt after a problem, which goes to `problems` at `mark` and `key`. A
// path that does not exist is a problem but still given back, so that it is not also "missing".
std::optional<Value> read_value(const ParamSpec& spec_in, const YAML::Node& node,
                                const fs::path& base_dir, const SourceMark& mark,
                                const std::string& key, std::vector<Diagnostic>& problems) {
  const ParamSpec* spec = &spec_in;
  const std::string bad =
      std::string("expected ") + to_string(spec->type) + ", found " + render(node);
  Value value;
  bool ok = true;
  switch (spec->type) {
    case ParamType::kReal: {
      double d = 0;
      ok = node.IsScalar() && YAML::convert<double>::decode(node, d);
      value = d;
      break;
    }
    case ParamType::kInteger: {
      std::int64_t i = 0;
      ok = node.IsScalar() && YAML::convert<std::int64_t>::decode(node, i);
      value = i;
      break;
    }
    case ParamType::kBool: {
      bool b = false;
      ok = node.IsScalar() && YAML::convert<bool>::decode(node, b);
      value = b;
      break;
    }
    case ParamType::kString:
    case ParamType::kEnum:
      ok = node.IsScalar();
      if (ok) value = node.Scalar();
      break;
    case ParamType::kPath: {
      ok = node.IsScalar();
      if (!ok) break;
      fs::path p = node.Scalar();
      if (!p.empty() && p.is_relative()) p = (base_dir / p).lexically_normal();
      std::error_code ec;
      if (!node.Scalar().empty() && !fs::exists(fs::status(p, ec))) {
        // ec says why when there is more to say than "not there" (a symlink loop, no access).
        const std::string why = ec && ec != std::errc::no_such_file_or_directory
                                    ? "cannot use " + p.string() + ": " + ec.message()
                                    : "file not found: " + p.string();
        problems.push_back({mark, key,
                            why + " (relative paths are resolved against the spec file's folder " +
                                base_dir.string() + ")"});
        return Value(p.string());
      }
      value = node.Scalar().empty() ? std::string() : p.string();
      break;
    }
    case ParamType::kRealList: {
      std::vector<double> v;
      if (node.IsScalar()) {
        double d = 0;
        ok = YAML::convert<double>::decode(node, d);
        v.push_back(d);
      } else if (node.IsSequence()) {
        for (std::size_t i = 0; ok && i < node.size(); ++i) {
          double d = 0;
          ok = node[i].IsScalar() && YAML::convert<double>::decode(node[i], d);
          v.push_back(d);
        }
      } else {
        ok = false;
      }
      value = std::move(v);
      break;
    }
    case ParamType::kStringList: {
      std::vector<std::string> v;
      if (node.IsScalar()) {
        v.push_back(node.Scalar());
      } else if (node.IsSequence()) {
        for (std::size_t i = 0; ok && i < node.size(); ++i) {
          ok = node[i].IsScalar();
          if (ok) v.push_back(node[i].Scalar());
        }
      } else {
        ok = false;
      }
      value = std::move(v);
      break;
    }
  }
  if (!ok) {
    problems.push_back({mark, key, bad});
    return std::nullopt;
  }
  const std::string why = check_value(*spec, value);
  if (!why.empty()) {
    problems.push_back({mark, key, why});
    return std::nullopt;
  }
  return value;
}

}  // namespace

Parameters read_parameters(const ComponentSpec& component, const Schema& schema,
                           const fs::path& base_dir, std::vector<Diagnostic>& problems) {
  Parameters given;
  const std::string file = component.mark.file;
  const std::string prefix = component.key_path.empty() ? "" : component.key_path + ".";
  for (const auto& [name, node] : component.raw) {
    const SourceMark mark = mark_of(node, file);
    const ParamSpec* spec = schema.find(name);
    if (!spec) {
      std::vector<std::string> known;
      for (const auto& p : schema.params()) known.push_back(p.name);
      problems.push_back(
          {mark, prefix + name,
           "unknown parameter for plugin '" + component.plugin + "'; known: " + join(known)});
      continue;
    }
    if (auto value = read_value(*spec, node, base_dir, mark, prefix + name, problems))
      given.set(name, std::move(*value), mark);
  }
  try {
    return complete(schema, std::move(given), prefix);
  } catch (const InputError& e) {
    for (auto d : e.diagnostics()) {
      if (d.mark.line == 0) d.mark = component.mark;
      d.message += " (plugin '" + component.plugin + "')";
      problems.push_back(std::move(d));
    }
  }
  return {};
}

Parameters with_controller_overrides(Parameters params, const Schema& schema,
                                     const std::vector<ParameterOverride>& overrides,
                                     std::vector<Diagnostic>& problems) {
  for (const ParameterOverride& o : overrides) {
    const ParamSpec* spec = schema.find(o.key);
    if (!spec) continue;  // another controller's parameter: this one has no such belief
    if (auto value = read_value(*spec, o.value, o.dir, o.mark, o.key_path, problems))
      params.set(o.key, std::move(*value), o.mark);
  }
  return params;
}

void check_controller_overrides(const std::vector<ParameterOverride>& overrides,
                                const std::vector<const PluginRecord*>& controllers,
                                std::vector<Diagnostic>& problems) {
  for (const ParameterOverride& o : overrides) {
    std::vector<std::string> names;
    bool declared = false;
    for (const PluginRecord* c : controllers) {
      // Unknown plugins are reported already; a plugin in several sets is checked once.
      if (!c || std::find(names.begin(), names.end(), c->name) != names.end()) continue;
      names.push_back(c->name);
      if (!c->schema.find(o.key)) continue;
      declared = true;
      std::vector<Diagnostic> found;
      (void)with_controller_overrides(Parameters{}, c->schema, {o}, found);
      for (auto& d : found) {
        d.message += " (for controller '" + c->name + "')";
        problems.push_back(std::move(d));
      }
    }
    if (!declared)
      problems.push_back({o.mark, o.key_path,
                          "no controller of this run has a parameter '" + o.key +
                              "' for the case to set; its controllers: " + join(names)});
  }
}

namespace {
void validate_component(ComponentSpec& c, std::uint32_t kind, const Registry& registry,
                        const fs::path& base_dir, std::vector<Diagnostic>& problems) {
  if (c.plugin.empty()) return;  // already reported
  try {
    c.record = &registry.find(kind, c.plugin);
  } catch (const PluginLoadError& e) {
    problems.push_back({c.mark, c.key_path + ".plugin",
                        "unknown " + std::string(kind_name(kind)) + " plugin '" + c.plugin +
                            "'; available: " + e.available + registry.refused_libraries()});
    return;
  }
  c.params = read_parameters(c, c.record->schema, base_dir, problems);
}
}  // namespace

namespace {
// A stage case's plant: the spec's plant with the case's overrides. Paths among the overrides are
// relative to the file that wrote them (a suite's folder), so they are made absolute first.
void validate_case_plant(const Spec& spec, const StageSpec& st, PlantCase& c,
                         std::vector<Diagnostic>& problems) {
  c.plant = spec.plant;
  c.plant.key_path = st.key_path + ".cases[" + c.name + "].plant";
  const Schema& schema = spec.plant.plugin_record().schema;
  for (const auto& [key, node] : c.overrides) {
    const ParamSpec* ps = schema.find(key);
    if (ps && ps->type == ParamType::kPath && node.IsScalar() && !node.Scalar().empty() &&
        fs::path(node.Scalar()).is_relative()) {
      const fs::path full = (c.dir / node.Scalar()).lexically_normal();
      std::error_code ec;
      if (!fs::exists(full, ec)) {
        problems.push_back({mark_of(node, c.mark.file), c.plant.key_path + "." + key,
                            "file not found: " + full.string() +
                                " (relative to the folder of the file that names it)"});
        continue;
      }
      override_parameter(c.plant.raw, key, YAML::Node(full.string()));
    } else {
      override_parameter(c.plant.raw, key, node);
    }
  }
  c.plant.params = read_parameters(c.plant, schema, spec.dir, problems);
}

// A held-out case must be none of the cases tuned on: not one of a tune stage's cases, not a
// compare stage's training case, and not the spec's own plant when a tune stage has no cases.
void check_held_out_cases(const Spec& spec, std::vector<Diagnostic>& problems) {
  struct Training {
    nlohmann::json plant;
    std::string where;
  };
  // A case is its plant and what its controllers believe: the same plant under another belief
  // (a `controller:` block) is another case.
  const auto identity = [](const PlantCase& c) {
    nlohmann::json j = to_json(c.plant.params);
    for (const auto& o : c.controller_overrides) j["controller." + o.key] = flow_text(o.value);
    return j;
  };
  std::vector<Training> training;
  for (const auto& st : spec.study) {
    const bool tunes = st.kind->tunes;
    if (tunes && st.cases.empty())
      training.push_back({to_json(spec.plant.params),
                          "the spec's plant (" + st.key_path + " tunes on it: it has no cases)"});
    for (const auto& c : st.cases)
      if (tunes || c.role == "train")
        training.push_back({identity(c), "training case '" + c.name + "' of " + st.key_path +
                                             " (line " + std::to_string(c.mark.line) + ")"});
  }
  for (const auto& st : spec.study)
    for (const auto& c : st.cases) {
      if (c.role != "held_out") continue;
      const nlohmann::json plant = identity(c);
      for (const auto& t : training)
        if (t.plant == plant) {
          problems.push_back({c.mark, st.key_path + ".cases.held_out",
                              "held-out case '" + c.name + "' is the same plant as " + t.where +
                                  "; a held-out case must not be used for training"});
          break;
        }
    }
}
}  // namespace

ValidatedSpec validate_spec(Spec spec, const Registry& registry) {
  std::vector<Diagnostic> problems;
  validate_component(spec.plant, SIMTUNE_KIND_PLANT, registry, spec.dir, problems);
  if (spec.plant.record) {
    const std::size_t before = problems.size();
    for (auto& st : spec.study)
      for (auto& c : st.cases) validate_case_plant(spec, st, c, problems);
    if (problems.size() == before) check_held_out_cases(spec, problems);
  }
  for (auto& set : spec.controllers)
    for (auto& e : set.entries)
      validate_component(e.component, SIMTUNE_KIND_CONTROLLER, registry, spec.dir, problems);
  bool needs_objective = false;
  for (auto& st : spec.study) {
    if (st.kind->validate) st.kind->validate(spec, st, registry, problems);
    needs_objective = needs_objective || st.kind->needs_objective;
  }
  std::vector<const PluginRecord*> controllers;
  for (const auto& set : spec.controllers)
    for (const auto& e : set.entries) controllers.push_back(e.component.record);
  for (const auto& st : spec.study)
    if (st.kind->tunes) controllers.push_back(st.as<TuneStageSpec>().candidate.record);
  for (const auto& st : spec.study)
    for (const auto& c : st.cases)
      check_controller_overrides(c.controller_overrides, controllers, problems);
  if (spec.objective.plugin.empty() && needs_objective)
    problems.push_back({{spec.file.string(), 0, 0},
                        "objective",
                        "required key 'objective' is missing (tune and compare stages need it)"});
  else
    validate_component(spec.objective, SIMTUNE_KIND_OBJECTIVE, registry, spec.dir, problems);
  if (!problems.empty()) throw InputError(std::move(problems));
  return ValidatedSpec(std::move(spec));
}

void validate_tune_stage(const Spec& spec, StageSpec& st, const Registry& registry,
                         std::vector<Diagnostic>& problems) {
  TuneStageSpec& t = st.as<TuneStageSpec>();
  validate_component(t.candidate, SIMTUNE_KIND_CONTROLLER, registry, spec.dir, problems);
  validate_component(t.optimizer, SIMTUNE_KIND_OPTIMIZER, registry, spec.dir, problems);
  if (!t.candidate.record) return;
  for (const auto& p : t.search) {
    const ParamSpec* ps = t.candidate.record->schema.find(p.name);
    if (!ps)
      problems.push_back({p.mark, st.key_path + ".candidate.search." + p.name,
                          "'" + t.candidate.plugin + "' has no parameter '" + p.name + "'"});
    else if (!ps->tunable)
      problems.push_back(
          {p.mark, st.key_path + ".candidate.search." + p.name,
           "parameter '" + p.name + "' of '" + t.candidate.plugin + "' is not tunable"});
  }
}

}  // namespace simtune
