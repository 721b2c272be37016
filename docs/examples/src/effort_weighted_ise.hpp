#pragma once
// example.effort_weighted_ise: the integral of the squared tracking error plus a weighted
// integral of the squared effort, normalised by each joint's effort limit so that a wrist and a
// shoulder weigh alike:
//
//   J = sum over selected joints c of  int e_c^2 dt + w * int (u_c / u_max,c)^2 dt,  e = q_ref - q
//
// Integrals use the trapezoidal rule over the trace's time stamps (simtune::integrate_trapezoid).
#include <simtune/objective.hpp>
#include <simtune/parameters.hpp>
#include <simtune/trace.hpp>
#include <string>
#include <vector>

namespace example {

class EffortWeightedIse final : public simtune::Objective {
 public:
  static simtune::Schema schema();
  explicit EffortWeightedIse(const simtune::Parameters& params);
  // Throws simtune::RuntimeFailure if a selected joint is not in the trace.
  [[nodiscard]] simtune::Score evaluate(const simtune::Trace& trace) const override;

 private:
  double effort_weight_;
  std::vector<std::string> joints_;  // empty: every channel of the trace
};

}  // namespace example
