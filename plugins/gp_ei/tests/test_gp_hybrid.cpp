// gp_hybrid: the quadratic trust-region step on known quadratics, determinism, refinement to the
// known minimum that plain GP-EI does not reach, failures, noise, and bad inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "gp_ei_optimizer.hpp"
#include "gp_hybrid_optimizer.hpp"
#include "local_quadratic.hpp"
#include "simtune/error.hpp"
#include "synthetic_functions.hpp"

namespace simtune::gp_ei {
namespace {

GpHybridOptimizer make(Parameters given = {}) {
  return GpHybridOptimizer(complete(GpHybridOptimizer::schema(), std::move(given)));
}

// A convex quadratic with a cross term, minimum 2 at (0.3, 0.6, 0.45).
double bowl(const std::vector<double>& x) {
  const double a = x[0] - 0.3, b = x[1] - 0.6, c = x[2] - 0.45;
  return 2.0 + 3.0 * a * a + b * b + 2.0 * c * c + a * b;
}

TEST(LocalQuadratic, FindsTheMinimiserOfAQuadraticFromScatteredPoints) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::vector<double>> xs;
  std::vector<double> ys;
  const std::vector<double> centre{0.35, 0.5, 0.5};
  for (int k = 0; k < 12; ++k) {  // fewer than the 10 + 3 of a full fit plus spares, more than 10
    std::vector<double> x(3);
    for (std::size_t i = 0; i < 3; ++i) x[i] = centre[i] + 0.2 * (unit(rng) - 0.5);
    xs.push_back(x);
    ys.push_back(bowl(x));
  }
  const auto step = quadratic_step(xs, ys, centre, 0.2, rng);
  ASSERT_TRUE(step.has_value());
  EXPECT_NEAR(step->x[0], 0.3, 1e-6);
  EXPECT_NEAR(step->x[1], 0.6, 1e-6);
  EXPECT_NEAR(step->x[2], 0.45, 1e-6);
  EXPECT_NEAR(step->model_centre, bowl(centre), 1e-8);
  EXPECT_NEAR(step->predicted_decrease, bowl(centre) - 2.0, 1e-8);
}

TEST(LocalQuadratic, StaysInsideTheTrustRegionAndTheCube) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::vector<double>> xs;
  std::vector<double> ys;
  const std::vector<double> centre{0.95, 0.9, 0.1};
  for (int k = 0; k < 15; ++k) {
    std::vector<double> x(3);
    for (std::size_t i = 0; i < 3; ++i)
      x[i] = std::clamp(centre[i] + 0.1 * (unit(rng) - 0.5), 0.0, 1.0);
    xs.push_back(x);
    ys.push_back(bowl(x));
  }
  const auto step = quadratic_step(xs, ys, centre, 0.05, rng);
  ASSERT_TRUE(step.has_value());
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LE(std::abs(step->x[i] - centre[i]), 0.05 + 1e-12);
    EXPECT_GE(step->x[i], 0.0);
    EXPECT_LE(step->x[i], 1.0);
  }
  EXPECT_GT(step->predicted_decrease, 0.0);
  // Too few points: no model.
  xs.resize(4);
  ys.resize(4);
  EXPECT_FALSE(quadratic_step(xs, ys, centre, 0.05, rng).has_value());
}

TEST(LocalQuadratic, CoordinateDesignDeterminesASeparableIllConditionedBowl) {
  // BBOB's ellipsoid in 6-D (condition 1e6, optimum off the centre) with scattered far points:
  // the centre and its 2d coordinate steps pin the gradient and the Hessian's diagonal, and the
  // least-norm choice of the remaining entries is the true (zero) one, so the step is the
  // minimiser as soon as it lies in the trust region.
  const std::size_t d = 6;
  const std::vector<double> optimum{0.55, 0.4, 0.62, 0.45, 0.58, 0.52};
  auto ellipsoid = [&](const std::vector<double>& x) {
    double f = 0;
    for (std::size_t i = 0; i < d; ++i)
      f += std::pow(10.0, 6.0 * static_cast<double>(i) / 5.0) * (x[i] - optimum[i]) *
           (x[i] - optimum[i]);
    return f;
  };
  const std::vector<double> centre(d, 0.5);
  const auto design = coordinate_design(centre, 0.2);
  ASSERT_EQ(design.size(), 2 * d);
  for (std::size_t k = 0; k < 2 * d; ++k)
    for (std::size_t i = 0; i < d; ++i)
      EXPECT_DOUBLE_EQ(design[k][i], i != k % d ? 0.5 : k < d ? 0.7 : 0.3);
  // At a bound both steps go inwards, so that the axis keeps three distinct points.
  const auto at_bound = coordinate_design({0.9, 0.05}, 0.2);
  EXPECT_NEAR(at_bound[0][0], 0.7, 1e-12);
  EXPECT_NEAR(at_bound[2][0], 0.5, 1e-12);
  EXPECT_NEAR(at_bound[1][1], 0.25, 1e-12);
  EXPECT_NEAR(at_bound[3][1], 0.45, 1e-12);
  std::vector<std::vector<double>> xs{centre};
  for (const auto& x : design) xs.push_back(x);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < 8; ++k) {
    std::vector<double> x(d);
    for (auto& xi : x) xi = unit(rng);
    xs.push_back(x);
  }
  std::vector<double> ys;
  for (const auto& x : xs) ys.push_back(ellipsoid(x));
  const auto step = quadratic_step(xs, ys, centre, 0.2, rng);
  ASSERT_TRUE(step.has_value());
  for (std::size_t i = 0; i < d; ++i) EXPECT_NEAR(step->x[i], optimum[i], 1e-6) << i;
  EXPECT_NEAR(step->predicted_decrease, ellipsoid(centre), 1e-6 * ellipsoid(centre));
}

struct Run {
  std::vector<std::vector<double>> asks;
  double best = INFINITY;
};

template <class Objective>
Run run(Optimizer& opt, const SearchSpace& space, std::size_t evaluations, std::uint64_t seed,
        Objective&& objective) {
  opt.begin(space, evaluations, seed);
  Run r;
  for (std::size_t k = 0; k < evaluations; ++k) {
    auto u = opt.ask();
    for (double ui : u) {
      EXPECT_GE(ui, 0.0);
      EXPECT_LE(ui, 1.0);
    }
    const Outcome o = objective(u);
    if (o.ok) r.best = std::min(r.best, o.cost);
    opt.tell(u, o);
    r.asks.push_back(std::move(u));
  }
  return r;
}

Outcome branin_unit(const SearchSpace& space, const std::vector<double>& u) {
  return Outcome::success(problems_synthetic::branin(space.to_physical(u)));
}

TEST(GpHybrid, BitIdenticalAsksForASeed) {
  const SearchSpace space(problems_synthetic::function_info("branin").box);
  auto f = [&](const std::vector<double>& u) { return branin_unit(space, u); };
  auto a = make();
  auto b = make();
  const auto ra = run(a, space, 24, 3, f);
  EXPECT_EQ(ra.asks, run(b, space, 24, 3, f).asks);
  EXPECT_EQ(ra.asks, run(a, space, 24, 3, f).asks);  // begin() resets everything
  EXPECT_NE(ra.asks, run(b, space, 24, 4, f).asks);
}

TEST(GpHybrid, RefinesBraninFarBelowPlainGpEi) {
  // GP-EI keeps exploring and stops near 1e-2 regret after 30 evaluations; the local phase
  // converges superlinearly once it sits in one of the three basins.
  const auto& info = problems_synthetic::function_info("branin");
  const SearchSpace space(info.box);
  auto f = [&](const std::vector<double>& u) { return branin_unit(space, u); };
  std::vector<double> hybrid_regret, gp_regret;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    auto hybrid = make();
    hybrid_regret.push_back(run(hybrid, space, 30, seed, f).best - info.minimum);
    EXPECT_GT(hybrid.local_asks(), 0u);
    GpEiOptimizer gp(complete(GpEiOptimizer::schema(), {}));
    gp_regret.push_back(run(gp, space, 30, seed, f).best - info.minimum);
  }
  std::sort(hybrid_regret.begin(), hybrid_regret.end());
  std::sort(gp_regret.begin(), gp_regret.end());
  EXPECT_LT(hybrid_regret[2], 1e-4);
  EXPECT_LT(hybrid_regret[2], 0.1 * gp_regret[2]);
}

TEST(GpHybrid, SolvesTheLogScaledEllipsoidThatGpEiDoesNot) {
  // ellipsoid6_log is a quadratic of condition 1e6 in the unit coordinates: GP-EI stalls near
  // 1e4 regret after 30 evaluations; the local phase's coordinate design determines the model
  // and its steps reach the minimum (0) to rounding.
  const auto& info = problems_synthetic::function_info("ellipsoid6_log");
  const SearchSpace space(info.box);
  auto f = [&](const std::vector<double>& u) {
    return Outcome::success(problems_synthetic::evaluate(info.function, space.to_physical(u)));
  };
  std::vector<double> hybrid_regret, gp_regret;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    auto hybrid = make();
    hybrid_regret.push_back(run(hybrid, space, 30, seed, f).best - info.minimum);
    GpEiOptimizer gp(complete(GpEiOptimizer::schema(), {}));
    gp_regret.push_back(run(gp, space, 30, seed, f).best - info.minimum);
  }
  std::sort(hybrid_regret.begin(), hybrid_regret.end());
  std::sort(gp_regret.begin(), gp_regret.end());
  EXPECT_LT(hybrid_regret[1], 1e-6);
  EXPECT_GT(gp_regret[1], 1.0);
}

TEST(GpHybrid, FailuresShrinkTheTrustRegionAndAreAvoided) {
  // Unconstrained minimum at u0 = 0.85, inside the failing region u0 > 0.6.
  const SearchSpace space({{"a", 0, 1}, {"b", 0, 1}});
  auto f = [](const std::vector<double>& u) {
    if (u[0] > 0.6) return Outcome::failure(FailureReason::kDiverged, "unstable");
    return Outcome::success((u[0] - 0.85) * (u[0] - 0.85) + (u[1] - 0.4) * (u[1] - 0.4));
  };
  auto opt = make();
  const auto r = run(opt, space, 30, 2, f);
  // The optimum lies on the failure boundary, so refining it fails about every other step; what
  // must not happen is following the successes' model deep into the failing region.
  std::size_t deep = 0;
  for (std::size_t k = r.asks.size() / 2; k < r.asks.size(); ++k) deep += r.asks[k][0] > 0.75;
  EXPECT_LT(deep, r.asks.size() / 8);
  EXPECT_LT(r.best, 0.0625 + 0.005);  // the feasible minimum is (0.6 - 0.85)^2
}

TEST(GpHybrid, NoisyCostsDoNotTrapTheLocalPhase) {
  // 3 % multiplicative noise on a bowl: steps below the noise stop improving, the local phase
  // hands back to GP-EI instead of halving the radius for the rest of the budget, and the true
  // cost of the best point found is close to the minimum.
  const SearchSpace space({{"a", 0, 1}, {"b", 0, 1}, {"c", 0, 1}});
  std::mt19937_64 noise_rng(11);
  std::normal_distribution<double> normal(0.0, 0.03);
  std::vector<std::vector<double>> told;
  std::vector<double> costs;
  auto f = [&](const std::vector<double>& u) {
    const double y = bowl(u) * (1.0 + normal(noise_rng));
    told.push_back(u);
    costs.push_back(y);
    return Outcome::success(y);
  };
  auto opt = make();
  run(opt, space, 40, 5, f);
  EXPECT_GT(opt.local_asks(), 0u);
  EXPECT_LT(opt.local_asks(), 35u);
  const auto best = std::min_element(costs.begin(), costs.end()) - costs.begin();
  EXPECT_LT(bowl(told[static_cast<std::size_t>(best)]), 2.0 * 1.05);
}

TEST(GpHybrid, RejectsBadInputs) {
  Parameters radius;
  radius.set("local.initial_radius", 1e-9);
  EXPECT_THROW(make(radius), ParameterError);
  Parameters start;
  start.set("local.start", 1.5);
  EXPECT_THROW(make(start), InputError);
  auto opt = make();
  EXPECT_THROW((void)opt.ask(), RuntimeFailure);
  const SearchSpace space({{"a", 0, 1}, {"b", 0, 1}});
  EXPECT_THROW(opt.begin(space, 0, 1), InputError);
  opt.begin(space, 10, 1);
  EXPECT_THROW(opt.tell(std::vector<double>{0.5}, Outcome::success(1.0)), InputError);
}

}  // namespace
}  // namespace simtune::gp_ei
