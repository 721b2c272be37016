#pragma once
// `simtune bench --traces`: the traces of selected cases, for `simtune report`'s 3D replay.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/bench.hpp"

namespace simtune::cli {

// The cases named by --traces values: "all", "none", a 0-based case index (as in summary.json
// "cases") or an exact case name. Throws InputError naming the value and what is allowed.
std::vector<std::size_t> select_trace_cases(const Suite& suite,
                                            const std::vector<std::string>& values);

// Re-runs the first repetition (seed index 0) of each selected case for every controller set, with
// the seed the bench used, and writes DIR/traces/bench_case<i>_<set>.csv plus DIR/traces/
// index.json (per case: name, plant parameters, scenario events, trace file and result per set).
// A re-run whose result differs from the bench's is reported on stderr: the episode is
// deterministic, so either a plugin is not, or the bench's trial was lost (a crashed MPI worker).
// The episodes run on `make_executor`'s executor (the bench's: threads, --isolate or MPI; empty:
// threads).
void record_bench_traces(const Suite& suite, const std::vector<BenchEntry>& entries,
                         const Registry& registry, const std::vector<std::size_t>& cases,
                         const std::filesystem::path& out_dir, const BenchSummary& summary,
                         std::size_t jobs, const ExecutorFactory& make_executor);

}  // namespace simtune::cli
