#pragma once
// sobol: the initial guesses, then the points of a (digitally shifted) Sobol' sequence.
#include <cstdint>
#include <limits>
#include <memory>

#include "simtune/optimizer.hpp"
#include "simtune/parameters.hpp"
#include "sobol_sequence.hpp"

namespace simtune::baseline_optimizers {

class SobolSearch : public Optimizer {
 public:
  static Schema schema();
  explicit SobolSearch(const Parameters& params);

  void begin(const SearchSpace& space, std::size_t budget, std::uint64_t seed) override;
  [[nodiscard]] std::vector<double> ask() override;
  // Every point is fixed by the seed alone.
  [[nodiscard]] std::size_t independent_asks() const override {
    return std::numeric_limits<std::size_t>::max();
  }
  void tell(std::span<const double> unit_x, const Outcome& outcome) override;

 private:
  bool scramble_;
  SearchSpace space_;
  std::size_t next_guess_ = 0;
  std::unique_ptr<optimizer_support::SobolSequence> sequence_;
};

}  // namespace simtune::baseline_optimizers
