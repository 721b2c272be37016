#pragma once
// Input checks shared by every simtune optimiser at begin(): the budget and the initial guesses.
#include <cstddef>
#include <span>

#include "simtune/optimizer.hpp"

namespace simtune::optimizer_support {

// Throws InputError when budget is 0, when an initial guess has the wrong number of coordinates,
// or when a coordinate is not a finite number in [0, 1]. `who` names the optimiser in messages.
void check_begin(const char* who, const SearchSpace& space, std::size_t budget);

// Throws InputError when a told point has the wrong size or non-finite coordinates.
void check_told_point(const char* who, const SearchSpace& space, std::span<const double> unit_x);

}  // namespace simtune::optimizer_support
