// Known minima at known minimisers (Surjanovic & Bingham), and no sampled point below them.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "synthetic_functions.hpp"
#include "synthetic_problem.hpp"

namespace simtune::synthetic {
namespace {

SyntheticProblem make_problem(const std::string& function) {
  Parameters given;
  given.set("function", function);
  return SyntheticProblem(complete(SyntheticProblem::schema(), given));
}

TEST(SyntheticFunctions, KnownMinimaAtKnownMinimisers) {
  for (const auto& info : all_functions()) {
    for (const auto& x : info.minimisers) {
      // The published minimisers have 4-6 digits, the minima 5-6: agree to 1e-5.
      EXPECT_NEAR(evaluate(info.function, x), info.minimum, 1e-5) << info.name;
    }
  }
}

TEST(SyntheticFunctions, HandComputedValues) {
  // Branin at the origin: (-6)^2 + 10 (1 - 1/(8 pi)) + 10.
  const double t = 1.0 / (8.0 * 3.14159265358979323846);
  EXPECT_NEAR(branin(std::vector<double>{0.0, 0.0}), 36.0 + 10.0 * (1.0 - t) + 10.0, 1e-12);
  // Rosenbrock at the origin: (d-1) terms of (0-1)^2.
  EXPECT_DOUBLE_EQ(rosenbrock(std::vector<double>(5, 0.0)), 4.0);
  // Ackley at x = 1 in every coordinate: -20 exp(-0.2) - e + 20 + e.
  EXPECT_NEAR(ackley(std::vector<double>(5, 1.0)), 20.0 - 20.0 * std::exp(-0.2), 1e-12);
}

TEST(SyntheticFunctions, NoRandomPointBelowTheMinimum) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const auto& info : all_functions()) {
    const SearchSpace space(info.box);
    std::vector<double> u(space.size());
    for (int k = 0; k < 20000; ++k) {
      for (double& ui : u) ui = unit(rng);
      const auto x = space.to_physical(u);
      ASSERT_GE(evaluate(info.function, x), info.minimum - 1e-6) << info.name;
    }
  }
}

TEST(SyntheticFunctions, OptimaAreNotAtTheBoxCentre) {
  for (const auto& name : {"rosenbrock5", "ackley5"}) {
    const auto& info = function_info(name);
    const SearchSpace space(info.box);
    const auto u = space.to_unit(info.minimisers.front());
    for (double ui : u) EXPECT_GT(std::abs(ui - 0.5), 0.09) << name;
  }
}

TEST(SyntheticProblem, EvaluatesThroughTheProblemInterface) {
  auto problem = make_problem("hartmann6");
  ASSERT_EQ(problem.space().size(), 6u);
  ASSERT_TRUE(problem.known_minimum().has_value());
  EXPECT_DOUBLE_EQ(*problem.known_minimum(), -3.32237);
  const auto outcome = problem.evaluate(function_info("hartmann6").minimisers.front());
  ASSERT_TRUE(outcome.ok);
  EXPECT_NEAR(outcome.cost, -3.32237, 1e-5);
  const auto wrong = problem.evaluate(std::vector<double>{0.5});
  EXPECT_FALSE(wrong.ok);
  EXPECT_EQ(wrong.reason, FailureReason::kInvalidParameters);
}

TEST(SyntheticProblem, DefaultIsBraninAndBoxesMatch) {
  auto problem = make_problem("branin");
  const auto& dims = problem.space().dimensions();
  ASSERT_EQ(dims.size(), 2u);
  EXPECT_DOUBLE_EQ(dims[0].lower, -5.0);
  EXPECT_DOUBLE_EQ(dims[1].upper, 15.0);
  auto ackley_problem = make_problem("ackley5");
  EXPECT_DOUBLE_EQ(ackley_problem.space().dimensions()[3].lower, -3.0);
  EXPECT_DOUBLE_EQ(ackley_problem.space().dimensions()[3].upper, 7.0);
}

}  // namespace
}  // namespace simtune::synthetic
