#pragma once
// DIR/summary.json, written atomically: a reader (or a run killed mid-write) sees the previous
// summary or the new one, never half of one.
#include <filesystem>
#include <nlohmann/json.hpp>

#include "simtune/export.hpp"

namespace simtune {

// The version of summary.json's layout (docs/schemas/run_summary.schema.json and
// bench_summary.schema.json): raised when a key is removed, renamed or changes its type.
inline constexpr int kSummaryVersion = 1;

// Writes `summary` to dir/summary.json through dir/summary.json.tmp and a rename; throws
// RuntimeFailure naming the file when it cannot be written completely.
SIMTUNE_API void write_summary_file(const std::filesystem::path& dir,
                                    const nlohmann::json& summary);

}  // namespace simtune
