#include "space_filling_design.hpp"

#include <algorithm>
#include <numeric>
#include <random>

#include "sobol_sequence.hpp"

namespace simtune::gp_ei {

std::vector<std::vector<double>> space_filling_design(DesignKind kind, std::size_t points,
                                                      std::size_t dims, std::uint64_t seed) {
  std::vector<std::vector<double>> design;
  if (points == 0) return design;
  if (kind == DesignKind::kSobol) {
    optimizer_support::SobolSequence sobol(dims, seed);
    for (std::size_t k = 0; k < points; ++k) design.push_back(sobol.next());
    return design;
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  design.assign(points, std::vector<double>(dims));
  std::vector<std::size_t> strata(points);
  for (std::size_t i = 0; i < dims; ++i) {
    std::iota(strata.begin(), strata.end(), 0);
    std::shuffle(strata.begin(), strata.end(), rng);
    for (std::size_t k = 0; k < points; ++k)
      design[k][i] = (static_cast<double>(strata[k]) + unit(rng)) / static_cast<double>(points);
  }
  return design;
}

}  // namespace simtune::gp_ei
