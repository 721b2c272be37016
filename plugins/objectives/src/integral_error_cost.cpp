#include "integral_error_cost.hpp"

#include <cmath>

#include "metric_options_schema.hpp"
#include "simtune/error.hpp"

namespace simtune::objectives {

template <IntegralError kind>
const char* IntegralErrorCost<kind>::name() {
  switch (kind) {
    case IntegralError::kAbsolute:
      return "iae_cost";
    case IntegralError::kSquared:
      return "ise_cost";
    case IntegralError::kTimeWeightedAbsolute:
      return "itae_cost";
  }
  return "?";
}

template <IntegralError kind>
Schema IntegralErrorCost<kind>::schema() {
  Schema s;
  add_joints_parameter(s);
  s.real_list("weights", std::vector<double>{1.0},
              "weight of each joint's integral (one value, or one per scored joint)")
      .with_bounds(0.0, std::nullopt);
  add_metric_parameters(s);
  return s;
}

template <IntegralError kind>
IntegralErrorCost<kind>::IntegralErrorCost(const Parameters& params)
    : joints_(params.strings("joints"), "joints"),
      weights_(params.reals("weights")),
      metric_options_(metric_options_from(params)) {
  check_per_joint_length(weights_, joints_, "weights");
}

template <IntegralError kind>
Score IntegralErrorCost<kind>::evaluate(const Trace& trace) const {
  check_trace_shape(trace);
  if (trace.size() == 0) throw RuntimeFailure(std::string(name()) + ": the trace has no samples");
  const auto channels = joints_.resolve(trace, name());
  const auto weights = per_selected_joint(weights_, channels.size(), "weights", name());
  Score score;
  score.metrics = standard_metrics(trace, metric_options_);
  for (std::size_t j = 0; j < channels.size(); ++j) {
    const std::size_t c = channels[j];
    double integral = 0;
    switch (kind) {
      case IntegralError::kAbsolute:
        integral = integral_absolute_error(trace, c);
        break;
      case IntegralError::kSquared:
        integral = integral_squared_error(trace, c);
        break;
      case IntegralError::kTimeWeightedAbsolute:
        integral = integral_time_absolute_error(trace, c);
        break;
    }
    const double term = weights[j] * integral;
    if (!std::isfinite(term))
      throw RuntimeFailure(std::string(name()) + ": the cost of joint '" + trace.channels[c] +
                           "' is not finite (the trace holds NaN or inf)");
    score.metrics["cost." + trace.channels[c]] = term;
    score.cost += term;
  }
  if (!std::isfinite(score.cost))
    throw RuntimeFailure(std::string(name()) + ": the total cost overflowed");
  score.metrics["cost"] = score.cost;
  return score;
}

template class IntegralErrorCost<IntegralError::kAbsolute>;
template class IntegralErrorCost<IntegralError::kSquared>;
template class IntegralErrorCost<IntegralError::kTimeWeightedAbsolute>;

}  // namespace simtune::objectives
