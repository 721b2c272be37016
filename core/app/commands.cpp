#include "commands.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <boost/dll/runtime_symbol_info.hpp>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "api/plugin_json.hpp"
#include "bench/bench.hpp"
#include "bench_traces.hpp"
#ifdef SIMTUNE_HAVE_MPI
#include "exec/mpi_executor.hpp"
#endif
#include "exec/isolated_executor.hpp"
#include "params/params_json.hpp"
#include "plugin/plugin_argument.hpp"
#include "simtune/input.hpp"
#include "simtune/input_reader.hpp"
#include "spec/spec.hpp"
#include "spec/stage_kind.hpp"
#include "study/study.hpp"
#include "text/tables.hpp"

namespace simtune::cli {

namespace fs = std::filesystem;

namespace {

void print_diagnostics(const InputError& e) {
  for (const auto& d : e.diagnostics()) std::cerr << "error: " << terminal_safe(d.str()) << '\n';
  std::cerr << e.diagnostics().size() << " error(s)\n";
}

std::unique_ptr<Registry> load_registry(const GlobalOptions& g) {
  RegistryOptions options = g.registry;
  options.probe_in_child = options.probe_in_child || g.isolate;  // run --isolate: loading too
  auto registry = std::make_unique<Registry>(options);
  registry->discover();
  return registry;
}

std::string bounds_text(const ParamSpec& p) {
  if (!p.allowed.empty()) {
    std::string out;
    for (const auto& a : p.allowed) out += (out.empty() ? "" : "|") + a;
    return out;
  }
  if (!p.min && !p.max) return "";
  return "[" + (p.min ? format_number(*p.min) : std::string("-inf")) + ", " +
         (p.max ? format_number(*p.max) : std::string("inf")) + "]";
}

}  // namespace

int cmd_plugins(const GlobalOptions& g) {
  auto registry_ptr = load_registry(g);
  Registry& registry = *registry_ptr;
  if (g.json) {
    std::cout << plugins_json(registry).dump(2) << '\n';
    return kExitOk;
  }
  if (g.verbose) {
    std::cout << "Search path (in order):\n";
    for (const auto& d : registry.search_dirs()) {
      const std::string why = search_dir_problem(d.path);
      std::cout << "  " << d.path.string() << "  (" << d.origin << (why.empty() ? "" : ", " + why)
                << ")\n";
    }
    std::cout << '\n';
  }
  Table t;
  t.header = {"name", "kind", "version", "summary"};
  if (g.verbose) t.header.push_back("library");
  for (const auto& r : registry.plugins()) {
    std::vector<std::string> row = {r.name, kind_name(r.kind), r.version, r.summary};
    if (g.verbose) row.push_back(r.library);
    t.rows.push_back(row);
  }
  std::cout << t.str();
  if (!registry.problems().empty()) {
    std::cout << '\n'
              << registry.problems().size() << " librar"
              << (registry.problems().size() == 1 ? "y" : "ies") << " could not be loaded:\n";
    for (const auto& p : registry.problems())
      std::cout << "  " << p.file << ": " << p.reason << '\n';
  }
  return kExitOk;
}

int cmd_describe(const GlobalOptions& g, const std::string& name) {
  auto registry_ptr = load_registry(g);
  Registry& registry = *registry_ptr;
  PluginArgument arg;
  try {
    arg = parse_plugin_argument(name, "describe");
  } catch (const InputError& e) {
    print_diagnostics(e);
    return kExitBadInput;
  }
  const PluginRecord* r = registry.find_any(arg.plugin);
  if (!r) {
    std::string available;
    for (const auto& p : registry.plugins()) available += (available.empty() ? "" : ", ") + p.name;
    std::cerr << "error: no plugin named '" << arg.plugin << "'; available: " << available << '\n';
    return kExitBadInput;
  }
  if (!arg.settings.empty() && r->kind != plugin_detail::kind_of<Problem>()) {
    std::cerr << "error: parameters after the name (" << name
              << ") are read only for Problem plugins; " << r->name << " is of kind "
              << kind_name(r->kind) << '\n';
    return kExitBadInput;
  }
  nlohmann::json problem;
  try {
    problem = describe_problem(registry, *r, arg);
  } catch (const InputError& e) {
    print_diagnostics(e);
    return kExitBadInput;
  } catch (const ParameterError& e) {
    std::cerr << "error: " << name << ": " << e.key() << ": " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "error: problem " << name << " could not be built: " << e.what() << '\n';
    return kExitFailed;
  }
  if (g.json) {
    std::cout << describe_record_json(*r, problem).dump(2) << '\n';
    return kExitOk;
  }
  std::cout << r->name << " (" << kind_name(r->kind) << ", version " << r->version << ")\n"
            << "  " << r->summary << "\n  library: " << r->library << "\n\n";
  Table t;
  t.header = {"parameter", "type", "default", "unit", "allowed", "tunable", "description"};
  for (const auto& p : r->schema.params()) {
    std::string def = p.required() ? "(required)" : to_string(p.default_value);
    t.rows.push_back({p.name, to_string(p.type), def, p.unit, bounds_text(p),
                      p.tunable ? (p.scale == Scale::kLog ? "yes (log)" : "yes") : "", p.doc});
  }
  std::cout << t.str();
  if (!problem.is_null()) {
    std::cout << "\nProblem " << name << ": " << problem["dimensions"].size() << " dimensions\n";
    Table d;
    d.header = {"dimension", "lower", "upper", "scale"};
    for (const auto& dim : problem["dimensions"])
      d.rows.push_back({dim["name"].get<std::string>(), format_number(dim["lower"].get<double>()),
                        format_number(dim["upper"].get<double>()),
                        dim["scale"].get<std::string>()});
    std::cout << d.str() << "known minimum: "
              << (problem["known_minimum"].is_null()
                      ? std::string("unknown")
                      : format_number(problem["known_minimum"].get<double>()))
              << '\n';
  }
  return kExitOk;
}

namespace {
// Loads and validates a spec; prints every error and returns nullopt on bad input.
std::optional<ValidatedSpec> prepare(const std::string& spec_file, const Registry& registry) {
  Spec spec;
  try {
    spec = load_spec(spec_file);
  } catch (const InputError& e) {
    print_diagnostics(e);
    return std::nullopt;
  }
  try {
    return validate_spec(std::move(spec), registry);
  } catch (const InputError& e) {
    print_diagnostics(e);
    return std::nullopt;
  }
}

// The latest compare result of every set, `order` first (the last compare stage's sets, so the
// change column reads its second set against its first, the stage's baseline).
void print_compare_table(const std::map<std::string, EpisodeSummary>& compare,
                         const std::vector<std::string>& order) {
  if (compare.empty()) return;
  std::vector<std::string> sets;
  for (const auto& name : order)
    if (compare.count(name) && std::find(sets.begin(), sets.end(), name) == sets.end())
      sets.push_back(name);
  for (const auto& [name, _] : compare)
    if (std::find(sets.begin(), sets.end(), name) == sets.end()) sets.push_back(name);
  std::vector<std::string> rows;
  for (const auto& s : sets)
    for (const auto& [k, _] : compare.at(s).metrics.items())
      if (k.rfind("cost.", 0) == 0 && std::find(rows.begin(), rows.end(), k) == rows.end())
        rows.push_back(k);
  Table t;
  t.header = {"J"};
  for (const auto& s : sets) t.header.push_back(s);
  if (sets.size() >= 2) t.header.push_back("change");
  t.right_align = std::vector<bool>(t.header.size(), true);
  t.right_align[0] = false;
  auto value = [&](const std::string& set, const std::string& row) {
    const EpisodeSummary& e = compare.at(set);
    if (row == "total") return e.cost.value_or(std::nan(""));
    const auto& m = e.metrics;
    return m.contains(row) && m[row].is_number() ? m[row].get<double>() : std::nan("");
  };
  rows.push_back("total");
  for (const auto& row : rows) {
    std::vector<std::string> cells = {row == "total" ? "total" : row.substr(5)};
    for (const auto& s : sets) cells.push_back(format_number(value(s, row)));
    if (sets.size() >= 2) {
      const double a = value(sets[0], row), b = value(sets[1], row);
      cells.push_back(format_percent(a != 0 ? (b - a) / std::abs(a) : std::nan("")));
    }
    t.rows.push_back(cells);
  }
  std::cout << "\nCost J per joint (" << sets[0] << (sets.size() >= 2 ? " vs " + sets[1] : "")
            << "):\n"
            << t.str();
}

// What `simtune run` prints of its summary: calibration tables, tuning results, the compare table.
void print_run_summary(const RunSummary& summary, const fs::path& out_dir) {
  std::vector<std::string> compare_order;
  for (const StageResult& st : summary.stages) {
    const StageKind* kind = find_stage_kind(st.stage);
    if (kind && kind->print && st.body.has_value()) kind->print(std::cout, st);
    // The run's compare table (every set's latest compare result) reads the last compare stage's
    // sets in their order.
    if (const auto* compare = std::any_cast<CompareStageSummary>(&st.body))
      compare_order = compare->controllers;
  }
  print_compare_table(summary.compare, compare_order);
  const std::int64_t calibration_episodes = summary.calibration_episodes.value_or(0);
  std::cout << "\n"
            << summary.trials << " trials"
            << (calibration_episodes > 0
                    ? " and " + std::to_string(calibration_episodes) + " calibration episodes"
                    : std::string())
            << " in " << format_number(summary.wall_seconds, 4) << " s; results in "
            << out_dir.string() << "\n";
}
}  // namespace

namespace {
// A suite file is told from a spec by its `suite_version` key; anything unreadable (not a regular
// file, too large, not YAML the parser can finish) goes down the spec path, whose loader reports
// the problem with its location. Read through the input reader, never YAML::LoadFile, which
// would wait forever on a FIFO and loop on text yaml-cpp 0.7 cannot read on.
bool is_suite_file(const std::string& file) {
  try {
    InputReader reader("spec");
    return !reader.load(file)["suite_version"].missing();
  } catch (const std::exception&) {
    return false;
  }
}

// Validates a suite: the plant's and the objective's parameters against their schemas
// (load_suite), then builds every case's plant and, in each case's trial factory, the objective
// to ask how many samples it needs (an objective whose constructor throws is not reported here:
// docs/spec.md).
int check_suite(const std::string& suite_file, Registry& registry) {
  try {
    const Suite suite = load_suite(suite_file, registry);
    for (const ValidatedSpec& spec : suite_case_specs(suite)) TrialFactory factory(spec, registry);
    std::cout << suite_file << ": ok (suite, " << suite.cases.size() << " cases)\n";
    return kExitOk;
  } catch (const InputError& e) {
    print_diagnostics(e);
    return kExitBadInput;
  }
}
}  // namespace

int cmd_check(const GlobalOptions& g, const std::string& spec_file) {
  auto registry_ptr = load_registry(g);
  Registry& registry = *registry_ptr;
  if (is_suite_file(spec_file)) return check_suite(spec_file, registry);
  const std::optional<ValidatedSpec> spec = prepare(spec_file, registry);
  if (!spec) return kExitBadInput;
  try {
    RunOptions options;
    Study study(*spec, registry, options);  // builds the plant and resolves joints
  } catch (const InputError& e) {
    print_diagnostics(e);
    return kExitBadInput;
  }
  std::cout << spec_file << ": ok (" << (*spec)->study.size() << " stages, "
            << (*spec)->controllers.size() << " controller sets)\n";
  return kExitOk;
}

int cmd_run(const GlobalOptions& g, const std::string& spec_file, const std::string& out_dir,
            bool resume, std::size_t jobs, bool traces, std::optional<std::uint64_t> seed) {
  auto registry_ptr = load_registry(g);
  Registry& registry = *registry_ptr;
  std::optional<ValidatedSpec> prepared = prepare(spec_file, registry);
  if (!prepared) return kExitBadInput;
  ValidatedSpec& spec = *prepared;
  // Every seed of a run (episodes, calibration, optimisers, cases) is derived from this one when
  // the study starts, so replacing it here is the same as editing the spec's `seed:`.
  if (seed) spec.reseed(*seed);
  RunOptions options;
  options.out_dir = out_dir.empty() ? fs::path("out") / spec->name : fs::path(out_dir);
  options.resume = resume;
  options.jobs = jobs;
  options.write_traces = traces;
  options.force = g.force;
#ifdef SIMTUNE_HAVE_MPI
  options.make_executor = simtune::mpi::executor_factory();  // empty unless under mpirun
#endif
  if (g.isolate)
    options.make_executor = [timeout = spec->episode.trial_timeout](
                                std::vector<const TrialFactory*> factories, std::size_t n) {
      return make_isolated_executor(std::move(factories), n, timeout);
    };
  RunSummary summary;
  bool failed = false;
  try {
    Study study(spec, registry, options);
    std::cerr << "simtune: running '" << terminal_safe(spec->name) << "' into "
              << terminal_safe(options.out_dir.string()) << '\n';
    summary = study.run();
    failed = study.had_failures();
  } catch (const InputError& e) {
    print_diagnostics(e);
    return kExitBadInput;
  } catch (const RuntimeFailure& e) {
    std::cerr << "error: " << terminal_safe(e.what(), true) << '\n';
    return kExitFailed;
  }
  print_run_summary(summary, options.out_dir);
  return failed ? kExitFailed : kExitOk;
}

int cmd_report(const GlobalOptions& g, const std::string& dir) {
  (void)g;
  std::error_code ec;
  if (!fs::is_directory(dir, ec) || !fs::exists(fs::path(dir) / "summary.json", ec)) {
    std::cerr << "error: " << dir << " is not a run or bench directory (no summary.json)\n";
    return kExitBadInput;
  }
  const fs::path exe = boost::dll::program_location().string();
  std::vector<fs::path> candidates = {
      exe.parent_path().parent_path() / SIMTUNE_REPORT_SCRIPT_INSTALL_SUBDIR,
      SIMTUNE_REPORT_SCRIPT_BUILD};
  fs::path script;
  for (const auto& c : candidates)
    if (fs::exists(c, ec)) {
      script = c;
      break;
    }
  if (script.empty()) {
    std::cerr << "error: the report script is missing (looked in " << candidates[0].string()
              << " and " << candidates[1].string() << ")\n";
    return kExitFailed;
  }
  const char* env_python = std::getenv("SIMTUNE_PYTHON");
  const std::string python = env_python && *env_python ? env_python : "/usr/bin/python3";
  if (::access(python.c_str(), X_OK) != 0) {
    std::cerr << "error: " << python
              << " not found; install python3 and python3-matplotlib (scripts/setup.sh), or set "
                 "SIMTUNE_PYTHON\n";
    return kExitFailed;
  }
  const pid_t pid = ::fork();
  if (pid == 0) {
    // "--": a run folder named like an option ("-q") is still the folder.
    ::execl(python.c_str(), python.c_str(), script.c_str(), "--", dir.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!WIFEXITED(status)) return kExitFailed;
  const int code = WEXITSTATUS(status);
  return code == 0 ? kExitOk : (code == 2 ? kExitBadInput : kExitFailed);
}

}  // namespace simtune::cli

namespace simtune::cli {

int cmd_bench(const GlobalOptions& g, const std::string& suite_file,
              const std::vector<std::string>& controllers, const std::string& baseline,
              const std::string& out_dir, std::size_t jobs, bool resume,
              const std::vector<std::string>& trace_cases) {
  auto registry_ptr = load_registry(g);
  Registry& registry = *registry_ptr;
  Suite suite;
  std::vector<BenchEntry> entries;
  std::vector<std::size_t> traced;
  try {
    suite = load_suite(suite_file, registry);
    traced = select_trace_cases(suite, trace_cases);
    // The first case's plant tells the controller sets which channels exist.
    const std::vector<ValidatedSpec> case_specs = suite_case_specs(suite);
    TrialFactory factory(case_specs.front(), registry);
    entries = load_bench_controllers(controllers, registry, factory.plant_info());
  } catch (const InputError& e) {
    print_diagnostics(e);
    return kExitBadInput;
  }
  BenchOptions options;
  options.out_dir = out_dir.empty() ? fs::path("out") / ("bench-" + suite.name) : fs::path(out_dir);
  options.jobs = jobs;
  options.resume = resume;
  options.baseline = baseline;
  options.force = g.force;
#ifdef SIMTUNE_HAVE_MPI
  options.make_executor = simtune::mpi::executor_factory();  // empty unless under mpirun
#endif
  if (g.isolate)
    options.make_executor = [timeout = suite.episode.trial_timeout](
                                std::vector<const TrialFactory*> factories, std::size_t n) {
      return make_isolated_executor(std::move(factories), n, timeout);
    };
  std::cerr << "simtune: bench '" << suite.name << "': " << suite.cases.size() << " cases x "
            << suite.seeds << " seeds x " << entries.size() << " controller sets into "
            << options.out_dir.string() << '\n';
  BenchSummary summary;
  try {
    summary = run_bench(suite, entries, registry, options);
    if (!traced.empty())
      std::cerr << "simtune: recording the traces of " << traced.size() << " case"
                << (traced.size() == 1 ? "" : "s") << " into "
                << (options.out_dir / "traces").string() << '\n';
    record_bench_traces(suite, entries, registry, traced, options.out_dir, summary, jobs,
                        options.make_executor);
  } catch (const InputError& e) {
    print_diagnostics(e);
    return kExitBadInput;
  } catch (const RuntimeFailure& e) {
    std::cerr << "error: " << terminal_safe(e.what(), true) << '\n';
    return kExitFailed;
  }
  if (g.json) {
    std::cout << nlohmann::json(summary.table).dump(2) << '\n';
    return kExitOk;
  }
  Table t;
  t.header = {"controller set",
              "trials",
              "failures",
              "J mean",
              "J median",
              "J worst",
              "vs " + summary.baseline,
              "IAE",
              "overshoot",
              "settling [s]",
              "peak err after events",
              "peak torque"};
  t.right_align = std::vector<bool>(t.header.size(), true);
  t.right_align[0] = false;
  auto num = [](const std::optional<double>& v) {
    return v ? format_number(*v, 4) : std::string("-");
  };
  auto metric = [&](const BenchTableRow& row, const char* key) {
    const auto it = row.metrics.find(key);
    return num(it == row.metrics.end() ? std::nullopt : std::optional<double>(it->second));
  };
  bool any_failed = false;
  for (const BenchTableRow& row : summary.table) {
    t.rows.push_back(
        {row.controller_set, std::to_string(row.trials), std::to_string(row.failures),
         num(row.cost_mean), num(row.cost_median), num(row.cost_worst),
         row.cost_change_vs_baseline ? format_percent(*row.cost_change_vs_baseline) : "-",
         metric(row, "iae_mean"), metric(row, "overshoot_mean"), metric(row, "settling_time_mean"),
         metric(row, "peak_error_after_events_mean"), metric(row, "peak_effort_max")});
    any_failed = any_failed || row.failures > 0;
  }
  std::cout << t.str() << '\n'
            << summary.trials << " trials in " << format_number(summary.wall_seconds, 4)
            << " s; results in " << options.out_dir.string() << '\n';
  return any_failed ? kExitFailed : kExitOk;
}

}  // namespace simtune::cli

#ifdef SIMTUNE_HAVE_MPI
namespace simtune::cli {

int serve_run_trials(mpi::Session& session, const GlobalOptions& g, const std::string& spec_file) {
  return session.serve([&] {
    mpi::WorkerLoad load;
    load.registry = std::make_unique<Registry>(g.registry);
    load.registry->discover();
    load.factories = std::make_unique<TrialFactories>(
        validate_spec(load_spec(spec_file), *load.registry), *load.registry);
    return load;
  });
}

int serve_bench_trials(mpi::Session& session, const GlobalOptions& g,
                       const std::string& suite_file) {
  return session.serve([&] {
    mpi::WorkerLoad load;
    load.registry = std::make_unique<Registry>(g.registry);
    load.registry->discover();
    const Suite suite = load_suite(suite_file, *load.registry);
    load.factories = std::make_unique<TrialFactories>(suite_case_specs(suite), *load.registry);
    return load;
  });
}

}  // namespace simtune::cli
#endif
