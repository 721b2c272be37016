#pragma once
// Between a trial's result and its journal record. Every caller (tuning, compare, bench) says
// which trial it was; what the trial gave is filled here, once.
#include "simtune/export.hpp"
#include "simtune/optimizer.hpp"
#include "store/journal.hpp"
#include "trial/trial.hpp"

namespace simtune {

// Sets ok, cost (NaN when failed), reason, message, metrics and wall time from `result`.
SIMTUNE_API void fill_result(TrialRecord& record, const TrialResult& result);
// The outcome a recorded trial had (for the optimiser, when a resumed run replays it).
SIMTUNE_API Outcome outcome_of(const TrialRecord& record);

}  // namespace simtune
