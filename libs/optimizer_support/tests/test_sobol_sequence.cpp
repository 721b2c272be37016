// Sobol' sequence: the published first points, and the stratification that defines a (t,m,s)-net.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <vector>

#include "sobol_sequence.hpp"

namespace simtune::optimizer_support {
namespace {

TEST(SobolSequence, FirstPointsOfTheTwoDimensionalSequence) {
  // Unscrambled Sobol' points 0..7 in two dimensions (Bratley & Fox 1988; the same as SciPy's
  // scipy.stats.qmc.Sobol(d=2, scramble=False)).
  const double expected[8][2] = {{0, 0},         {0.5, 0.5},     {0.75, 0.25},   {0.25, 0.75},
                                 {0.375, 0.375}, {0.875, 0.875}, {0.625, 0.125}, {0.125, 0.625}};
  SobolSequence sobol(2);
  for (const auto& e : expected) {
    const auto x = sobol.next();
    EXPECT_DOUBLE_EQ(x[0], e[0]);
    EXPECT_DOUBLE_EQ(x[1], e[1]);
  }
}

// Every 1-D projection of the first 2^m points has exactly one point in each interval of
// width 2^-m (each coordinate is a (0,1)-sequence in base 2).
void expect_one_dimensional_stratification(SobolSequence sobol, int m) {
  const std::size_t n = std::size_t{1} << m;
  std::vector<std::set<long>> cells(sobol.dimensions());
  for (std::size_t i = 0; i < n; ++i) {
    const auto x = sobol.next();
    for (std::size_t j = 0; j < x.size(); ++j) {
      ASSERT_GE(x[j], 0.0);
      ASSERT_LT(x[j], 1.0);
      cells[j].insert(static_cast<long>(std::floor(x[j] * static_cast<double>(n))));
    }
  }
  for (std::size_t j = 0; j < cells.size(); ++j) EXPECT_EQ(cells[j].size(), n) << "dim " << j;
}

TEST(SobolSequence, EveryCoordinateIsStratified) {
  for (int m = 1; m <= 10; ++m) {
    expect_one_dimensional_stratification(SobolSequence(SobolSequence::kMaxDimensions), m);
    expect_one_dimensional_stratification(SobolSequence(SobolSequence::kMaxDimensions, 42), m);
  }
}

TEST(SobolSequence, FirstTwoDimensionsFormAZeroMTwoNet) {
  // Every elementary box of volume 2^-m (2^a by 2^(m-a) cells) holds exactly one point.
  for (std::uint64_t seed : {0ull, 7ull}) {
    for (int m = 2; m <= 8; ++m) {
      SobolSequence sobol = seed == 0 ? SobolSequence(2) : SobolSequence(2, seed);
      const std::size_t n = std::size_t{1} << m;
      std::vector<std::vector<double>> points;
      for (std::size_t i = 0; i < n; ++i) points.push_back(sobol.next());
      for (int a = 0; a <= m; ++a) {
        const double nx = std::ldexp(1.0, a), ny = std::ldexp(1.0, m - a);
        std::set<std::pair<long, long>> boxes;
        for (const auto& p : points)
          boxes.insert(
              {static_cast<long>(std::floor(p[0] * nx)), static_cast<long>(std::floor(p[1] * ny))});
        EXPECT_EQ(boxes.size(), n) << "m=" << m << " a=" << a << " seed=" << seed;
      }
    }
  }
}

TEST(SobolSequence, ShiftDependsOnTheSeedOnly) {
  SobolSequence a(5, 3), b(5, 3), c(5, 4);
  for (int i = 0; i < 16; ++i) {
    const auto xa = a.next(), xb = b.next(), xc = c.next();
    EXPECT_EQ(xa, xb);
    EXPECT_NE(xa, xc);
  }
}

TEST(SobolSequence, RejectsUnsupportedDimensions) {
  EXPECT_THROW(SobolSequence(0), std::invalid_argument);
  EXPECT_THROW(SobolSequence(SobolSequence::kMaxDimensions + 1), std::invalid_argument);
}

}  // namespace
}  // namespace simtune::optimizer_support
