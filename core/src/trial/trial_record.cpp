#include "trial/trial_record.hpp"

#include <cmath>

#include "trial/aggregate.hpp"

namespace simtune {

void fill_result(TrialRecord& record, const TrialResult& result) {
  record.ok = result.outcome.ok;
  record.cost = result.outcome.ok ? result.outcome.cost : std::nan("");
  record.reason = result.outcome.reason;
  record.message = result.outcome.message;
  record.metrics = nlohmann::json::object();
  for (const auto& [name, value] : result.metrics)
    record.metrics[name] = std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
  record.wall_seconds = result.episode.wall_seconds;
}

TrialRecord record_of(TrialRecord head, const TrialResult& result) {
  fill_result(head, result);
  return head;
}

TrialResult result_of(const TrialRecord& record) {
  TrialResult r;
  r.outcome =
      record.ok ? Outcome::success(record.cost) : Outcome::failure(record.reason, record.message);
  for (const auto& [name, value] : record.metrics.items())
    r.metrics[name] = value.is_number() ? value.get<double>() : std::nan("");
  r.episode.ok = record.ok;
  r.episode.reason = record.reason;
  r.episode.message = record.message;
  r.episode.wall_seconds = record.wall_seconds;
  return r;
}

TrialResult aggregate_case_results(const CaseAggregation& how,
                                   std::span<const CaseResult> per_case) {
  TrialResult r;
  std::vector<double> costs;
  const CaseResult* first_failure = nullptr;
  std::int64_t failed = 0;
  for (const CaseResult& c : per_case) {
    const Outcome& o = c.result.outcome;
    r.episode.wall_seconds += c.result.episode.wall_seconds;
    if (o.ok) {
      costs.push_back(o.cost);
    } else {
      ++failed;
      if (!first_failure) first_failure = &c;
      if (how.failed_case_cost) costs.push_back(*how.failed_case_cost);
    }
    r.metrics["case." + c.label] = o.ok ? o.cost : std::nan("");
  }
  if (first_failure && !how.failed_case_cost) {
    const Outcome& o = first_failure->result.outcome;
    std::string message =
        "case '" + first_failure->label + "' failed (" + to_string(o.reason) + "): " + o.message;
    if (failed > 1) message += " (and " + std::to_string(failed - 1) + " more cases)";
    r.outcome = Outcome::failure(o.reason, message);
    r.episode.ok = false;
    r.episode.reason = o.reason;
    r.episode.message = r.outcome.message;
    return r;
  }
  r.outcome = Outcome::success(aggregate_costs(
      how.aggregate == Aggregate::kNone ? Aggregate::kMean : how.aggregate, how.alpha, costs));
  if (failed > 0)
    r.outcome.message = std::to_string(failed) +
                        " failed case(s) counted at failed_case_cost, first '" +
                        first_failure->label + "': " + first_failure->result.outcome.message;
  r.episode.ok = true;
  return r;
}

}  // namespace simtune
