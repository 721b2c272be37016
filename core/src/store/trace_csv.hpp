#pragma once
// A recorded episode as CSV (DIR/traces/*.csv): time, then q, q_ref, qd and effort per channel,
// then telemetry and extra signals.
#include <filesystem>

#include "simtune/export.hpp"
#include "simtune/trace.hpp"

namespace simtune {

SIMTUNE_API void write_trace_csv(const Trace& trace, const std::filesystem::path& file);

}  // namespace simtune
