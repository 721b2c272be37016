#pragma once
// Integral-error objectives, metric-as-cost for benchmark comparisons:
//   iae_cost   J = sum_j w_j * integral |e_j| dt
//   ise_cost   J = sum_j w_j * integral e_j^2 dt
//   itae_cost  J = sum_j w_j * integral (t - t_0) |e_j| dt
// over the selected joints, with the conventions of simtune/metrics.hpp (trapezoidal rule over the
// recorded time vector). Score::metrics holds "cost.<joint>" (the weighted term), "cost" and every
// standard metric.
#include <string>
#include <vector>

#include "joint_selection.hpp"
#include "simtune/metrics.hpp"
#include "simtune/objective.hpp"
#include "simtune/parameters.hpp"

namespace simtune::objectives {

enum class IntegralError : unsigned char { kAbsolute, kSquared, kTimeWeightedAbsolute };

template <IntegralError kind>
class IntegralErrorCost : public Objective {
 public:
  static Schema schema();
  explicit IntegralErrorCost(const Parameters& params);
  [[nodiscard]] Score evaluate(const Trace& trace) const override;
  static const char* name();

 private:
  JointSelection joints_;
  std::vector<double> weights_;
  MetricOptions metric_options_;
};

using IaeCost = IntegralErrorCost<IntegralError::kAbsolute>;
using IseCost = IntegralErrorCost<IntegralError::kSquared>;
using ItaeCost = IntegralErrorCost<IntegralError::kTimeWeightedAbsolute>;

extern template class IntegralErrorCost<IntegralError::kAbsolute>;
extern template class IntegralErrorCost<IntegralError::kSquared>;
extern template class IntegralErrorCost<IntegralError::kTimeWeightedAbsolute>;

}  // namespace simtune::objectives
