// log-EI against the naive formula where both are representable, and its behaviour far in the
// tail where the naive formula underflows.
#include <gtest/gtest.h>

#include <cmath>

#include "log_ei.hpp"

namespace simtune::gp_ei {
namespace {

TEST(LogEi, MatchesNaiveFormulaWhereRepresentable) {
  for (double u = -20.0; u <= 10.0; u += 0.03125) {
    const double naive = std::log(naive_h(u));
    EXPECT_NEAR(log_h(u), naive, 1e-9 * std::max(1.0, std::abs(naive))) << "u=" << u;
  }
}

TEST(LogEi, NaiveExpectedImprovementKnownValues) {
  // At u = 0, EI = sigma * phi(0) = sigma / sqrt(2 pi).
  EXPECT_NEAR(naive_expected_improvement(1.0, 2.0, 1.0, 0.0), 2.0 / std::sqrt(2.0 * M_PI), 1e-15);
  // Zero variance: the plain improvement.
  EXPECT_DOUBLE_EQ(naive_expected_improvement(0.5, 0.0, 1.0, 0.1), 0.4);
  EXPECT_NEAR(std::log(naive_expected_improvement(0.3, 0.7, -0.2, 0.01)),
              std::log(0.7) + log_h((-0.2 - 0.3 - 0.01) / 0.7), 1e-12);
}

TEST(LogEi, FiniteAndMonotoneFarInTheTail) {
  // The naive form is exactly 0 here; the log form must still order points.
  EXPECT_EQ(naive_h(-40.0), 0.0);
  double previous = log_h(-1e8);
  EXPECT_TRUE(std::isfinite(previous));
  for (double u : {-1e6, -1e4, -1e3, -100.0, -41.0, -40.0, -39.0, -26.0, -25.0, -24.0, -10.0, -1.0,
                   0.0, 5.0}) {
    const double value = log_h(u);
    ASSERT_TRUE(std::isfinite(value)) << u;
    EXPECT_GT(value, previous) << u;
    previous = value;
  }
  // Asymptotically h(u) ~ phi(u) / u^2.
  for (double u : {-40.0, -1e4}) {
    const double asymptote = log_normal_pdf(u) - 2.0 * std::log(-u);
    EXPECT_NEAR(log_h(u), asymptote, 3.0 / (u * u) + 1e-12);
  }
}

TEST(LogEi, ContinuousAcrossBranches) {
  for (double at : {-1.0, -25.0}) {
    const double left = log_h(at - 1e-9), right = log_h(at + 1e-9);
    EXPECT_NEAR(left, right, 1e-7 * std::abs(left)) << at;
  }
  EXPECT_NEAR(log_normal_cdf(-25.0 - 1e-9), log_normal_cdf(-25.0 + 1e-9), 1e-6);
  EXPECT_NEAR(log_normal_cdf(5.0 - 1e-9), log_normal_cdf(5.0 + 1e-9), 1e-12);
}

TEST(LogEi, DerivativeMatchesFiniteDifferences) {
  for (double u : {-1e4, -60.0, -30.0, -24.9, -5.0, -1.01, -0.99, 0.0, 2.0, 8.0}) {
    const double h = 1e-6 * std::max(1.0, std::abs(u));
    const double fd = (log_h(u + h) - log_h(u - h)) / (2.0 * h);
    EXPECT_NEAR(d_log_h(u), fd, 1e-5 * std::max(1.0, std::abs(fd))) << u;
  }
}

TEST(LogEi, LogNormalCdfInTheTails) {
  EXPECT_NEAR(log_normal_cdf(0.0), std::log(0.5), 1e-15);
  EXPECT_NEAR(log_normal_cdf(-10.0), std::log(0.5 * std::erfc(10.0 / std::sqrt(2.0))), 1e-12);
  EXPECT_NEAR(log_normal_cdf(8.0), std::log1p(-0.5 * std::erfc(8.0 / std::sqrt(2.0))), 1e-20);
  const double far = log_normal_cdf(-1e4);
  EXPECT_TRUE(std::isfinite(far));
  EXPECT_NEAR(far, log_normal_pdf(-1e4) - std::log(1e4), 1e-6);
}

}  // namespace
}  // namespace simtune::gp_ei
