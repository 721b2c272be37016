// gp_ei end to end: determinism, beating random search on Branin, avoiding failures without
// regressing them, batches, and clear errors for bad inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "gp_ei_optimizer.hpp"
#include "random_search.hpp"
#include "simtune/error.hpp"
#include "synthetic_functions.hpp"

namespace simtune::gp_ei {
namespace {

std::unique_ptr<GpEiOptimizer> make(Parameters given = {}) {
  return std::make_unique<GpEiOptimizer>(complete(GpEiOptimizer::schema(), std::move(given)));
}

struct RunResult {
  std::vector<std::vector<double>> asks;
  double best = INFINITY;
};

RunResult run_on(Optimizer& opt, problems_synthetic::Function function, std::size_t evaluations,
                 std::uint64_t seed) {
  const auto& info = problems_synthetic::function_info(function);
  const SearchSpace space(info.box);
  opt.begin(space, evaluations, seed);
  RunResult result;
  for (std::size_t k = 0; k < evaluations; ++k) {
    auto u = opt.ask();
    const double f = problems_synthetic::evaluate(function, space.to_physical(u));
    result.best = std::min(result.best, f);
    opt.tell(u, Outcome::success(f));
    result.asks.push_back(std::move(u));
  }
  return result;
}

TEST(GpEi, BitIdenticalAsksForASeed) {
  auto opt = make();
  const auto a = run_on(*opt, problems_synthetic::Function::kBranin, 14, 3);
  const auto b = run_on(*opt, problems_synthetic::Function::kBranin, 14, 3);
  EXPECT_EQ(a.asks, b.asks);
  auto other = make();
  EXPECT_EQ(run_on(*other, problems_synthetic::Function::kBranin, 14, 3).asks, a.asks);
  EXPECT_NE(run_on(*other, problems_synthetic::Function::kBranin, 14, 4).asks, a.asks);
}

TEST(GpEi, BeatsRandomSearchOnBranin) {
  std::vector<double> gp_regret, random_regret;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    auto gp = make();
    baseline_optimizers::RandomSearch random(
        complete(baseline_optimizers::RandomSearch::schema(), {}));
    const double minimum =
        problems_synthetic::function_info(problems_synthetic::Function::kBranin).minimum;
    gp_regret.push_back(run_on(*gp, problems_synthetic::Function::kBranin, 25, seed).best -
                        minimum);
    random_regret.push_back(run_on(random, problems_synthetic::Function::kBranin, 25, seed).best -
                            minimum);
  }
  std::sort(gp_regret.begin(), gp_regret.end());
  std::sort(random_regret.begin(), random_regret.end());
  EXPECT_LT(gp_regret[2], random_regret[2]);
  EXPECT_LT(gp_regret[2], 0.05);  // random search's median is around 1 after 25 evaluations
}

// The asks come in three phases: the initial guesses as given, then the space-filling design,
// then model-based points. The first two phases do not depend on the costs told; the third does,
// so two runs told different costs agree on the first 2 + 3 asks and differ on the sixth.
TEST(GpEi, AsksTheInitialGuessesThenTheDesignThenModelPoints) {
  std::vector<Dimension> dims{{"a", 0, 1}, {"b", 0, 1}, {"c", 0, 1}};
  SearchSpace space(dims);
  space.initial_guesses = {{0.1, 0.2, 0.3}, {0.9, 0.8, 0.7}};
  auto asks_told = [&](const std::vector<double>& minimiser) {
    Parameters p;
    p.set("initial_design", std::int64_t{3});
    auto opt = make(p);
    opt->begin(space, 10, 1);
    EXPECT_EQ(opt->design_size(), 5u);
    std::vector<std::vector<double>> asks;
    for (int k = 0; k < 6; ++k) {
      auto u = opt->ask();
      double f = 0;
      for (std::size_t i = 0; i < u.size(); ++i) f += (u[i] - minimiser[i]) * (u[i] - minimiser[i]);
      opt->tell(u, Outcome::success(f));
      asks.push_back(std::move(u));
    }
    return asks;
  };
  const auto a = asks_told({0.2, 0.2, 0.2});
  const auto b = asks_told({0.8, 0.3, 0.9});
  EXPECT_EQ(a[0], space.initial_guesses[0]);
  EXPECT_EQ(a[1], space.initial_guesses[1]);
  for (int k = 2; k < 5; ++k) {
    EXPECT_EQ(a[k], b[k]) << "design point " << k << " depends on the costs told";
    EXPECT_NE(a[k], a[0]);
    EXPECT_NE(a[k], a[1]);
    for (double x : a[k]) {
      EXPECT_GE(x, 0.0);
      EXPECT_LE(x, 1.0);
    }
  }
  EXPECT_NE(a[5], b[5]) << "the first model point ignores the costs told";
}

// f has its unconstrained minimum at u0 = 0.85, inside the region u0 > 0.6 where trials fail;
// the feasible optimum is on the boundary u0 = 0.6.
Outcome constrained(std::span<const double> u) {
  if (u[0] > 0.6) return Outcome::failure(FailureReason::kDiverged, "unstable");
  return Outcome::success((u[0] - 0.85) * (u[0] - 0.85) + (u[1] - 0.4) * (u[1] - 0.4));
}

TEST(GpEi, FailuresAreNotRegressedButAvoided) {
  // The GP of the successes alone keeps predicting lower costs towards u0 = 0.85, deep in the
  // failing region; only the failure classifier can stop the asks from following it there.
  const SearchSpace space({{"a", 0, 1}, {"b", 0, 1}});
  auto opt = make();
  opt->begin(space, 30, 2);
  std::size_t deep_in_failing_region = 0, asked_after_design = 0;
  std::vector<double> distance_to_boundary;
  double best = INFINITY;
  for (int k = 0; k < 30; ++k) {
    const auto u = opt->ask();
    const Outcome outcome = constrained(u);
    if (k >= static_cast<int>(opt->design_size())) {
      ++asked_after_design;
      if (u[0] > 0.75) ++deep_in_failing_region;
      distance_to_boundary.push_back(std::abs(u[0] - 0.6));
      // The GP regresses successes only.
      EXPECT_EQ(opt->regression_size(), opt->successes());
    }
    if (outcome.ok) best = std::min(best, outcome.cost);
    opt->tell(u, outcome);
  }
  EXPECT_GT(opt->failures(), 0u);
  EXPECT_LT(static_cast<double>(deep_in_failing_region),
            0.25 * static_cast<double>(asked_after_design));
  std::sort(distance_to_boundary.begin(), distance_to_boundary.end());
  EXPECT_LT(distance_to_boundary[distance_to_boundary.size() / 2], 0.1);  // it found the edge
  EXPECT_LT(best, 0.0625 + 0.02);  // (0.6 - 0.85)^2 is the feasible minimum
}

TEST(GpEi, NonFiniteCostIsAFailure) {
  const SearchSpace space({{"a", 0, 1}});
  auto opt = make();
  opt->begin(space, 10, 1);
  for (int k = 0; k < 6; ++k) {
    const auto u = opt->ask();
    opt->tell(u, k == 2 ? Outcome::success(NAN) : Outcome::success(u[0] * u[0]));
  }
  EXPECT_EQ(opt->failures(), 1u);
  EXPECT_EQ(opt->successes(), 5u);
}

class GpEiBatch : public ::testing::TestWithParam<std::string> {};

TEST_P(GpEiBatch, BatchesOfTwoAreDistinctAndMakeProgress) {
  Parameters p;
  p.set("batch.strategy", GetParam());
  auto opt = make(p);
  const auto& info = problems_synthetic::function_info(problems_synthetic::Function::kBranin);
  const SearchSpace space(info.box);
  opt->begin(space, 24, 7);
  double best = INFINITY;
  for (int round = 0; round < 12; ++round) {
    const auto batch = opt->ask_batch(2);
    ASSERT_EQ(batch.size(), 2u);
    EXPECT_GT(std::max(std::abs(batch[0][0] - batch[1][0]), std::abs(batch[0][1] - batch[1][1])),
              1e-6)
        << GetParam() << " round " << round;
    for (const auto& u : batch) {
      const double f = problems_synthetic::branin(space.to_physical(u));
      best = std::min(best, f);
      opt->tell(u, Outcome::success(f));
    }
  }
  EXPECT_LT(best - info.minimum, 0.5) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Strategies, GpEiBatch,
                         ::testing::Values("kriging_believer", "constant_liar",
                                           "local_penalisation"));

TEST(GpEi, RejectsBadInputs) {
  const SearchSpace space({{"a", 0, 1}, {"b", 0, 1}});
  Parameters p;
  p.set("initial_design", std::int64_t{8});
  auto opt = make(p);
  EXPECT_THROW(opt->begin(space, 5, 1), ParameterError);  // budget below the initial design
  EXPECT_NO_THROW(opt->begin(space, 8, 1));
  EXPECT_THROW(make()->begin(space, 0, 1), InputError);
  auto too_many = space;
  too_many.initial_guesses.assign(4, {0.5, 0.5});
  EXPECT_THROW(make()->begin(too_many, 3, 1), InputError);
  auto outside = space;
  outside.initial_guesses = {{0.5, -0.1}};
  EXPECT_THROW(make()->begin(outside, 10, 1), InputError);
  Parameters noise;
  noise.set("noise.min", 0.5);
  noise.set("noise.max", 0.1);
  EXPECT_THROW(make(noise), ParameterError);
  Parameters kernel;
  kernel.set("kernel", std::string("rbf"));
  EXPECT_THROW(make(kernel), InputError);
  EXPECT_THROW(make()->ask(), RuntimeFailure);  // ask before begin
  auto ok = make();
  ok->begin(space, 5, 1);
  EXPECT_THROW(ok->tell(std::vector<double>{0.5}, Outcome::success(1.0)), InputError);
}

}  // namespace
}  // namespace simtune::gp_ei
