#pragma once
// Space-filling initial designs in the unit cube: a digitally shifted Sobol' sequence (up to 21
// dimensions) or a Latin hypercube with random points inside the strata (any dimension).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace simtune::gp_ei {

enum class DesignKind { kSobol, kLatinHypercube };

std::vector<std::vector<double>> space_filling_design(DesignKind kind, std::size_t points,
                                                      std::size_t dims, std::uint64_t seed);

}  // namespace simtune::gp_ei
