#include "synthetic_problem.hpp"

#include <cmath>
#include <string>

#include "simtune/error.hpp"

namespace simtune::problems_synthetic {

Schema SyntheticProblem::schema() {
  Schema s;
  s.choice("function", "branin", function_names(),
           "test function (the digit is the dimension; _log: log-scaled gain box); boxes, "
           "minima and sources in docs/optimizers.md");
  return s;
}

SyntheticProblem::SyntheticProblem(const Parameters& params) {
  const std::string& name = params.string("function");
  try {
    info_ = &function_info(name);
  } catch (const std::out_of_range&) {
    throw ParameterError("function", "unknown function '" + name + "'");
  }
  space_ = SearchSpace(info_->box);
}

Outcome SyntheticProblem::evaluate(std::span<const double> physical_x) {
  if (physical_x.size() != space_.size())
    return Outcome::failure(FailureReason::kInvalidParameters,
                            "expected " + std::to_string(space_.size()) + " coordinates, got " +
                                std::to_string(physical_x.size()));
  const double value = problems_synthetic::evaluate(info_->function, physical_x);
  if (!std::isfinite(value))
    return Outcome::failure(FailureReason::kNonFinite,
                            info_->name + " returned a non-finite value");
  return Outcome::success(value);
}

}  // namespace simtune::problems_synthetic
