#pragma once
// The study's gain shapes (arXiv:2207.04866, docs/sources.md [STUDY]), e = q_ref - q:
//   Kp(e) = kp_max - (kp_max - kp_min) sech(tau_p e)   (kp_min at e = 0, -> kp_max for large |e|)
//   Kd(e) = kd_max exp(-tau_d e^2)                      (kd_max at e = 0, -> 0 for large |e|)
#include <cmath>

namespace simtune::nonlinear_pid {

struct GainShape {
  double kp_min = 0, kp_max = 0, tau_p = 0;  // [effort/position], [1/position]
  double kd_max = 0, tau_d = 0;              // [effort*s/position], [1/position^2]
  double ki = 0;                             // constant
};

inline double sech(double x) {
  // 1 / cosh overflows to 0 gracefully: cosh(x) = inf for |x| > ~710 gives exactly 0.
  return 1.0 / std::cosh(x);
}

inline double kp_of(const GainShape& g, double e) {
  return g.kp_max - (g.kp_max - g.kp_min) * sech(g.tau_p * e);
}

inline double kd_of(const GainShape& g, double e) { return g.kd_max * std::exp(-g.tau_d * e * e); }

}  // namespace simtune::nonlinear_pid
