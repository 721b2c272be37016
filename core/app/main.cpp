// simtune: design, tune and benchmark robot controllers on Simbody models.
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <optional>

#include "commands.hpp"
#include "text/tables.hpp"
#ifdef SIMTUNE_HAVE_MPI
#include "exec/mpi_executor.hpp"
#endif
#include "simtune/log.hpp"
#include "simtune/version.hpp"

namespace {

// `--seed N`: the same values as the spec's `seed:` (0 ... 2^64 - 1, written in decimal), and the
// same refusal of anything else: "-1" does not wrap and 2^64 does not saturate.
std::optional<std::uint64_t> parse_seed(const std::string& text, std::string& why) {
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  const bool digits = !text.empty() && std::all_of(text.begin(), text.end(),
                                                   [](char c) { return c >= '0' && c <= '9'; });
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (!digits || ec == std::errc::invalid_argument || ptr != end) {
    why = "'" + text + "' is not a non-negative integer";
    return std::nullopt;
  }
  if (ec == std::errc::result_out_of_range) {
    why = "'" + text + "' is out of range";
    return std::nullopt;
  }
  return value;
}

// `--isolate` for every command but report: the command runs in a forked child, so that a plugin
// that crashes (a manifest or create() returning a bad pointer, a constructor that segfaults)
// ends the child, and this process says which plugin call it was instead of dying with it.
template <class Command>
int run_isolated(const char* command, Command&& body) {
  constexpr std::size_t kNote = 1024;
  void* shared = ::mmap(nullptr, kNote, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (shared == MAP_FAILED) return body();
  char* note = static_cast<char*>(shared);
  note[0] = '\0';
  std::cout.flush();
  std::cerr.flush();
  const pid_t pid = ::fork();
  if (pid < 0) return body();
  if (pid == 0) {
    simtune::set_plugin_call_buffer(note, kNote);
    int code = simtune::cli::kExitFailed;
    try {
      code = body();
    } catch (...) {
    }
    std::cout.flush();
    std::cerr.flush();
    ::_exit(code);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  const int sig = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  std::cerr << "error: simtune " << command << " was ended by signal " << sig << " ("
            << ::strsignal(sig) << ") in its isolated child"
            << (note[0] != '\0' ? std::string("; the last plugin call was ") +
                                      simtune::cli::terminal_safe(note, true)
                                : std::string())
            << "; that plugin is broken: remove it from the plugin path or fix it\n";
  ::munmap(shared, kNote);
  return simtune::cli::kExitFailed;
}

// Results go to stdout: a write that failed (a full disk, `>/dev/full`) is an error, not exit 0.
int checked_stdout(int code) {
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::cerr << "error: cannot write the results to standard output"
              << (errno != 0 ? std::string(": ") + std::strerror(errno) : std::string()) << '\n';
    return code == simtune::cli::kExitOk ? simtune::cli::kExitFailed : code;
  }
  return code;
}

}  // namespace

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

  const char* isolate_help =
      "Load every plugin library in a child process first, and run the command in a child: a "
      "plugin that crashes (a bad manifest, a create() returning a bad pointer) is refused or "
      "reported by name instead of ending simtune";
  auto* plugins = app.add_subcommand("plugins", "List the plugins found, in discovery order");
  plugins->add_flag("--json", g.json, "Machine-readable list");
  plugins->add_flag("--isolate", g.isolate, isolate_help);

  std::string name;
  auto* describe = app.add_subcommand("describe", "Show a plugin's parameter schema");
  describe
      ->add_option("NAME", name,
                   "Plugin name; a Problem may take parameters, NAME:key=value,... "
                   "(its dimensions, bounds and known minimum are shown)")
      ->required();
  describe->add_flag("--json", g.json, "Machine-readable schema");
  describe->add_flag("--isolate", g.isolate, isolate_help);

  std::string spec;
  auto* check =
      app.add_subcommand("check", "Validate a spec or a suite; exit 2 listing every error");
  check->add_option("SPEC", spec, "Spec or suite file (YAML)")->required();
  check->add_flag("--isolate", g.isolate, isolate_help);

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
  run->add_flag("--force", g.force,
                "Start a new run in an --out folder that exists and already holds files (but no "
                "journal); they may be overwritten");
  std::string seed_text;
  auto* seed_option = run->add_option(
      "--seed", seed_text,
      "Run on this seed instead of the spec's `seed:` (every derived seed follows; recorded in "
      "summary.json and the journal, and a --resume needs the same one)");
  run->add_flag("--isolate", g.isolate,
                "Run each tuning trial in a forked child process: a plugin that crashes or never "
                "returns fails that trial (killed after 1.5 x episode.trial_timeout + 1 s) "
                "instead of ending the run; plugin libraries are loaded in a child first, and "
                "the run's set-up runs in a child too");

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
  bench->add_flag("--force", g.force,
                  "Start a new bench in an --out folder that exists and already holds files (but "
                  "no journal); they may be overwritten");
  bench->add_flag("--isolate", g.isolate,
                  "Run each trial in a forked child process (as run --isolate), load plugin "
                  "libraries in a child first, and run the bench's set-up in a child");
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
  // Past a file-size limit (ulimit -f) a write fails with EFBIG and is reported as "File too
  // large", instead of SIGXFSZ ending the process without a word.
  std::signal(SIGXFSZ, SIG_IGN);
  spdlog::set_pattern("%^%l%$: %v");
  spdlog::set_level(g.verbose ? spdlog::level::debug
                              : (quiet ? spdlog::level::warn : spdlog::level::info));
#ifdef SIMTUNE_HAVE_MPI
  // Under mpirun (and only then) MPI is initialised; ranks >= 1 serve trials to rank 0, which
  // runs the command as usual (docs/scaling.md).
  simtune::mpi::Session mpi_session;
  if (mpi_session.is_worker()) {
    if (*run) return serve_run_trials(mpi_session, g, spec);
    if (*bench) return serve_bench_trials(mpi_session, g, suite);
    return kExitOk;
  }
#endif
  std::optional<std::uint64_t> seed;
  if (seed_option->count() > 0) {
    std::string why;
    seed = parse_seed(seed_text, why);
    if (!seed) {
      std::cerr << "error: --seed: " << terminal_safe(why, true)
                << "; allowed: an integer from 0 to 18446744073709551615 (2^64 - 1), as for the "
                   "spec's seed:\n";
      return kExitBadInput;
    }
  }
  const auto dispatch = [&]() -> int {
    try {
      if (*plugins) return cmd_plugins(g);
      if (*describe) return cmd_describe(g, name);
      if (*check) return cmd_check(g, spec);
      if (*run) return cmd_run(g, spec, out_dir, resume, jobs, !no_traces, seed);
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
  };
  bool in_child = g.isolate && !*report;
#ifdef SIMTUNE_HAVE_MPI
  in_child = in_child && !mpi_session.active();  // no fork() after MPI_Init
#endif
  if (in_child) {
    const char* command = *plugins    ? "plugins"
                          : *describe ? "describe"
                          : *check    ? "check"
                          : *run      ? "run"
                                      : "bench";
    return checked_stdout(run_isolated(command, [&] { return checked_stdout(dispatch()); }));
  }
  return checked_stdout(dispatch());
}
