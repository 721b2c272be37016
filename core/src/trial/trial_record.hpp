#pragma once
// Between a trial's result and its journal record. The study keeps TrialResults (the optimiser is
// told from them); a record is what the journal stores of one, made here and only here. trial/
// depends on store/ (the record type), never the other way round.
#include <optional>
#include <span>
#include <string>

#include "simtune/export.hpp"
#include "simtune/optimizer.hpp"
#include "store/journal.hpp"
#include "trial/trial.hpp"

namespace simtune {

// Sets ok, cost (NaN when failed), reason, message, metrics and wall time from `result`. A metric
// without a finite value is null, as the journal and summary.json write it anyway.
SIMTUNE_API void fill_result(TrialRecord& record, const TrialResult& result);
// `head` (which trial it is) with what `result` gave.
SIMTUNE_API TrialRecord record_of(TrialRecord head, const TrialResult& result);
// The result of a trial the journal recorded (a resumed run replays it): its outcome, metrics
// (null ones NaN) and wall time.
SIMTUNE_API TrialResult result_of(const TrialRecord& record);

// One episode of a candidate on a multi-case stage: its journal label ("case", "case#k") and what
// it gave.
struct CaseResult {
  std::string label;
  TrialResult result;
};
// How a multi-case stage turns a candidate's case results into one.
struct CaseAggregation {
  Aggregate aggregate = Aggregate::kNone;  // kNone: the mean
  double alpha = 0;
  std::optional<double> failed_case_cost;
};
inline CaseAggregation aggregation_of(const TuneStageSpec& tune) {
  return {tune.aggregate, tune.alpha, tune.failed_case_cost};
}
// A candidate's result on a multi-case stage: the aggregate of its case episodes' costs by the
// stage's rule (metrics "case.<label>" keep each one, NaN when that episode failed) and the sum
// of their wall times. A failed episode fails the candidate, naming the case, unless the stage
// gives failed_case_cost: then that cost stands in for the episode's.
SIMTUNE_API TrialResult aggregate_case_results(const CaseAggregation& how,
                                               std::span<const CaseResult> per_case);

}  // namespace simtune
