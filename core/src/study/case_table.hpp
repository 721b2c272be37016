#pragma once
// Tables of controller sets over cases (a compare stage's train/held-out cases, a bench suite):
// per set, the mean, median and worst J, IAE, peak error after base events, time at the effort
// limit, and wins and losses against a baseline set episode by episode.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "store/summary.hpp"

namespace simtune {

// One episode of one set on one case.
struct CaseOutcome {
  std::string case_label;  // the case ("case#k" for seed k when a case has several seeds)
  std::string set;
  bool ok = false;
  double cost = 0;
  nlohmann::json metrics = nlohmann::json::object();
};

// A metric over the joints: `family` itself if the metrics have it, else the sum (or, with
// use_max, the maximum) of every "family.<joint>"; NaN when there is none.
double metric_family(const nlohmann::json& metrics, const std::string& family, bool use_max);

// The mean, median and worst of some costs; none of them when there are none.
struct CostStatistics {
  std::optional<double> mean, median, worst;
};
CostStatistics cost_statistics(const std::vector<double>& costs);

// One row per set, in `sets` order: episodes, failures, cost_mean/median/worst (null when every
// episode failed), iae_mean, peak_error_after_events_mean, saturated_fraction_mean (the worst
// joint's fraction of the episode at its effort limit, averaged), and, for every set but the
// baseline, cost_change_vs_baseline (of the means) and wins/losses/ties against the baseline on
// the same episode (a failed episode loses to a successful one).
std::vector<CaseTableRow> case_table(const std::vector<CaseOutcome>& outcomes,
                                     const std::vector<std::string>& sets,
                                     const std::string& baseline);

}  // namespace simtune
