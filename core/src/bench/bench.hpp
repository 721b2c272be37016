#pragma once
// Benchmark suites: controller sets evaluated on every case of a suite (scenarios, payloads,
// noise levels, model mismatch), on equal terms (same cases, same seeds), in parallel.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "exec/executor.hpp"
#include "spec/cases.hpp"
#include "spec/spec.hpp"
#include "store/summary.hpp"
#include "trial/trial.hpp"

namespace simtune {

struct SuiteCase : CaseSpec {
  ComponentSpec plant;  // base plant with the overrides applied, validated
};

struct Suite {
  std::filesystem::path file;
  std::filesystem::path dir;
  std::string hash;
  std::string name;
  std::string description;
  std::uint64_t seed = 0;
  std::int64_t seeds = 1;  // episodes per case (different noise realisations)
  ComponentSpec plant;
  ComponentSpec objective;
  EpisodeSettings episode;
  std::vector<SuiteCase> cases;
};

// Parses a suite and validates every case's plant parameters; throws InputError.
SIMTUNE_API Suite load_suite(const std::filesystem::path& file, const Registry& registry);

// One spec per case (that case's plant, the suite's objective and episode settings), from which a
// TrialFactory builds the case's trials. run_bench and the MPI workers both build their factories
// from it, so that factory i is the same case on every rank.
// (Declared in spec/spec.hpp, beside ValidatedSpec, which only it and validation make: a Suite
// comes from load_suite, which validated every case's plant and the objective.)
SIMTUNE_API std::vector<ValidatedSpec> suite_case_specs(const Suite& suite);

// The episode seed of repetition `seed_index` of a case: the same for every controller set, so
// that the sets meet the same noise. run_bench uses it; `simtune bench --traces` re-runs an
// episode with it to record the trace.
SIMTUNE_API std::uint64_t bench_episode_seed(const Suite& suite, std::size_t case_index,
                                             std::int64_t seed_index);

struct BenchOptions {
  std::filesystem::path out_dir;
  std::size_t jobs = 0;
  bool resume = false;
  bool progress = true;
  std::string baseline;           // set name; empty = first
  bool force = false;             // write into an existing folder that holds files (no journal)
  ExecutorFactory make_executor;  // empty: local threads
};

// A controller set to benchmark and where it came from (a run directory or a spec).
struct BenchEntry {
  ResolvedSet set;
  std::string origin;
};

// Loads controller sets from run directories (summary.json "sets") or from specs (sets that need
// no calibration). Throws InputError naming the argument.
SIMTUNE_API std::vector<BenchEntry> load_bench_controllers(const std::vector<std::string>& args,
                                                           const Registry& registry,
                                                           const PlantInfo& info);

// Runs the benchmark and returns the summary (also DIR/summary.json, DIR/journal.sqlite).
SIMTUNE_API BenchSummary run_bench(const Suite& suite, const std::vector<BenchEntry>& entries,
                                   const Registry& registry, const BenchOptions& options);

}  // namespace simtune
