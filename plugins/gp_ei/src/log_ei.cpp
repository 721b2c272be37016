#include "log_ei.hpp"

#include <cmath>
#include <numbers>

namespace simtune::gp_ei {
namespace {
constexpr double kHalfLog2Pi = 0.91893853320467274178;  // 0.5 log(2 pi)
constexpr double kInvSqrt2 = 0.70710678118654752440;
// Below this, the asymptotic series (error ~ 10395 u^-12) beats erfc-based forms.
constexpr double kSeriesBelow = -25.0;

// log(|u| Phi(u)/phi(u) ... ) helper series: Phi(u)/phi(u) ~ (1/|u|)(1 - 1/u^2 + 3/u^4 - ...).
double log_mills_series(double u) {  // log(Phi(u) / phi(u)) for u << 0
  const double t = 1.0 / (u * u);
  return -std::log(-u) + std::log1p(t * (-1.0 + t * (3.0 + t * (-15.0 + t * 105.0))));
}
}  // namespace

double log_normal_pdf(double u) { return -0.5 * u * u - kHalfLog2Pi; }

double log_normal_cdf(double u) {
  if (u > 5.0) return std::log1p(-0.5 * std::erfc(u * kInvSqrt2));
  if (u > kSeriesBelow) return std::log(0.5 * std::erfc(-u * kInvSqrt2));
  return log_normal_pdf(u) + log_mills_series(u);
}

double log1mexp(double x) {
  return x > -std::numbers::ln2 ? std::log(-std::expm1(x)) : std::log1p(-std::exp(x));
}

double log_h(double u) {
  if (u > -1.0) return std::log(std::exp(log_normal_pdf(u)) + u * 0.5 * std::erfc(-u * kInvSqrt2));
  const double lp = log_normal_pdf(u);
  if (u > kSeriesBelow) {
    // h = phi(u) (1 - |u| Phi(u)/phi(u)); w = log(|u| Phi(u)/phi(u)) < 0.
    const double w = std::log(-u) + std::log(0.5 * std::erfc(-u * kInvSqrt2)) - lp;
    return lp + log1mexp(w);
  }
  // h(u) = phi(u) / u^2 (1 - 3/u^2 + 15/u^4 - 105/u^6 + 945/u^8 - ...).
  const double t = 1.0 / (u * u);
  return lp + std::log(t) + std::log1p(t * (-3.0 + t * (15.0 + t * (-105.0 + t * 945.0))));
}

double d_log_h(double u) { return std::exp(log_normal_cdf(u) - log_h(u)); }

double inverse_mills(double u) { return std::exp(log_normal_pdf(u) - log_normal_cdf(u)); }

double naive_h(double u) {
  const double pdf = std::exp(-0.5 * u * u) / std::sqrt(2.0 * std::numbers::pi);
  const double cdf = 0.5 * std::erfc(-u * kInvSqrt2);
  return pdf + u * cdf;
}

double naive_expected_improvement(double mean, double sigma, double incumbent, double xi) {
  if (!(sigma > 0)) return std::max(0.0, incumbent - mean - xi);
  const double u = (incumbent - mean - xi) / sigma;
  return sigma * naive_h(u);
}

}  // namespace simtune::gp_ei
