#pragma once
// The cost a multi-case tune stage gives the optimiser for one candidate, from the candidate's
// cost on every episode (case x seed) of the stage.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <numeric>
#include <vector>

#include "spec/spec.hpp"

namespace simtune {

// mean: the average; max: the worst; cvar: the mean of the worst ceil(alpha * n) costs (the
// conditional value at risk at level alpha; alpha = 1 is the mean, alpha -> 0 the maximum).
inline double aggregate_costs(Aggregate how, double alpha, std::vector<double> costs) {
  if (costs.empty()) return std::nan("");
  if (how == Aggregate::kMax) return *std::max_element(costs.begin(), costs.end());
  std::size_t worst = costs.size();
  if (how == Aggregate::kCvar) {
    worst = static_cast<std::size_t>(std::ceil(alpha * static_cast<double>(costs.size()) - 1e-9));
    worst = std::clamp<std::size_t>(worst, 1, costs.size());
    std::sort(costs.begin(), costs.end(), std::greater<>());
  }
  return std::accumulate(costs.begin(), costs.begin() + static_cast<std::ptrdiff_t>(worst), 0.0) /
         static_cast<double>(worst);
}

}  // namespace simtune
