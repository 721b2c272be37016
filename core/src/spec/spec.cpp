#include "spec/spec.hpp"

#include <fstream>
#include <set>
#include <sstream>

#include "simtune/input.hpp"
#include "spec/file_names.hpp"

namespace simtune {

namespace fs = std::filesystem;

const char* to_string(StageKind kind) {
  switch (kind) {
    case StageKind::kCalibrate:
      return "calibrate";
    case StageKind::kTune:
      return "tune";
    case StageKind::kTuneSequential:
      return "tune_sequential";
    case StageKind::kCompare:
      return "compare";
  }
  return "?";
}

const ControllerSetSpec* Spec::find_set(const std::string& set_name) const {
  for (const auto& s : controllers)
    if (s.name == set_name) return &s;
  return nullptr;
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

std::string render(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "null";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  YAML::Emitter e;
  e << YAML::Flow << node;
  return e.c_str();
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// Reads the structure of a spec, collecting every problem.
class SpecReader {
 public:
  explicit SpecReader(std::string file) : file_(std::move(file)) {}

  std::vector<Diagnostic> problems;

  void error(const YAML::Node& at, const std::string& path, const std::string& message) {
    problems.push_back({mark_of(at, file_), path, message});
  }

  bool expect_map(const YAML::Node& node, const std::string& path, const std::string& what) {
    if (node.IsMap()) return true;
    error(node, path, "expected " + what + " (a map), found " + render(node));
    return false;
  }

  void check_keys(const YAML::Node& node, const std::string& path,
                  const std::vector<std::string>& allowed) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.Scalar();
      bool known = false;
      for (const auto& a : allowed) known = known || a == key;
      if (!known)
        error(it->first, join_path(path, key),
              "unknown key '" + key + "'; allowed: " + join(allowed));
    }
  }

  static std::string join_path(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  std::optional<std::string> scalar(const YAML::Node& map, const std::string& key,
                                    const std::string& path, bool required) {
    const YAML::Node n = map[key];
    if (!n.IsDefined()) {
      if (required) error(map, join_path(path, key), "required key '" + key + "' is missing");
      return std::nullopt;
    }
    if (!n.IsScalar()) {
      error(n, join_path(path, key), "expected a single value, found " + render(n));
      return std::nullopt;
    }
    return n.Scalar();
  }

  template <class T>
  std::optional<T> number(const YAML::Node& map, const std::string& key, const std::string& path,
                          bool required, const char* what) {
    const YAML::Node n = map[key];
    if (!n.IsDefined()) {
      if (required) error(map, join_path(path, key), "required key '" + key + "' is missing");
      return std::nullopt;
    }
    T value{};
    if (!n.IsScalar() || !YAML::convert<T>::decode(n, value)) {
      error(n, join_path(path, key), std::string("expected ") + what + ", found " + render(n));
      return std::nullopt;
    }
    return value;
  }

  std::vector<std::string> names(const YAML::Node& node, const std::string& path) {
    std::vector<std::string> out;
    if (node.IsScalar()) {
      out.push_back(node.Scalar());
    } else if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) {
        if (!node[i].IsScalar())
          error(node[i], path + "[" + std::to_string(i) + "]",
                "expected a name, found " + render(node[i]));
        else
          out.push_back(node[i].Scalar());
      }
    } else {
      error(node, path, "expected a name or a list of names, found " + render(node));
    }
    return out;
  }

  static void flatten(const YAML::Node& node, const std::string& prefix,
                      std::vector<std::pair<std::string, YAML::Node>>& out) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = prefix + it->first.Scalar();
      if (it->second.IsMap())
        flatten(it->second, key + ".", out);
      else
        out.emplace_back(key, it->second);
    }
  }

  // `plugin:` plus parameters; `core_keys` are read by the core, not the plugin.
  ComponentSpec component(const YAML::Node& node, const std::string& path,
                          const std::vector<std::string>& core_keys) {
    ComponentSpec c;
    c.key_path = path;
    c.mark = mark_of(node, file_);
    if (!expect_map(node, path, "a component with 'plugin:' and its parameters")) return c;
    if (auto p = scalar(node, "plugin", path, true)) c.plugin = *p;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (key == "plugin") continue;
      bool is_core = false;
      for (const auto& k : core_keys) is_core = is_core || k == key;
      if (is_core) continue;
      if (it->second.IsMap())
        flatten(it->second, key + ".", c.raw);
      else
        c.raw.emplace_back(key, it->second);
    }
    return c;
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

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
                "value " + std::to_string(*v) + " is out of range; allowed: >= 1");
      else
        out.record_every = *v;
    }
    auto positive = [&](const char* key, double& target) {
      if (auto v = r.number<double>(ep, key, "episode", false, "a number")) {
        if (!(*v >= 0))
          r.error(ep[key], std::string("episode.") + key,
                  "value " + std::to_string(*v) + " is out of range; allowed: >= 0 s");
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

Spec load_spec(const fs::path& file_in) {
  Spec spec;
  std::error_code ec;
  if (!fs::exists(file_in, ec))
    throw InputError({{{file_in.string(), 0, 0}, "", "spec file does not exist"}});
  spec.file = fs::absolute(file_in, ec).lexically_normal();
  spec.dir = spec.file.parent_path();
  const std::string file = file_in.string();

  const std::string text = read_input_file(file, "spec");
  spec.hash = fnv1a_hex(text);
  if (auto problems = check_yaml_text(text, file); !problems.empty())
    throw InputError(std::move(problems));

  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(
        {{{file, e.mark.line + 1, e.mark.column + 1}, "", "YAML syntax error: " + e.msg}});
  }
  SpecReader r(file);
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

  if (root["plant"].IsDefined())
    spec.plant = r.component(root["plant"], "plant", {});
  else
    r.error(root, "plant", "required key 'plant' is missing");

  if (root["objective"].IsDefined())
    spec.objective = r.component(root["objective"], "objective", {});

  if (const YAML::Node ep = root["episode"]; ep.IsDefined())
    read_episode_settings(ep, file, spec.episode, r.problems);

  if (const YAML::Node sets = root["controllers"]; !sets.IsDefined()) {
    r.error(root, "controllers", "required key 'controllers' is missing");
  } else if (r.expect_map(sets, "controllers", "named controller sets")) {
    for (auto it = sets.begin(); it != sets.end(); ++it) {
      ControllerSetSpec set;
      set.name = it->first.Scalar();
      set.mark = mark_of(it->first, file);
      const std::string path = "controllers." + set.name;
      if (const std::string why = file_name_problem(set.name); !why.empty())
        r.error(it->first, path, file_name_error("a controller set's name", why));
      YAML::Node list = it->second;
      if (list.IsMap()) {  // a single controller without a list
        YAML::Node seq(YAML::NodeType::Sequence);
        seq.push_back(list);
        list = seq;
      }
      if (!list.IsSequence() || list.size() == 0) {
        r.error(it->second, path,
                "expected a non-empty list of controllers, found " + render(it->second));
        continue;
      }
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string epath = path + "[" + std::to_string(i) + "]";
        ControllerEntry e;
        e.component = r.component(list[i], epath, {"joints"});
        if (list[i].IsMap()) {
          const YAML::Node j = list[i]["joints"];
          if (!j.IsDefined()) {
            r.error(list[i], epath + ".joints",
                    "required key 'joints' is missing (use 'all' or a list of joint names)");
          } else {
            e.joints_mark = mark_of(j, file);
            if (j.IsScalar() && j.Scalar() == "all")
              e.all_joints = true;
            else
              e.joints = r.names(j, epath + ".joints");
          }
        }
        set.entries.push_back(std::move(e));
      }
      spec.controllers.push_back(std::move(set));
    }
  }

  const YAML::Node study = root["study"];
  if (!study.IsDefined()) {
    r.error(root, "study", "required key 'study' is missing (a list of stages)");
  } else if (!study.IsSequence()) {
    r.error(study, "study", "expected a list of stages, found " + render(study));
  } else {
    std::set<std::string> known_sets;
    for (const auto& s : spec.controllers) known_sets.insert(s.name);
    auto check_set = [&](const YAML::Node& at, const std::string& path, const std::string& name) {
      if (!known_sets.count(name)) {
        std::vector<std::string> names(known_sets.begin(), known_sets.end());
        r.error(at, path, "unknown controller set '" + name + "'; defined so far: " + join(names));
      }
    };
    for (std::size_t i = 0; i < study.size(); ++i) {
      const YAML::Node s = study[i];
      const std::string path = "study[" + std::to_string(i) + "]";
      StageSpec st;
      st.key_path = path;
      st.mark = mark_of(s, file);
      if (!r.expect_map(s, path, "a stage")) continue;
      const auto kind = r.scalar(s, "stage", path, true);
      if (!kind) continue;
      if (*kind == "calibrate" || *kind == "compare") {
        st.kind = *kind == "calibrate" ? StageKind::kCalibrate : StageKind::kCompare;
        r.check_keys(s, path, {"stage", "controllers"});
        if (!s["controllers"].IsDefined()) {
          r.error(s, path + ".controllers", "required key 'controllers' is missing");
        } else {
          st.sets = r.names(s["controllers"], path + ".controllers");
          for (std::size_t k = 0; k < st.sets.size(); ++k)
            check_set(s["controllers"].IsSequence() ? s["controllers"][k] : s["controllers"],
                      path + ".controllers", st.sets[k]);
        }
      } else if (*kind == "tune" || *kind == "tune_sequential") {
        st.kind = *kind == "tune" ? StageKind::kTune : StageKind::kTuneSequential;
        r.check_keys(s, path,
                     {"stage", "from", "as", "joints", "candidate", "optimizer", "cost_on"});
        if (auto c = r.scalar(s, "cost_on", path, false)) {
          if (*c == "tuned_joints")
            st.objective_on_tuned_joints = true;
          else if (*c == "all_joints")
            st.objective_on_tuned_joints = false;
          else
            r.error(s["cost_on"], path + ".cost_on",
                    "unknown value '" + *c + "'; allowed: tuned_joints, all_joints");
        }
        if (auto f = r.scalar(s, "from", path, true)) {
          st.from = *f;
          check_set(s["from"], path + ".from", st.from);
        }
        st.output = r.scalar(s, "as", path, false).value_or("tuned");
        if (const std::string why = file_name_problem(st.output); !why.empty())
          r.error(s["as"].IsDefined() ? s["as"] : s, path + ".as",
                  file_name_error("a controller set's name", why));
        if (known_sets.count(st.output) && st.output != st.from)
          r.error(
              s["as"].IsDefined() ? s["as"] : s, path + ".as",
              "controller set '" + st.output + "' already exists; name the tuned set with 'as:'");
        known_sets.insert(st.output);
        if (!s["joints"].IsDefined())
          r.error(s, path + ".joints", "required key 'joints' is missing");
        else
          st.joints = r.names(s["joints"], path + ".joints");
        if (st.kind == StageKind::kTune && st.joints.size() > 1)
          r.error(s["joints"], path + ".joints",
                  "a 'tune' stage tunes one controller on its joints together; for joint-by-joint "
                  "tuning use stage: tune_sequential");
        const YAML::Node cand = s["candidate"];
        if (!cand.IsDefined()) {
          r.error(s, path + ".candidate", "required key 'candidate' is missing");
        } else {
          st.candidate = r.component(cand, path + ".candidate", {"search", "seed_from_baseline"});
          if (cand.IsMap()) {
            if (auto b = r.number<bool>(cand, "seed_from_baseline", path + ".candidate", false,
                                        "true or false"))
              st.seed_from_baseline = *b;
            const YAML::Node search = cand["search"];
            const std::string spath = path + ".candidate.search";
            if (!search.IsDefined()) {
              r.error(cand, spath, "required key 'search' is missing (parameter: [lower, upper])");
            } else if (r.expect_map(search, spath, "parameter ranges")) {
              for (auto it = search.begin(); it != search.end(); ++it) {
                SearchParamSpec p;
                p.name = it->first.Scalar();
                p.mark = mark_of(it->second, file);
                const std::string ppath = spath + "." + p.name;
                const YAML::Node range = it->second;
                const bool shape_ok =
                    range.IsSequence() && (range.size() == 2 || range.size() == 3);
                double lo = 0, hi = 0;
                if (!shape_ok || !YAML::convert<double>::decode(range[0], lo) ||
                    !YAML::convert<double>::decode(range[1], hi)) {
                  r.error(range, ppath,
                          "expected [lower, upper] or [lower, upper, log], found " + render(range));
                  continue;
                }
                if (range.size() == 3) {
                  const std::string scale = range[2].Scalar();
                  if (scale == "log")
                    p.log = true;
                  else if (scale != "linear")
                    r.error(range[2], ppath, "unknown scale '" + scale + "'; allowed: linear, log");
                }
                p.lower = lo;
                p.upper = hi;
                if (!(lo < hi))
                  r.error(range, ppath,
                          "empty range " + render(range) +
                              "; the lower bound must be below the upper bound");
                else if (p.log && lo <= 0)
                  r.error(range, ppath,
                          "log range " + render(range) + " needs a positive lower bound");
                st.search.push_back(p);
              }
              if (search.size() == 0) r.error(search, spath, "the search block is empty");
            }
          }
        }
        const YAML::Node opt = s["optimizer"];
        if (!opt.IsDefined()) {
          r.error(s, path + ".optimizer", "required key 'optimizer' is missing");
        } else {
          st.optimizer = r.component(opt, path + ".optimizer", {"evaluations", "batch"});
          if (opt.IsMap()) {
            if (auto n = r.number<std::int64_t>(opt, "evaluations", path + ".optimizer", false,
                                                "an integer")) {
              if (*n < 1)
                r.error(opt["evaluations"], path + ".optimizer.evaluations",
                        "value " + std::to_string(*n) + " is out of range; allowed: >= 1");
              st.evaluations = *n;
            }
            if (auto q = r.number<std::int64_t>(opt, "batch", path + ".optimizer", false,
                                                "an integer")) {
              if (*q < 1)
                r.error(opt["batch"], path + ".optimizer.batch",
                        "value " + std::to_string(*q) + " is out of range; allowed: >= 1");
              st.batch = *q;
            }
          }
        }
      } else {
        r.error(
            s["stage"], path + ".stage",
            "unknown stage '" + *kind + "'; allowed: calibrate, tune, tune_sequential, compare");
        continue;
      }
      spec.study.push_back(std::move(st));
    }
  }
  if (!r.problems.empty()) throw InputError(r.problems);
  return spec;
}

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
          problems.push_back({mark, prefix + name,
                              why +
                                  " (relative paths are resolved against the spec file's folder " +
                                  base_dir.string() + ")"});
          given.set(name, p.string(), mark);  // reported: not "required parameter is missing" too
          continue;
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
      problems.push_back({mark, prefix + name, bad});
      continue;
    }
    const std::string why = check_value(*spec, value);
    if (!why.empty()) {
      problems.push_back({mark, prefix + name, why});
      continue;
    }
    given.set(name, std::move(value), mark);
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

void validate_spec(Spec& spec, const Registry& registry) {
  std::vector<Diagnostic> problems;
  validate_component(spec.plant, SIMTUNE_KIND_PLANT, registry, spec.dir, problems);
  for (auto& set : spec.controllers)
    for (auto& e : set.entries)
      validate_component(e.component, SIMTUNE_KIND_CONTROLLER, registry, spec.dir, problems);
  bool needs_objective = false;
  for (auto& st : spec.study) {
    if (st.kind == StageKind::kTune || st.kind == StageKind::kTuneSequential) {
      validate_component(st.candidate, SIMTUNE_KIND_CONTROLLER, registry, spec.dir, problems);
      validate_component(st.optimizer, SIMTUNE_KIND_OPTIMIZER, registry, spec.dir, problems);
      if (st.candidate.record) {
        for (const auto& p : st.search) {
          const ParamSpec* ps = st.candidate.record->schema.find(p.name);
          if (!ps)
            problems.push_back({p.mark, st.key_path + ".candidate.search." + p.name,
                                "'" + st.candidate.plugin + "' has no parameter '" + p.name + "'"});
          else if (!ps->tunable)
            problems.push_back(
                {p.mark, st.key_path + ".candidate.search." + p.name,
                 "parameter '" + p.name + "' of '" + st.candidate.plugin + "' is not tunable"});
        }
      }
      needs_objective = true;
    }
    if (st.kind == StageKind::kCompare) needs_objective = true;
  }
  if (spec.objective.plugin.empty() && needs_objective)
    problems.push_back({{spec.file.string(), 0, 0},
                        "objective",
                        "required key 'objective' is missing (tune and compare stages need it)"});
  else
    validate_component(spec.objective, SIMTUNE_KIND_OBJECTIVE, registry, spec.dir, problems);
  if (!problems.empty()) throw InputError(std::move(problems));
}

}  // namespace simtune
