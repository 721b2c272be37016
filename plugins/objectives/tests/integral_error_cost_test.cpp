#include "integral_error_cost.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "make_parameters.hpp"
#include "synthetic_trace.hpp"

namespace simtune::objectives {
namespace {

using simtune::testing::make_parameters;
using simtune::testing::synthetic_trace;

// e_a(t) = exp(-t), e_b(t) = 2 exp(-t) over 30 s: IAE 1 and 2, ISE 1/2 and 2, ITAE 1 and 2.
Trace decay_trace() {
  return synthetic_trace(
      {{"a", [](double t) { return -std::exp(-t); }, [](double) { return 0.0; }},
       {"b", [](double t) { return 1 - 2 * std::exp(-t); }, [](double) { return 1.0; }}},
      1e-3, 30);
}

TEST(IntegralErrorCost, CostsAreWeightedSumsOfClosedForms) {
  const auto trace = decay_trace();
  EXPECT_NEAR(IaeCost(make_parameters(IaeCost::schema(), {})).evaluate(trace).cost, 3.0, 1e-5);
  EXPECT_NEAR(IseCost(make_parameters(IseCost::schema(), {})).evaluate(trace).cost, 2.5, 1e-5);
  EXPECT_NEAR(ItaeCost(make_parameters(ItaeCost::schema(), {})).evaluate(trace).cost, 3.0, 1e-5);
  const IaeCost weighted(
      make_parameters(IaeCost::schema(), {{"weights", std::vector<double>{2, 0.5}}}));
  const Score score = weighted.evaluate(trace);
  EXPECT_NEAR(score.cost, 2 * 1 + 0.5 * 2, 1e-5);
  EXPECT_NEAR(score.metrics.at("cost.b"), 1.0, 1e-5);
  EXPECT_NEAR(score.metrics.at("ise.b"), 2.0, 1e-5);  // standard metrics are included
  const ItaeCost only_b(
      make_parameters(ItaeCost::schema(), {{"joints", std::vector<std::string>{"b"}}}));
  EXPECT_NEAR(only_b.evaluate(trace).cost, 2.0, 1e-5);
}

TEST(IntegralErrorCost, NonFiniteTraceIsARuntimeFailure) {
  auto trace = decay_trace();
  trace.q[0][5] = std::nan("");
  EXPECT_THROW((void)IaeCost(make_parameters(IaeCost::schema(), {})).evaluate(trace),
               RuntimeFailure);
}

}  // namespace
}  // namespace simtune::objectives
