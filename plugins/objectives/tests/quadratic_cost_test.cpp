// quadratic_cost against sums computed in closed form.
#include "quadratic_cost.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "expect_throws.hpp"
#include "make_parameters.hpp"
#include "simtune/error.hpp"
#include "synthetic_trace.hpp"

namespace simtune::objectives {
namespace {

using simtune::testing::make_parameters;
using simtune::testing::synthetic_trace;

// Joint "ramp": error a t, effort b; joint "still": error c, effort d. Over T = 24.6 s with
// N = 246 the sample points are t_k = 0.1 k, so
//   J_ramp = p a^2 0.01 sum_{k=0}^{N} k^2 + (N + 1) q b^2,  sum k^2 = N (N + 1) (2N + 1) / 6,
//   J_still = (N + 1) (p c^2 + q d^2).
constexpr double kA = 0.02, kB = 3.0, kC = 0.05, kD = -7.0, kT = 24.6;
constexpr double kN = 246;
const double kSumK2 = kN * (kN + 1) * (2 * kN + 1) / 6;

Trace study_trace() {
  return synthetic_trace({{"ramp", [](double t) { return 1 + kA * t; }, [](double) { return 1.0; },
                           [](double) { return kB; }, 150},
                          {"still", [](double) { return -kC; }, [](double) { return 0.0; },
                           [](double) { return kD; }, 28}},
                         1e-3, kT);
}

double ramp_cost(double p, double q) {
  return p * kA * kA * 0.01 * kSumK2 + (kN + 1) * q * kB * kB;
}
double still_cost(double p, double q) { return (kN + 1) * (p * kC * kC + q * kD * kD); }

TEST(QuadraticCost, StudyDefaultsSumOverNPlusOnePoints) {
  const QuadraticCost objective(make_parameters(QuadraticCost::schema(), {}));
  const Score score = objective.evaluate(study_trace());
  const double expected = ramp_cost(1, 0.5) + still_cost(1, 0.5);
  EXPECT_NEAR(score.cost, expected, 1e-9 * expected);
  EXPECT_NEAR(score.metrics.at("cost.ramp"), ramp_cost(1, 0.5), 1e-9 * expected);
  EXPECT_NEAR(score.metrics.at("cost.still"), still_cost(1, 0.5), 1e-9 * expected);
  EXPECT_NEAR(score.metrics.at("cost_effort.still"), (kN + 1) * 0.5 * kD * kD, 1e-9);
  EXPECT_NEAR(score.metrics.at("cost_error.ramp"), kA * kA * 0.01 * kSumK2, 1e-9);
  EXPECT_DOUBLE_EQ(score.metrics.at("cost"), score.cost);
  // The standard metrics come along.
  EXPECT_NEAR(score.metrics.at("iae.still"), kC * kT, 1e-9);
  EXPECT_NEAR(score.metrics.at("peak_effort.still"), 7.0, 1e-12);
}

TEST(QuadraticCost, WeightsAndSampleCountAreHonoured) {
  const QuadraticCost objective(make_parameters(
      QuadraticCost::schema(), {{"p", std::vector<double>{2.0, 10.0}},
                                {"q", std::vector<double>{0.1, 0.0}},
                                {"joints", std::vector<std::string>{"ramp", "still"}}}));
  const Score score = objective.evaluate(study_trace());
  EXPECT_NEAR(score.cost, ramp_cost(2, 0.1) + still_cost(10, 0), 1e-9 * score.cost);

  // N = 123: t_k = 0.2 k, sum (0.2 k)^2 = 0.04 N (N + 1) (2N + 1) / 6.
  const QuadraticCost coarse(make_parameters(
      QuadraticCost::schema(),
      {{"samples", std::int64_t{123}}, {"joints", std::vector<std::string>{"ramp"}}}));
  const double n = 123;
  const double expected = kA * kA * 0.04 * n * (n + 1) * (2 * n + 1) / 6 + (n + 1) * 0.5 * kB * kB;
  EXPECT_NEAR(coarse.evaluate(study_trace()).cost, expected, 1e-9 * expected);
}

TEST(QuadraticCost, JointSelectionScoresOnlyTheListedJoints) {
  const QuadraticCost objective(
      make_parameters(QuadraticCost::schema(), {{"joints", std::vector<std::string>{"still"}}}));
  const Score score = objective.evaluate(study_trace());
  EXPECT_NEAR(score.cost, still_cost(1, 0.5), 1e-9 * score.cost);
  EXPECT_EQ(score.metrics.count("cost.ramp"), 0u);
  // "all" is the same as the empty default.
  const QuadraticCost all(
      make_parameters(QuadraticCost::schema(), {{"joints", std::vector<std::string>{"all"}}}));
  EXPECT_DOUBLE_EQ(
      all.evaluate(study_trace()).cost,
      QuadraticCost(make_parameters(QuadraticCost::schema(), {})).evaluate(study_trace()).cost);
}

TEST(QuadraticCost, NormaliseDividesByAngleScaleAndEffortLimit) {
  const QuadraticCost objective(
      make_parameters(QuadraticCost::schema(), {{"normalise", true},
                                                {"angle_scale", std::vector<double>{0.01}},
                                                {"joints", std::vector<std::string>{"still"}}}));
  // still: error 0.05 / 0.01 = 5, effort 7 / 28 = 0.25.
  const double expected = (kN + 1) * (25.0 + 0.5 * 0.0625);
  EXPECT_NEAR(objective.evaluate(study_trace()).cost, expected, 1e-9 * expected);
}

TEST(QuadraticCost, NonFiniteCostIsARuntimeFailureNamingTheJoint) {
  Trace trace = study_trace();
  trace.effort[1][12300] = std::numeric_limits<double>::quiet_NaN();  // t = 12.3 s, a point
  const QuadraticCost objective(make_parameters(QuadraticCost::schema(), {}));
  SIMTUNE_EXPECT_THROWS_MESSAGE((void)objective.evaluate(trace), RuntimeFailure,
                                "not finite.*still|still.*not finite");
}

TEST(QuadraticCost, MissingJointAndBadParametersAreClearErrors) {
  const QuadraticCost objective(
      make_parameters(QuadraticCost::schema(), {{"joints", std::vector<std::string>{"elbow"}}}));
  SIMTUNE_EXPECT_THROWS_MESSAGE((void)objective.evaluate(study_trace()), RuntimeFailure,
                                "'elbow'.*ramp, still|ramp, still.*'elbow'");
  EXPECT_THROW(QuadraticCost(make_parameters(QuadraticCost::schema(),
                                             {{"joints", std::vector<std::string>{"a", "a"}}})),
               ParameterError);
  EXPECT_THROW(QuadraticCost(make_parameters(QuadraticCost::schema(),
                                             {{"joints", std::vector<std::string>{"a", "b", "c"}},
                                              {"p", std::vector<double>{1, 2}}})),
               ParameterError);
  // With joints: all the length is checked against the trace.
  const QuadraticCost all(
      make_parameters(QuadraticCost::schema(), {{"q", std::vector<double>{1, 2, 3}}}));
  EXPECT_THROW((void)all.evaluate(study_trace()), RuntimeFailure);
  EXPECT_THROW((void)all.evaluate(Trace{}), RuntimeFailure);
}

}  // namespace
}  // namespace simtune::objectives
