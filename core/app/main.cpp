// simtune: design, tune and benchmark robot controllers on Simbody models.
#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"
#include "tables.hpp"
#ifdef SIMTUNE_HAVE_MPI
#include "exec/mpi_executor.hpp"
#endif
#include "simtune/log.hpp"
#include "simtune/version.hpp"

int main(int argc, char** argv) {
  using namespace simtune::cli;
  CLI::App app{"simtune " SIMTUNE_VERSION_STRING
               ": design, tune and benchmark robot controllers on Simbody models"};
  app.require_subcommand(1);
  app.fallthrough();  // global options may also follow the command: `simtune plugins -v`
  app.set_version_flag("--version", SIMTUNE_VERSION_STRING);
  GlobalOptions g;
  bool quiet = false;
  app.add_option("--plugin-path", g.registry.plugin_paths,
                 "Extra plugin folder, searched first (repeatable)");
  app.add_flag("--allow-unsafe-plugins", g.registry.allow_unsafe,
               "Load plugin files that are world-writable or owned by another user");
  app.add_flag("-v,--verbose", g.verbose, "More detail (search paths, load problems, debug log)");
  app.add_flag("-q,--quiet", quiet, "Only warnings and errors on stderr");

  auto* plugins = app.add_subcommand("plugins", "List the plugins found, in discovery order");
  plugins->add_flag("--json", g.json, "Machine-readable list");

  std::string name;
  auto* describe = app.add_subcommand("describe", "Show a plugin's parameter schema");
  describe
      ->add_option("NAME", name,
                   "Plugin name; a Problem may take parameters, NAME:key=value,... "
                   "(its dimensions, bounds and known minimum are shown)")
      ->required();
  describe->add_flag("--json", g.json, "Machine-readable schema");

  std::string spec;
  auto* check =
      app.add_subcommand("check", "Validate a spec or a suite; exit 2 listing every error");
  check->add_option("SPEC", spec, "Spec or suite file (YAML)")->required();

  std::string out_dir;
  bool resume = false;
  bool no_traces = false;
  std::size_t jobs = 0;
  auto* run = app.add_subcommand("run", "Run a study: calibrate, tune, compare");
  run->add_option("SPEC", spec, "Spec file (YAML)")->required();
  run->add_option("--out", out_dir, "Run directory (default: out/<spec name>)");
  run->add_flag("--resume", resume, "Continue the run in --out from its journal");
  run->add_option("--jobs", jobs, "Parallel trials (default: number of cores)");
  run->add_flag("--no-traces", no_traces, "Do not write traces/*.csv");
  std::uint64_t seed = 0;
  auto* seed_option = run->add_option(
      "--seed", seed,
      "Run on this seed instead of the spec's `seed:` (every derived seed follows; recorded in "
      "summary.json and the journal, and a --resume needs the same one)");
  run->add_flag("--isolate", g.isolate,
                "Run each tuning trial in a forked child process: a plugin that crashes or never "
                "returns fails that trial (killed after 1.5 x episode.trial_timeout + 1 s) "
                "instead of ending the run");

  std::string suite, baseline;
  std::vector<std::string> controllers;
  auto* bench = app.add_subcommand("bench", "Evaluate controller sets on every case of a suite");
  bench->add_option("SUITE", suite, "Suite file (YAML)")->required();
  bench
      ->add_option("--controllers", controllers,
                   "Specs or run directories whose controller sets to compare")
      ->required();
  bench->add_option("--baseline", baseline, "Set to compare against (default: the first)");
  bench->add_option("--out", out_dir, "Output directory (default: out/bench-<suite name>)");
  bench->add_option("--jobs", jobs, "Parallel trials (default: number of cores)");
  bench->add_flag("--resume", resume, "Continue the bench in --out from its journal");
  bench->add_flag("--json", g.json, "Print the table as JSON");
  std::vector<std::string> trace_cases = {"0"};
  bench
      ->add_option("--traces", trace_cases,
                   "Record the traces of a case (every set, its first seed) for the 3D replay of "
                   "`simtune report`: a case index (0-based, as in summary.json \"cases\"), an "
                   "exact case name, 'all' or 'none'; repeatable (default: 0, the first case)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);

  std::string dir;
  auto* report = app.add_subcommand(
      "report", "Draw figures, report.md and report.html (with a 3D replay) for a run directory");
  report->add_option("DIR", dir, "Run or bench directory")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  spdlog::set_pattern("%^%l%$: %v");
  spdlog::set_level(g.verbose ? spdlog::level::debug
                              : (quiet ? spdlog::level::warn : spdlog::level::info));
#ifdef SIMTUNE_HAVE_MPI
  // Under mpirun (and only then) MPI is initialised; ranks >= 1 serve trials to rank 0, which
  // runs the command as usual (docs/scaling.md).
  simtune::mpi::Session mpi_session;
  if (mpi_session.is_worker()) {
    if (*run) return mpi_session.serve_run(g.registry, spec);
    if (*bench) return mpi_session.serve_bench(g.registry, suite);
    return kExitOk;
  }
#endif
  try {
    if (*plugins) return cmd_plugins(g);
    if (*describe) return cmd_describe(g, name);
    if (*check) return cmd_check(g, spec);
    if (*run)
      return cmd_run(g, spec, out_dir, resume, jobs, !no_traces,
                     seed_option->count() > 0 ? std::optional<std::uint64_t>(seed) : std::nullopt);
    if (*bench)
      return cmd_bench(g, suite, controllers, baseline, out_dir, jobs, resume, trace_cases);
    if (*report) return cmd_report(g, dir);
  } catch (const simtune::PluginLoadError& e) {
    // A search path or plugin set-up that cannot be used (a relative SIMTUNE_PLUGIN_PATH entry,
    // two plugins of one name): bad input, like a bad spec.
    std::cerr << "error: " << terminal_safe(e.what(), true) << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << terminal_safe(e.what(), true) << '\n';
    return kExitFailed;
  }
  return kExitBadInput;
}
