#pragma once
// The `synthetic` Problem: one of the classic test functions, selected by the `function`
// parameter, on its box, with its known minimum (for simple-regret benchmarks).
#include <optional>
#include <span>

#include "simtune/optimizer.hpp"
#include "simtune/parameters.hpp"
#include "synthetic_functions.hpp"

namespace simtune::problems_synthetic {

class SyntheticProblem : public Problem {
 public:
  static Schema schema();
  explicit SyntheticProblem(const Parameters& params);

  [[nodiscard]] const SearchSpace& space() const override { return space_; }
  [[nodiscard]] Outcome evaluate(std::span<const double> physical_x) override;
  [[nodiscard]] std::optional<double> known_minimum() const override { return info_->minimum; }
  [[nodiscard]] const FunctionInfo& info() const { return *info_; }

 private:
  const FunctionInfo* info_;
  SearchSpace space_;
};

}  // namespace simtune::problems_synthetic
