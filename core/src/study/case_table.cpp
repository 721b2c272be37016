#include "study/case_table.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace simtune {

double metric_family(const nlohmann::json& metrics, const std::string& family, bool use_max) {
  if (metrics.contains(family) && metrics[family].is_number()) return metrics[family].get<double>();
  double acc = use_max ? -std::numeric_limits<double>::infinity() : 0.0;
  bool any = false;
  for (const auto& [k, v] : metrics.items())
    if (k.rfind(family + ".", 0) == 0 && v.is_number()) {
      acc = use_max ? std::max(acc, v.get<double>()) : acc + v.get<double>();
      any = true;
    }
  return any ? acc : std::nan("");
}

namespace {
double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}
}  // namespace

CostStatistics cost_statistics(const std::vector<double>& costs) {
  CostStatistics out;
  if (costs.empty()) return out;
  std::vector<double> sorted = costs;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  out.mean = mean_of(costs);
  out.median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  out.worst = sorted.back();
  return out;
}

std::vector<CaseTableRow> case_table(const std::vector<CaseOutcome>& outcomes,
                                     const std::vector<std::string>& sets,
                                     const std::string& baseline) {
  std::map<std::string, const CaseOutcome*> baseline_on;
  for (const auto& o : outcomes)
    if (o.set == baseline) baseline_on[o.case_label] = &o;
  const std::vector<std::pair<std::string, bool>> families = {
      {"iae", false}, {"peak_error_after_events", true}, {"saturated_fraction", true}};
  std::vector<CaseTableRow> table;
  for (const auto& set : sets) {
    std::vector<double> costs;
    std::map<std::string, std::vector<double>> fam;
    std::int64_t episodes = 0, failures = 0, wins = 0, losses = 0, ties = 0;
    for (const auto& o : outcomes) {
      if (o.set != set) continue;
      ++episodes;
      if (o.ok) {
        costs.push_back(o.cost);
        for (const auto& [f, use_max] : families) {
          const double v = metric_family(o.metrics, f, use_max);
          if (std::isfinite(v)) fam[f].push_back(v);
        }
      } else {
        ++failures;
      }
      if (set == baseline) continue;
      const auto b = baseline_on.find(o.case_label);
      if (b == baseline_on.end()) continue;
      const CaseOutcome& base = *b->second;
      if (o.ok && base.ok) {
        if (o.cost < base.cost)
          ++wins;
        else if (o.cost > base.cost)
          ++losses;
        else
          ++ties;
      } else if (o.ok) {
        ++wins;
      } else if (base.ok) {
        ++losses;
      } else {
        ++ties;
      }
    }
    CaseTableRow& row = table.emplace_back();
    row.controller_set = set;
    row.episodes = episodes;
    row.failures = failures;
    const CostStatistics stats = cost_statistics(costs);
    row.cost_mean = stats.mean;
    row.cost_median = stats.median;
    row.cost_worst = stats.worst;
    for (const auto& [f, use_max] : families)
      if (!fam[f].empty()) row.metric_means[f + "_mean"] = mean_of(fam[f]);
    if (set != baseline) {
      row.wins = wins;
      row.losses = losses;
      row.ties = ties;
    }
  }
  std::optional<double> base_mean;
  for (const auto& row : table)
    if (row.controller_set == baseline) base_mean = row.cost_mean;
  for (auto& row : table)
    if (row.controller_set != baseline && row.cost_mean && base_mean && std::isfinite(*base_mean) &&
        *base_mean != 0)
      row.cost_change_vs_baseline = (*row.cost_mean - *base_mean) / std::abs(*base_mean);
  return table;
}

}  // namespace simtune
