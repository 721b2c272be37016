// Known minima at known minimisers (Surjanovic & Bingham), and no sampled point below them.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "synthetic_functions.hpp"
#include "synthetic_problem.hpp"

namespace simtune::problems_synthetic {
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
  // Six-hump camel: 0 at the origin (a saddle); at (1, 1): (4 - 2.1 + 1/3) + 1 + 0.
  EXPECT_DOUBLE_EQ(six_hump_camel(std::vector<double>{0.0, 0.0}), 0.0);
  EXPECT_NEAR(six_hump_camel(std::vector<double>{1.0, 1.0}), 1.9 + 1.0 / 3.0 + 1.0, 1e-12);
  // Goldstein-Price at the origin: (1 + 19) (30 + 0) = 600.
  EXPECT_DOUBLE_EQ(goldstein_price(std::vector<double>{0.0, 0.0}), 600.0);
  // Easom at the origin: -exp(-2 pi^2).
  const double pi = 3.14159265358979323846;
  EXPECT_NEAR(easom(std::vector<double>{0.0, 0.0}), -std::exp(-2.0 * pi * pi), 1e-20);
  // Styblinski-Tang: 0 at the origin, (1 - 16 + 5) / 2 per coordinate at 1.
  EXPECT_DOUBLE_EQ(styblinski_tang(std::vector<double>(4, 0.0)), 0.0);
  EXPECT_DOUBLE_EQ(styblinski_tang(std::vector<double>(4, 1.0)), -20.0);
  // Dixon-Price at (1, 1, 1, 1): 0 + 2 + 3 + 4.
  EXPECT_DOUBLE_EQ(dixon_price(std::vector<double>(4, 1.0)), 9.0);
  // Rastrigin: 1 per coordinate at integers +-1, 20.25 per coordinate at 0.5.
  EXPECT_NEAR(rastrigin(std::vector<double>(4, 1.0)), 4.0, 1e-12);
  EXPECT_NEAR(rastrigin(std::vector<double>(4, 0.5)), 81.0, 1e-12);
  // Zakharov at x = 1 (d = 6): 6 + s^2 + s^4 with s = 0.5 (1 + ... + 6) = 10.5.
  EXPECT_DOUBLE_EQ(zakharov(std::vector<double>(6, 1.0)), 6.0 + 110.25 + 12155.0625);
  // Trid at the origin: d.
  EXPECT_DOUBLE_EQ(trid(std::vector<double>(6, 0.0)), 6.0);
  // Powell at x = 1: (1 + 10)^2 + 0 + (1 - 2)^4 + 0 per block of four.
  EXPECT_DOUBLE_EQ(powell(std::vector<double>(8, 1.0)), 244.0);
  // Levy at x = 1 except x_1 = -3 (w_1 = 0): sin^2(0) + (0 - 1)^2 (1 + 10 sin^2(1)).
  std::vector<double> levy_point(10, 1.0);
  levy_point[0] = -3.0;
  EXPECT_NEAR(levy(levy_point), 1.0 + 10.0 * std::sin(1.0) * std::sin(1.0), 1e-12);
  // The log-gain functions at gains of 1: Rosenbrock of 0 (d - 1), the ellipsoid's weighted
  // squared optimum, Styblinski-Tang of u = -1 ((1 - 16 - 5) / 2 per coordinate).
  EXPECT_NEAR(rosenbrock_log(std::vector<double>(4, 1.0)), 3.0, 1e-12);
  const double ellipsoid_at_one = 1.0 * 1.0 + std::pow(10.0, 1.2) * 0.25 +
                                  std::pow(10.0, 2.4) * 4.0 + std::pow(10.0, 3.6) * 0.09 +
                                  std::pow(10.0, 4.8) * 2.25 + 1e6 * 0.49;
  EXPECT_NEAR(ellipsoid_log(std::vector<double>(6, 1.0)), ellipsoid_at_one,
              1e-9 * ellipsoid_at_one);
  EXPECT_NEAR(styblinski_tang_log(std::vector<double>(3, 1.0)), -30.0, 1e-12);
  // Shekel at the first well's centre (4, 4, 4, 4) is -10.5363 (VLSE's rounded minimum), a
  // little above the polished one; at the origin every well is far: -sum 1 / (|c_i|^2 + beta_i).
  EXPECT_NEAR(shekel(std::vector<double>(4, 4.0)), -10.536283726219603, 1e-12);
  EXPECT_GT(shekel(std::vector<double>(4, 4.0)), function_info("shekel4").minimum);
  // Colville at the origin: 100 * 0 + 1 + 1 + 0 + 10.1 * 2 + 19.8 = 42.
  EXPECT_NEAR(colville(std::vector<double>(4, 0.0)), 42.0, 1e-12);
  // Beale at the origin: 1.5^2 + 2.25^2 + 2.625^2.
  EXPECT_NEAR(beale(std::vector<double>{0.0, 0.0}), 2.25 + 5.0625 + 6.890625, 1e-12);
}

TEST(SyntheticFunctions, EveryFunctionHasASourceAndAMinimiserInItsBox) {
  EXPECT_GE(all_functions().size(), 18u);
  std::size_t log_scaled = 0;
  for (const auto& info : all_functions()) {
    EXPECT_FALSE(info.source.empty()) << info.name;
    EXPECT_FALSE(info.kind.empty()) << info.name;
    EXPECT_GE(info.box.size(), 2u) << info.name;
    EXPECT_LE(info.box.size(), 10u) << info.name;
    ASSERT_FALSE(info.minimisers.empty()) << info.name;
    for (const auto& x : info.minimisers) {
      ASSERT_EQ(x.size(), info.box.size()) << info.name;
      for (std::size_t i = 0; i < x.size(); ++i) {
        EXPECT_GE(x[i], info.box[i].lower) << info.name;
        EXPECT_LE(x[i], info.box[i].upper) << info.name;
      }
    }
    if (info.box.front().log) ++log_scaled;
  }
  EXPECT_GE(log_scaled, 3u);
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
  for (const auto& name : {"rosenbrock5", "ackley5", "rastrigin4", "zakharov6", "rosenbrock4_log",
                           "styblinski_tang3_log"}) {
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

// Without a `function` parameter the problem is Branin; and every problem's search space is its
// function's box, dimension by dimension (bounds and log scale).
TEST(SyntheticProblem, DefaultIsBraninAndEveryProblemHasItsFunctionsBox) {
  auto expect_box = [](const SyntheticProblem& problem, const FunctionInfo& info) {
    const auto& dims = problem.space().dimensions();
    ASSERT_EQ(dims.size(), info.box.size()) << info.name;
    for (std::size_t i = 0; i < dims.size(); ++i) {
      EXPECT_EQ(dims[i].lower, info.box[i].lower) << info.name << " dimension " << i;
      EXPECT_EQ(dims[i].upper, info.box[i].upper) << info.name << " dimension " << i;
      EXPECT_EQ(dims[i].log, info.box[i].log) << info.name << " dimension " << i;
    }
  };
  const SyntheticProblem by_default(complete(SyntheticProblem::schema(), {}));
  expect_box(by_default, function_info(Function::kBranin));
  EXPECT_DOUBLE_EQ(by_default.space().dimensions()[0].lower, -5.0);
  EXPECT_DOUBLE_EQ(by_default.space().dimensions()[1].upper, 15.0);
  for (const auto& info : all_functions()) expect_box(make_problem(info.name), info);
}

}  // namespace
}  // namespace simtune::problems_synthetic
