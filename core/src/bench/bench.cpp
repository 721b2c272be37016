#include "bench/bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>

#include "exec/executor.hpp"
#include "exec/parallel.hpp"
#include "params/params_json.hpp"
#include "simtune/input.hpp"
#include "simtune/version.hpp"
#include "spec/cases.hpp"
#include "spec/file_names.hpp"
#include "spec/spec_reader.hpp"
#include "store/journal.hpp"
#include "store/summary.hpp"
#include "study/case_table.hpp"
#include "study/seeds.hpp"
#include "study/study.hpp"
#include "trial/set_json.hpp"
#include "trial/trial_factories.hpp"
#include "trial/trial_record.hpp"

namespace simtune {

namespace fs = std::filesystem;

Suite load_suite(const fs::path& file_in, const Registry& registry) {
  Suite suite;
  std::error_code ec;
  const std::string file = file_in.string();
  if (!fs::exists(file_in, ec)) throw InputError({{{file, 0, 0}, "", "suite file does not exist"}});
  suite.file = fs::absolute(file_in).lexically_normal();
  suite.dir = suite.file.parent_path();
  const std::string text = read_input_file(file, "suite");
  suite.hash = fnv1a_hex(text);
  // The spec's reader: the same messages for the same mistakes in both file kinds.
  SpecReader r(file, "suite");
  const YAML::Node root = yaml_node(parse_yaml_tree(text, file));
  std::vector<Diagnostic>& problems = r.problems;
  if (!root.IsMap()) throw InputError({{{file, 1, 1}, "", "a suite is a YAML map"}});
  r.check_keys(root, "",
               {"suite_version", "name", "description", "seed", "seeds", "plant", "objective",
                "episode", "grid", "cases"});
  int version = 0;
  if (!root["suite_version"].IsDefined() ||
      !YAML::convert<int>::decode(root["suite_version"], version) || version != 1)
    r.error(root["suite_version"].IsDefined() ? root["suite_version"] : root, "suite_version",
            "expected suite_version: 1");
  suite.name = r.scalar(root, "name", "", false).value_or(suite.file.stem().string());
  if (const std::string why = file_name_problem(suite.name); !why.empty())
    r.error(
        root["name"].IsDefined() ? root["name"] : root, "name",
        file_name_error("a suite's name (the suite file's name when 'name' is not given)", why));
  suite.description = r.scalar(root, "description", "", false).value_or("");
  suite.seed = r.number<std::uint64_t>(root, "seed", "", false, "a non-negative integer")
                   .value_or(suite.seed);
  suite.seeds = r.seeds(root, "");
  if (root["plant"].IsDefined())
    suite.plant = r.component(root["plant"], "plant", {});
  else
    r.error(root, "plant", "required key 'plant' is missing");
  if (root["objective"].IsDefined())
    suite.objective = r.component(root["objective"], "objective", {});
  else
    r.error(root, "objective", "required key 'objective' is missing");
  // The same reader as a spec's episode block: unknown keys and out-of-range values are errors.
  if (const YAML::Node ep = root["episode"]; ep.IsDefined())
    read_episode_settings(ep, file, suite.episode, problems);

  for (CaseSpec& c : read_cases(r, root, "")) {
    SuiteCase sc;
    static_cast<CaseSpec&>(sc) = std::move(c);
    suite.cases.push_back(std::move(sc));
  }
  if (suite.cases.empty() && problems.empty()) {
    SuiteCase c;
    c.name = "base";
    suite.cases.push_back(c);
  }
  if (!problems.empty()) throw InputError(std::move(problems));

  // Validate the plugins and every case's plant parameters.
  try {
    suite.plant.record = &registry.find(SIMTUNE_KIND_PLANT, suite.plant.plugin);
  } catch (const PluginLoadError& e) {
    throw InputError({{suite.plant.mark, "plant.plugin",
                       "unknown plant plugin '" + suite.plant.plugin +
                           "'; available: " + e.available + registry.refused_libraries()}});
  }
  try {
    suite.objective.record = &registry.find(SIMTUNE_KIND_OBJECTIVE, suite.objective.plugin);
  } catch (const PluginLoadError& e) {
    throw InputError({{suite.objective.mark, "objective.plugin",
                       "unknown objective plugin '" + suite.objective.plugin +
                           "'; available: " + e.available + registry.refused_libraries()}});
  }
  suite.objective.params =
      read_parameters(suite.objective, suite.objective.record->schema, suite.dir, problems);
  for (std::size_t i = 0; i < suite.cases.size(); ++i) {
    auto& c = suite.cases[i];
    c.plant = suite.plant;
    c.plant.key_path = "cases[" + c.name + "].plant";
    for (const auto& [k, v] : c.overrides) override_parameter(c.plant.raw, k, v);
    c.plant.params = read_parameters(c.plant, c.plant.record->schema, suite.dir, problems);
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  return suite;
}

std::vector<BenchEntry> load_bench_controllers(const std::vector<std::string>& args,
                                               const Registry& registry, const PlantInfo& info) {
  std::vector<BenchEntry> out;
  std::vector<std::string> arg_of;  // the --controllers argument of each entry of `out`
  std::vector<Diagnostic> problems;
  for (const auto& arg : args) {
    std::error_code ec;
    const fs::path p(arg);
    if (fs::is_directory(p, ec)) {
      const fs::path summary_file = p / "summary.json";
      if (!fs::exists(summary_file, ec)) {
        problems.push_back({{arg, 0, 0},
                            "--controllers",
                            "not a run directory (no summary.json); run a spec into it first"});
        continue;
      }
      nlohmann::json summary;
      try {
        std::ifstream in(summary_file);
        summary = nlohmann::json::parse(in);
      } catch (const std::exception& e) {
        problems.push_back(
            {{summary_file.string(), 0, 0}, "", std::string("unreadable: ") + e.what()});
        continue;
      }
      SetsSummary sets;
      try {
        sets = sets_of_summary(summary);
      } catch (const nlohmann::json::exception& e) {
        problems.push_back({{summary_file.string(), 0, 0},
                            "sets",
                            summary.contains("sets")
                                ? std::string("malformed controller sets: ") + e.what()
                                : std::string("the run directory holds no controller sets (did the "
                                              "run finish a stage?)")});
        continue;
      }
      for (const auto& [name, members] : sets) {
        // A set's name keys its journal rows and its table row: it cannot be empty.
        if (const std::string why = file_name_problem(name); !why.empty()) {
          problems.push_back({{summary_file.string(), 0, 0},
                              "sets." + name,
                              file_name_error("a controller set's name", why)});
          continue;
        }
        try {
          out.push_back({resolve_set(name, members, registry, info, summary_file.string()),
                         p.filename().string()});
          arg_of.push_back(arg);
        } catch (const InputError& e) {
          for (const auto& d : e.diagnostics()) problems.push_back(d);
        }
      }
    } else if (fs::is_regular_file(p, ec)) {
      try {
        const ValidatedSpec spec = validate_spec(load_spec(p), registry);
        TrialFactory factory(spec, registry);
        for (const auto& s : spec->controllers) {
          ResolvedSet set = factory.resolve(s);
          bool needs = false;
          for (const auto& m : set.members) {
            auto c = registry.create<Controller>(*m.record, m.params);
            c->bind(info, m.channels);
            needs = needs || wants_calibration(*c) != nullptr;
          }
          if (needs) {
            problems.push_back({s.mark, "controllers." + s.name,
                                "set '" + s.name +
                                    "' needs calibration; run the spec first "
                                    "(simtune run) and pass its run directory"});
            continue;
          }
          out.push_back({std::move(set), p.stem().string()});
          arg_of.push_back(arg);
        }
      } catch (const InputError& e) {
        for (const auto& d : e.diagnostics()) problems.push_back(d);
      }
    } else {
      problems.push_back({{arg, 0, 0}, "--controllers", "no such spec file or run directory"});
    }
  }
  // Names must be unique: prefix with the origin where two sources give the same name. Two
  // sources of one origin (the same folder twice, or two folders of one base name) would still
  // share a name, and with it their journal rows and their table row: refused.
  std::map<std::string, int> count;
  for (const auto& e : out) ++count[e.set.name];
  for (auto& e : out)
    if (count[e.set.name] > 1) e.set.name = e.origin + "/" + e.set.name;
  std::map<std::string, std::size_t> first_of;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const auto [it, fresh] = first_of.emplace(out[i].set.name, i);
    if (!fresh)
      problems.push_back({{arg_of[i], 0, 0},
                          "--controllers",
                          "its set '" + out[i].set.name + "' would have the name of a set of " +
                              arg_of[it->second] +
                              " (the same source given twice, or two sources of one base name); "
                              "a set's name keys its results: pass each source once, and give "
                              "sources of one base name different names"});
  }
  if (!problems.empty()) throw InputError(std::move(problems));
  if (out.empty())
    throw InputError({{{"", 0, 0}, "--controllers", "no controller sets to benchmark"}});
  return out;
}

std::vector<ValidatedSpec> suite_case_specs(const Suite& suite) {
  std::vector<ValidatedSpec> specs;
  for (std::size_t i = 0; i < suite.cases.size(); ++i) {
    Spec s;
    s.file = suite.file;
    s.dir = suite.dir;
    s.name = suite.name;
    s.seed = suite.seed;
    s.plant = suite.cases[i].plant;
    s.objective = suite.objective;
    s.episode = suite.episode;
    s.controller_overrides = suite.cases[i].controller_overrides;
    specs.push_back(ValidatedSpec(std::move(s)));
  }
  return specs;
}

std::uint64_t bench_episode_seed(const Suite& suite, std::size_t case_index,
                                 std::int64_t seed_index) {
  return derive_seed(suite.seed, {hash_name(suite.cases.at(case_index).name),
                                  static_cast<std::uint64_t>(seed_index)});
}

namespace {

// Per set, over every case and seed: trials, failures, the cost's mean, median and worst, the
// mean of the tracking metrics and the largest peak effort, and the change of the mean cost
// against the baseline set's.
std::vector<BenchTableRow> bench_table(const std::vector<BenchEntry>& entries,
                                       const std::vector<TrialRecord>& records,
                                       const std::string& baseline) {
  const std::vector<std::pair<std::string, bool>> families = {{"iae", false},
                                                              {"overshoot", true},
                                                              {"settling_time", true},
                                                              {"peak_error_after_events", true},
                                                              {"peak_effort", true}};
  std::vector<BenchTableRow> table;
  std::map<std::string, double> mean_cost;
  for (const auto& e : entries) {
    std::vector<double> costs;
    std::int64_t failures = 0;
    std::map<std::string, std::vector<double>> fam;
    for (const auto& r : records) {
      if (r.controller_set != e.set.name) continue;
      if (!r.ok) {
        ++failures;
        continue;
      }
      costs.push_back(r.cost);
      for (const auto& [f, use_max] : families) {
        const double v = metric_family(r.metrics, f, use_max);
        if (std::isfinite(v)) fam[f].push_back(v);
      }
    }
    BenchTableRow& row = table.emplace_back();
    row.controller_set = e.set.name;
    row.origin = e.origin;
    row.trials = static_cast<std::int64_t>(costs.size()) + failures;
    row.failures = failures;
    const CostStatistics stats = cost_statistics(costs);
    row.cost_mean = stats.mean;
    row.cost_median = stats.median;
    row.cost_worst = stats.worst;
    if (stats.mean) mean_cost[e.set.name] = *stats.mean;
    for (const auto& [f, use_max] : families) {
      const auto& v = fam[f];
      if (v.empty()) continue;
      if (f == "peak_effort") {
        row.metrics[f + "_max"] = *std::max_element(v.begin(), v.end());
      } else {
        double s = 0;
        for (double x : v) s += x;
        row.metrics[f + "_mean"] = s / static_cast<double>(v.size());
      }
    }
  }
  for (auto& row : table) {
    const std::string& n = row.controller_set;
    if (mean_cost.count(n) && mean_cost.count(baseline) && mean_cost[baseline] != 0)
      row.cost_change_vs_baseline =
          (mean_cost[n] - mean_cost[baseline]) / std::abs(mean_cost[baseline]);
  }
  return table;
}

}  // namespace

BenchSummary run_bench(const Suite& suite, const std::vector<BenchEntry>& entries,
                       const Registry& registry, const BenchOptions& options_in) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  BenchOptions options = options_in;
  if (options.jobs == 0) options.jobs = default_jobs();
  // Every check before anything is written or run: the baseline, the folder.
  if (entries.empty()) throw InputError({{{"", 0, 0}, "--controllers", "no controller sets"}});
  const std::string baseline =
      options.baseline.empty() ? entries.front().set.name : options.baseline;
  bool baseline_found = false;
  for (const auto& e : entries) baseline_found = baseline_found || e.set.name == baseline;
  if (!baseline_found) {
    std::string list;
    for (const auto& e : entries) list += (list.empty() ? "" : ", ") + e.set.name;
    throw InputError(
        {{{"", 0, 0}, "--baseline", "no controller set named '" + baseline + "'; sets: " + list}});
  }
  // The cases' controller beliefs against the controllers of the sets compared.
  std::vector<const PluginRecord*> controllers;
  for (const auto& e : entries)
    for (const auto& m : e.set.members) controllers.push_back(m.record);
  std::vector<Diagnostic> problems;
  for (const auto& c : suite.cases)
    check_controller_overrides(c.controller_overrides, controllers, problems);
  if (!problems.empty()) throw InputError(std::move(problems));
  if (!options.resume) check_new_run_folder(options.out_dir, options.force, "bench");
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) throw RuntimeFailure("cannot create " + options.out_dir.string() + ": " + ec.message());
  // The journal is keyed to the suite and to the controller sets compared.
  std::string names;
  for (const auto& e : entries) names += e.set.name + ";";
  const std::string key = fnv1a_hex(suite.hash + names);
  const fs::path journal_file = options.out_dir / "journal.sqlite";
  const RunFolderLock lock(options.out_dir);
  std::vector<ValidatedSpec> specs = suite_case_specs(suite);
  std::vector<InputComponent> components = {
      {"objective", suite.objective.record, &suite.objective.params}};
  for (const ValidatedSpec& s : specs)
    components.push_back({s->plant.key_path, s->plant.record, &s->plant.params});
  for (const auto& e : entries)
    for (std::size_t i = 0; i < e.set.members.size(); ++i)
      components.push_back({"sets." + e.set.name + "[" + std::to_string(i) + "]",
                            e.set.members[i].record, &e.set.members[i].params});
  Journal journal =
      options.resume
          ? Journal::resume(journal_file, key, suite.seed, "bench", input_fingerprints(components))
          : Journal::create(journal_file, key, suite.seed, "bench", input_fingerprints(components));

  const TrialFactories factories(std::move(specs), registry);  // factory i = case i
  const PlantInfo& info = factories.front().plant_info();

  struct Job {
    std::size_t c, s, k;  // case, set, seed index
  };
  std::vector<Job> jobs;
  for (std::size_t c = 0; c < suite.cases.size(); ++c)
    for (std::int64_t k = 0; k < suite.seeds; ++k)
      for (std::size_t s = 0; s < entries.size(); ++s)
        jobs.push_back({c, s, static_cast<std::size_t>(k)});
  std::vector<TrialRecord> records(jobs.size());
  const std::vector<const TrialFactory*> factory_ptrs = factories.pointers();
  auto executor = options.make_executor ? options.make_executor(factory_ptrs, options.jobs)
                                        : make_local_executor(factory_ptrs, options.jobs);
  const std::size_t chunk = std::max<std::size_t>(1, executor->width() * 2);
  for (std::size_t begin = 0; begin < jobs.size(); begin += chunk) {
    const std::size_t end = std::min(jobs.size(), begin + chunk);
    std::vector<TrialTask> tasks;
    std::vector<std::size_t> index_of;
    for (std::size_t i = begin; i < end; ++i) {
      const Job& j = jobs[i];
      const auto& sc = suite.cases[j.c];
      const auto& set = entries[j.s].set;
      if (auto saved = journal.find(0, "", static_cast<std::int64_t>(j.k), sc.name, set.name)) {
        records[i] = *saved;
        continue;
      }
      // The same episode seed for every set on a case: equal terms.
      TrialTask& task = tasks.emplace_back();
      task.factory = j.c;
      task.set = set;
      task.seed = bench_episode_seed(suite, j.c, static_cast<std::int64_t>(j.k));
      index_of.push_back(i);
    }
    executor->evaluate(tasks);
    for (std::size_t n = 0; n < tasks.size(); ++n) {
      const std::size_t i = index_of[n];
      const Job& j = jobs[i];
      const auto& sc = suite.cases[j.c];
      const TrialResult& res = tasks[n].result;
      TrialRecord& r = records[i];
      r.stage_index = 0;
      r.stage = "bench";
      r.trial = static_cast<std::int64_t>(j.k);
      r.case_name = sc.name;
      r.controller_set = entries[j.s].set.name;
      nlohmann::json overrides = nlohmann::json::object();
      for (const auto& [k, v] : sc.overrides) overrides[k] = flow_text(v);
      for (const auto& o : sc.controller_overrides)
        overrides["controller." + o.key] = flow_text(o.value);
      r.parameters = overrides;
      fill_result(r, res);
    }
    for (std::size_t i = begin; i < end; ++i) journal.record(records[i]);
    if (options.progress) {
      const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
      std::cerr << "[bench " << suite.name << "] " << end << "/" << jobs.size() << " trials, ETA "
                << static_cast<long>(elapsed / static_cast<double>(end) *
                                     static_cast<double>(jobs.size() - end))
                << " s\n";
    }
  }

  // Aggregate per set.
  BenchSummary summary;
  summary.name = suite.name;
  summary.description = suite.description;
  summary.suite_file = suite.file.string();
  summary.spec_hash = key;
  summary.seed = suite.seed;
  summary.seeds = suite.seeds;
  summary.simtune_version = kVersion;
  summary.plant.plugin = suite.plant.plugin;
  for (const auto& c : info.channels) summary.plant.channels.push_back({c.name, c.effort_limit});
  summary.objective = {suite.objective.plugin, to_json(suite.objective.params)};
  summary.baseline = baseline;
  for (const auto& c : suite.cases) {
    BenchCaseSummary& cs = summary.cases.emplace_back();
    cs.name = c.name;
    for (const auto& [k, v] : c.overrides) cs.overrides[k] = flow_text(v);
    for (const auto& o : c.controller_overrides)
      cs.overrides["controller." + o.key] = flow_text(o.value);
  }
  summary.table = bench_table(entries, records, baseline);
  for (const auto& r : records)
    summary.results.push_back(CaseEpisodeSummary::of(r, r.trial, std::nullopt));
  for (const auto& e : entries) summary.sets[e.set.name] = describe_set(e.set, info);
  summary.trials = journal.count();
  summary.jobs = options.jobs;
  summary.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  write_summary(options.out_dir, summary);
  return summary;
}

}  // namespace simtune
