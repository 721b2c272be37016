// random_search, sobol and nlopt on the ask/tell interface: determinism, guesses first,
// convergence of the local methods on a quadratic, failures, and bad inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "nlopt_search.hpp"
#include "random_search.hpp"
#include "simtune/error.hpp"
#include "sobol_search.hpp"

namespace simtune::baseline_optimizers {
namespace {

template <class T>
std::unique_ptr<T> make(Parameters given = {}) {
  return std::make_unique<T>(complete(T::schema(), std::move(given)));
}

SearchSpace cube(std::size_t d) {
  std::vector<Dimension> dims;
  for (std::size_t i = 0; i < d; ++i) {
    // Appended rather than "x" + to_string(i): GCC 12 warns falsely on that (-Wrestrict, GCC bug
    // 105329).
    std::string name = "x";
    name += std::to_string(i);
    dims.push_back({name, -1.0, 1.0});
  }
  return SearchSpace(dims);
}

// Minimum 0 at unit point (0.3, 0.6, 0.8, ...), not at the centre.
double quadratic(std::span<const double> u) {
  double sum = 0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double c = 0.3 + 0.25 * static_cast<double>(i % 3);
    sum += (1.0 + static_cast<double>(i)) * (u[i] - c) * (u[i] - c);
  }
  return sum;
}

std::vector<std::vector<double>> run(Optimizer& opt, const SearchSpace& space, std::size_t n,
                                     std::uint64_t seed, double* best = nullptr) {
  opt.begin(space, n, seed);
  std::vector<std::vector<double>> asks;
  double b = INFINITY;
  for (std::size_t k = 0; k < n; ++k) {
    auto x = opt.ask();
    const double f = quadratic(x);
    b = std::min(b, f);
    opt.tell(x, Outcome::success(f));
    asks.push_back(std::move(x));
  }
  if (best) *best = b;
  return asks;
}

TEST(RandomSearch, GuessesFirstThenDeterministicUniformPoints) {
  auto space = cube(3);
  space.initial_guesses = {{0.1, 0.2, 0.3}};
  auto opt = make<RandomSearch>();
  const auto a = run(*opt, space, 20, 5);
  EXPECT_EQ(a.front(), space.initial_guesses.front());
  EXPECT_EQ(run(*opt, space, 20, 5), a);  // bit-identical for a seed
  EXPECT_NE(run(*opt, space, 20, 6), a);
  for (const auto& x : a)
    for (double v : x) {
      EXPECT_GE(v, 0.0);
      EXPECT_LE(v, 1.0);
    }
}

TEST(SobolSearch, PlainSequenceWithoutScrambling) {
  Parameters p;
  p.set("scramble", false);
  auto opt = make<SobolSearch>(p);
  const auto asks = run(*opt, cube(2), 4, 99);
  EXPECT_EQ(asks[1], (std::vector<double>{0.5, 0.5}));
  EXPECT_EQ(asks[2], (std::vector<double>{0.75, 0.25}));
  auto scrambled = make<SobolSearch>();
  EXPECT_EQ(run(*scrambled, cube(2), 8, 1), run(*scrambled, cube(2), 8, 1));
  EXPECT_NE(run(*scrambled, cube(2), 8, 1), run(*scrambled, cube(2), 8, 2));
}

class NloptMethods : public ::testing::TestWithParam<std::string> {};

TEST_P(NloptMethods, ConvergesOnAQuadraticAndIsDeterministic) {
  Parameters p;
  p.set("method", GetParam());
  auto opt = make<NloptSearch>(p);
  const auto space = cube(3);
  double best = 0;
  const auto asks = run(*opt, space, 150, 11, &best);
  EXPECT_LT(best, 1e-4) << GetParam();
  EXPECT_EQ(run(*opt, space, 150, 11), asks);  // same seed and tells: bit-identical asks
}

INSTANTIATE_TEST_SUITE_P(Methods, NloptMethods,
                         ::testing::Values("bobyqa", "neldermead", "cobyla", "sbplx"));

TEST(NloptSearch, StartsFromTheBestGuessAndRestartsAfterConvergence) {
  auto space = cube(2);
  space.initial_guesses = {{0.9, 0.9}, {0.35, 0.5}};
  Parameters p;
  p.set("xtol", 1e-3);
  auto opt = make<NloptSearch>(p);
  const auto asks = run(*opt, space, 120, 3);
  EXPECT_EQ(asks[0], space.initial_guesses[0]);
  EXPECT_EQ(asks[1], space.initial_guesses[1]);
  EXPECT_EQ(asks[2], space.initial_guesses[1]);  // BOBYQA's first point is its start point
  EXPECT_GE(opt->restarts(), 1u);                // 120 evaluations outlast one local run
}

TEST(NloptSearch, FailuresArePenalisedAndBatchesAreFilled) {
  auto opt = make<NloptSearch>();
  const auto space = cube(2);
  opt->begin(space, 40, 8);
  for (int k = 0; k < 20; ++k) {
    const auto batch = opt->ask_batch(2);
    ASSERT_EQ(batch.size(), 2u);
    EXPECT_NE(batch[0], batch[1]);
    for (const auto& x : batch) {
      // The half u0 > 0.7 "diverges".
      if (x[0] > 0.7)
        opt->tell(x, Outcome::failure(FailureReason::kDiverged, "test"));
      else
        opt->tell(x, Outcome::success(quadratic(x)));
    }
  }
}

TEST(BaselineOptimizers, RejectBadInputs) {
  auto space = cube(2);
  auto random = make<RandomSearch>();
  auto sobol = make<SobolSearch>();
  auto nlopt = make<NloptSearch>();
  for (Optimizer* opt : std::initializer_list<Optimizer*>{random.get(), sobol.get(), nlopt.get()}) {
    EXPECT_THROW(opt->begin(space, 0, 1), InputError);
    auto wrong_size = space;
    wrong_size.initial_guesses = {{0.5}};
    EXPECT_THROW(opt->begin(wrong_size, 5, 1), InputError);
    auto outside = space;
    outside.initial_guesses = {{0.5, 1.5}};
    EXPECT_THROW(opt->begin(outside, 5, 1), InputError);
    opt->begin(space, 5, 1);
    EXPECT_THROW(opt->tell(std::vector<double>{0.5}, Outcome::success(1.0)), InputError);
  }
  Parameters bad;
  bad.set("method", std::string("simplex"));
  EXPECT_THROW(make<NloptSearch>(bad), InputError);  // rejected by the schema
}

}  // namespace
}  // namespace simtune::baseline_optimizers
