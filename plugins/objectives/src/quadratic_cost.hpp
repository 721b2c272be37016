#pragma once
// quadratic_cost: the study's cost (Hajieghrary et al., arXiv:2207.04866)
//
//   J = sum_{j in joints} sum_{k=0}^{N} p_j (theta_j(t_k) - theta_ref,j(t_k))^2 + q_j u_j(t_k)^2
//
// with N = `samples` and N + 1 points t_k = t_0 + k (t_end - t_0) / N spaced evenly over the
// recorded trace, both ends included (k = 0..N as the formula is written; the default N = 246
// gives 247 points). Each point reads the recorded sample nearest in time (default; the effort is
// what the plant held over that tick) or interpolates linearly (`sampling: linear`).
//
// `normalise: true` makes the two terms comparable: the error is divided by `angle_scale` [rad]
// (the error you would call as bad as full torque) and the effort by the channel's effort limit,
// J = sum p ((theta - theta_ref) / angle_scale)^2 + q (u / u_max)^2. The default (off) is the
// study's raw form, in which the effort term dominates for torques of tens of N*m.
//
// Score::metrics holds "cost.<joint>", "cost_error.<joint>" and "cost_effort.<joint>" (the two
// terms), their totals "cost", "cost_error", "cost_effort", and every standard metric.
#include <string>
#include <vector>

#include "even_samples.hpp"
#include "joint_selection.hpp"
#include "simtune/metrics.hpp"
#include "simtune/objective.hpp"
#include "simtune/parameters.hpp"

namespace simtune::objectives {

class QuadraticCost : public Objective {
 public:
  static Schema schema();
  explicit QuadraticCost(const Parameters& params);
  [[nodiscard]] Score evaluate(const Trace& trace) const override;

 private:
  JointSelection joints_;
  std::vector<double> p_, q_, angle_scale_;  // one value, or one per selected joint
  std::size_t intervals_;
  SampleReading reading_;
  bool normalise_;
  MetricOptions metric_options_;
};

}  // namespace simtune::objectives
