#include "store/trial_record.hpp"

#include <cmath>

namespace simtune {

void fill_result(TrialRecord& record, const TrialResult& result) {
  record.ok = result.outcome.ok;
  record.cost = result.outcome.ok ? result.outcome.cost : std::nan("");
  record.reason = to_string(result.outcome.reason);
  record.message = result.outcome.message;
  record.metrics = nlohmann::json(result.metrics);
  record.wall_seconds = result.episode.wall_seconds;
}

Outcome outcome_of(const TrialRecord& record) {
  if (record.ok) return Outcome::success(record.cost);
  return Outcome::failure(
      failure_reason_from_string(record.reason).value_or(FailureReason::kPlantError),
      record.message);
}

}  // namespace simtune
