#pragma once
// random_search: the initial guesses, then independent uniform points in the unit cube.
#include <cstdint>
#include <random>

#include "simtune/optimizer.hpp"
#include "simtune/parameters.hpp"

namespace simtune::baseline_optimizers {

class RandomSearch : public Optimizer {
 public:
  static Schema schema();
  explicit RandomSearch(const Parameters& params);

  void begin(const SearchSpace& space, std::size_t budget, std::uint64_t seed) override;
  [[nodiscard]] std::vector<double> ask() override;
  void tell(std::span<const double> unit_x, const Outcome& outcome) override;

 private:
  SearchSpace space_;
  std::size_t next_guess_ = 0;
  std::mt19937_64 rng_;
};

}  // namespace simtune::baseline_optimizers
