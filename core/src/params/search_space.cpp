#include <algorithm>
#include <cmath>

#include "simtune/error.hpp"
#include "simtune/optimizer.hpp"

namespace simtune {

SearchSpace::SearchSpace(std::vector<Dimension> dims) : dims_(std::move(dims)) {
  std::vector<Diagnostic> problems;
  if (dims_.empty()) problems.push_back({{}, "search", "the search space has no dimensions"});
  for (const auto& d : dims_) {
    if (!std::isfinite(d.lower) || !std::isfinite(d.upper) || !(d.lower < d.upper))
      problems.push_back({{},
                          "search." + d.name,
                          "empty or invalid range [" + std::to_string(d.lower) + ", " +
                              std::to_string(d.upper) + "]; lower must be below upper"});
    else if (d.log && d.lower <= 0)
      problems.push_back(
          {{},
           "search." + d.name,
           "log scale needs a positive lower bound (found " + std::to_string(d.lower) + ")"});
  }
  if (!problems.empty()) throw InputError(std::move(problems));
}

std::vector<double> SearchSpace::to_physical(std::span<const double> unit) const {
  std::vector<double> out(dims_.size());
  for (std::size_t i = 0; i < dims_.size(); ++i) {
    const auto& d = dims_[i];
    const double u = std::clamp(unit[i], 0.0, 1.0);
    out[i] = d.log ? std::exp(std::log(d.lower) + u * (std::log(d.upper) - std::log(d.lower)))
                   : d.lower + u * (d.upper - d.lower);
    out[i] = std::clamp(out[i], d.lower, d.upper);
  }
  return out;
}

std::vector<double> SearchSpace::to_unit(std::span<const double> physical) const {
  std::vector<double> out(dims_.size());
  for (std::size_t i = 0; i < dims_.size(); ++i) {
    const auto& d = dims_[i];
    const double x = std::clamp(physical[i], d.lower, d.upper);
    out[i] = d.log ? (std::log(x) - std::log(d.lower)) / (std::log(d.upper) - std::log(d.lower))
                   : (x - d.lower) / (d.upper - d.lower);
  }
  return out;
}

const char* to_string(FailureReason reason) {
  switch (reason) {
    case FailureReason::kNone:
      return "none";
    case FailureReason::kDiverged:
      return "diverged";
    case FailureReason::kNonFinite:
      return "non_finite";
    case FailureReason::kSaturation:
      return "saturation";
    case FailureReason::kCollision:
      return "collision";
    case FailureReason::kIntegrator:
      return "integrator";
    case FailureReason::kTimeout:
      return "timeout";
    case FailureReason::kControllerError:
      return "controller_error";
    case FailureReason::kPlantError:
      return "plant_error";
    case FailureReason::kObjectiveError:
      return "objective_error";
    case FailureReason::kInvalidParameters:
      return "invalid_parameters";
    case FailureReason::kCalibration:
      return "calibration";
  }
  return "unknown";
}

std::optional<FailureReason> failure_reason_from_string(const std::string& text) {
  for (int i = 0; i <= static_cast<int>(FailureReason::kCalibration); ++i) {
    auto r = static_cast<FailureReason>(i);
    if (text == to_string(r)) return r;
  }
  return std::nullopt;
}

}  // namespace simtune
