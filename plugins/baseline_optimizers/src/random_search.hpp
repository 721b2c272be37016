#pragma once
// random_search: the initial guesses, then independent uniform points in the unit cube.
#include <cstdint>
#include <limits>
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
  // Every point is fixed by the seed alone.
  [[nodiscard]] std::size_t independent_asks() const override {
    return std::numeric_limits<std::size_t>::max();
  }
  void tell(std::span<const double> unit_x, const Outcome& outcome) override;

 private:
  SearchSpace space_;
  std::size_t next_guess_ = 0;
  std::mt19937_64 rng_;
};

}  // namespace simtune::baseline_optimizers
