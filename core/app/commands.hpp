#pragma once
// The simtune subcommands. Each returns the process exit code: 0 success, 1 the work ran but
// something failed, 2 bad input.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "plugin/registry.hpp"

namespace simtune::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;

struct GlobalOptions {
  RegistryOptions registry;
  bool json = false;
  bool verbose = false;
  // run, bench: every trial in a forked child (isolated_executor.hpp); every command: plugin
  // libraries probed in a child, and the command itself run in a child (main.cpp)
  bool isolate = false;
  bool force = false;  // run, bench: a new run into a folder that holds files
};

int cmd_plugins(const GlobalOptions& g);
int cmd_describe(const GlobalOptions& g, const std::string& name);
int cmd_check(const GlobalOptions& g, const std::string& spec_file);
// `seed`, when given, replaces the spec's seed (simtune run --seed).
int cmd_run(const GlobalOptions& g, const std::string& spec_file, const std::string& out_dir,
            bool resume, std::size_t jobs, bool traces, std::optional<std::uint64_t> seed);
int cmd_bench(const GlobalOptions& g, const std::string& suite_file,
              const std::vector<std::string>& controllers, const std::string& baseline,
              const std::string& out_dir, std::size_t jobs, bool resume,
              const std::vector<std::string>& trace_cases);
int cmd_report(const GlobalOptions& g, const std::string& dir);

}  // namespace simtune::cli

namespace simtune::mpi {
class Session;
}

namespace simtune::cli {

// An MPI worker rank of `simtune run SPEC` or `simtune bench SUITE`: loads the registry and the
// trial factories as rank 0 builds them, then serves trials (mpi_executor.hpp). The exit code.
int serve_run_trials(mpi::Session& session, const GlobalOptions& g, const std::string& spec_file);
int serve_bench_trials(mpi::Session& session, const GlobalOptions& g,
                       const std::string& suite_file);

}  // namespace simtune::cli
