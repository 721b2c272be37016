#include "random_search.hpp"

#include "optimizer_checks.hpp"

namespace simtune::baseline_optimizers {

Schema RandomSearch::schema() { return {}; }

RandomSearch::RandomSearch(const Parameters& /*params*/) {}

void RandomSearch::begin(const SearchSpace& space, std::size_t budget, std::uint64_t seed) {
  optimizer_support::check_begin("random_search", space, budget);
  space_ = space;
  next_guess_ = 0;
  rng_.seed(seed);
}

std::vector<double> RandomSearch::ask() {
  if (next_guess_ < space_.initial_guesses.size()) return space_.initial_guesses[next_guess_++];
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> x(space_.size());
  for (double& xi : x) xi = unit(rng_);
  return x;
}

void RandomSearch::tell(std::span<const double> unit_x, const Outcome& /*outcome*/) {
  optimizer_support::check_told_point("random_search", space_, unit_x);
}

}  // namespace simtune::baseline_optimizers
