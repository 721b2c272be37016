// Known answers for example.effort_weighted_ise: integrals of constant and linear signals.
#include <gtest/gtest.h>

#include <simtune/error.hpp>
#include <simtune/parameters.hpp>

#include "effort_weighted_ise.hpp"

namespace {

// A trace of `n` samples over [0, duration] with the given channels, all signals zero.
simtune::Trace make_trace(const std::vector<std::string>& channels, std::size_t n, double duration,
                          double effort_limit) {
  simtune::Trace t;
  t.channels = channels;
  t.effort_limit.assign(channels.size(), effort_limit);
  t.control_period = duration / static_cast<double>(n - 1);
  t.duration = duration;
  for (std::size_t k = 0; k < n; ++k) t.time.push_back(t.control_period * static_cast<double>(k));
  const std::vector<double> zeros(n, 0.0);
  t.q.assign(channels.size(), zeros);
  t.qd.assign(channels.size(), zeros);
  t.q_ref.assign(channels.size(), zeros);
  t.effort.assign(channels.size(), zeros);
  return t;
}

example::EffortWeightedIse make_objective(double weight, std::vector<std::string> joints = {}) {
  simtune::Parameters given;
  given.set("effort_weight", weight);
  given.set("joints", std::move(joints));
  return example::EffortWeightedIse(simtune::complete(example::EffortWeightedIse::schema(), given));
}

TEST(EffortWeightedIse, ConstantErrorIntegratesToErrorSquaredTimesDuration) {
  auto trace = make_trace({"a"}, 201, 2.0, 10.0);
  for (auto& q : trace.q[0]) q = -0.1;  // e = q_ref - q = 0.1
  const auto score = make_objective(0.0).evaluate(trace);
  EXPECT_NEAR(score.cost, 0.01 * 2.0, 1e-12);
  EXPECT_NEAR(score.metrics.at("ise.a"), 0.02, 1e-12);
}

TEST(EffortWeightedIse, LinearErrorGivesOneThird) {
  // e(t) = t on [0, 1]: int e^2 = 1/3; the trapezoidal rule errs by (b - a) h^2 / 12 * e''.
  auto trace = make_trace({"a"}, 1001, 1.0, 10.0);
  trace.q_ref[0] = trace.time;
  const auto score = make_objective(0.0).evaluate(trace);
  EXPECT_NEAR(score.cost, 1.0 / 3.0, 2e-7);
}

TEST(EffortWeightedIse, EffortIsNormalisedByTheLimitAndWeighted) {
  auto trace = make_trace({"a"}, 101, 2.0, 40.0);
  for (auto& u : trace.effort[0]) u = 20.0;  // half the limit: (1/2)^2 * 2 s = 0.5
  const auto score = make_objective(4.0).evaluate(trace);
  EXPECT_NEAR(score.metrics.at("effort.a"), 0.5, 1e-12);
  EXPECT_NEAR(score.cost, 4.0 * 0.5, 1e-12);
}

TEST(EffortWeightedIse, OnlySelectedJointsCount) {
  auto trace = make_trace({"a", "b"}, 11, 1.0, 10.0);
  for (auto& q : trace.q[0]) q = 1.0;  // e_a = -1
  for (auto& q : trace.q[1]) q = 2.0;  // e_b = -2
  EXPECT_NEAR(make_objective(0.0).evaluate(trace).cost, 1.0 + 4.0, 1e-12);
  const auto only_b = make_objective(0.0, {"b"}).evaluate(trace);
  EXPECT_NEAR(only_b.cost, 4.0, 1e-12);
  EXPECT_EQ(only_b.metrics.count("ise.a"), 0u);
}

TEST(EffortWeightedIse, UnknownJointIsARuntimeFailureNamingIt) {
  const auto trace = make_trace({"a"}, 11, 1.0, 10.0);
  try {
    (void)make_objective(0.0, {"elbow"}).evaluate(trace);
    FAIL() << "expected a RuntimeFailure";
  } catch (const simtune::RuntimeFailure& e) {
    EXPECT_NE(std::string(e.what()).find("'elbow'"), std::string::npos) << e.what();
  }
}

}  // namespace
