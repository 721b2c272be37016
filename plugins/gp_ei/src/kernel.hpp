#pragma once
// Stationary covariance functions of the scaled squared distance
// r2 = sum_i (x_i - x'_i)^2 / l_i^2, with unit signal variance:
//   squared exponential  k = exp(-r2 / 2)
//   Matern 5/2           k = (1 + sqrt(5) r + 5 r2 / 3) exp(-sqrt(5) r)
// (Rasmussen & Williams, "Gaussian Processes for Machine Learning", 2006, eqs. 4.9 and 4.17.)
// Both are written through dk/dr2 so that gradients with respect to inputs and length-scales
// share one formula; dk/dr2 is finite at r = 0 for both.
#include <cmath>

namespace simtune::gp_ei {

enum class KernelFamily { kSquaredExponential, kMatern52 };

inline double kernel_value(KernelFamily family, double r2) {
  if (family == KernelFamily::kSquaredExponential) return std::exp(-0.5 * r2);
  const double s5r = std::sqrt(5.0 * r2);
  return (1.0 + s5r + 5.0 * r2 / 3.0) * std::exp(-s5r);
}

inline double kernel_d_r2(KernelFamily family, double r2) {
  if (family == KernelFamily::kSquaredExponential) return -0.5 * std::exp(-0.5 * r2);
  const double s5r = std::sqrt(5.0 * r2);
  return -(5.0 / 6.0) * (1.0 + s5r) * std::exp(-s5r);
}

// Both at once, sharing the exponential (the likelihood's and the gradient's inner loops).
inline void kernel_value_and_d_r2(KernelFamily family, double r2, double& k, double& dk) {
  if (family == KernelFamily::kSquaredExponential) {
    k = std::exp(-0.5 * r2);
    dk = -0.5 * k;
    return;
  }
  const double s5r = std::sqrt(5.0 * r2);
  const double e = std::exp(-s5r);
  k = (1.0 + s5r + 5.0 * r2 / 3.0) * e;
  dk = -(5.0 / 6.0) * (1.0 + s5r) * e;
}

}  // namespace simtune::gp_ei
