#pragma once
// Optimizer: ask/tell over a SearchSpace. It never sees plants: a controller-tuning stage and a
// synthetic benchmark function are both Problems (a space and an evaluate function).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "simtune/export.hpp"

namespace simtune {

struct Dimension {
  std::string name;
  double lower = 0;
  double upper = 1;
  bool log = false;  // map log(lower)..log(upper) to 0..1; requires lower > 0
};

// A box mapped to the unit cube [0,1]^d.
class SIMTUNE_API SearchSpace {
 public:
  SearchSpace() = default;
  explicit SearchSpace(std::vector<Dimension> dims);  // throws InputError on empty/invalid ranges
  [[nodiscard]] std::size_t size() const { return dims_.size(); }
  [[nodiscard]] const std::vector<Dimension>& dimensions() const { return dims_; }
  [[nodiscard]] std::vector<double> to_physical(std::span<const double> unit) const;
  [[nodiscard]] std::vector<double> to_unit(std::span<const double> physical) const;
  // Points (in unit coordinates) the optimiser must evaluate first, e.g. the ZN-derived point.
  std::vector<std::vector<double>> initial_guesses;

 private:
  std::vector<Dimension> dims_;
};

// Why a trial failed. The list is fixed so that reports and tests can rely on it.
enum class FailureReason : std::uint8_t {
  kNone = 0,
  kDiverged,           // joint far outside limits or growing without bound
  kNonFinite,          // NaN/inf in state, effort or cost
  kSaturation,         // effort saturated longer than allowed
  kCollision,          // contact seen by the collision monitor
  kIntegrator,         // integrator failure
  kTimeout,            // trial exceeded its wall-time budget
  kControllerError,    // a controller threw or misbehaved
  kPlantError,         // a plant threw or misbehaved
  kObjectiveError,     // the objective threw or returned a non-finite cost
  kInvalidParameters,  // the proposed parameters were rejected by the plugin
  kCalibration,        // calibration (e.g. Ziegler-Nichols) failed
};
SIMTUNE_API const char* to_string(FailureReason reason);
SIMTUNE_API std::optional<FailureReason> failure_reason_from_string(const std::string& text);

struct Outcome {
  bool ok = false;
  double cost = 0;
  FailureReason reason = FailureReason::kNone;
  std::string message;
  static Outcome success(double cost) { return {true, cost, FailureReason::kNone, {}}; }
  static Outcome failure(FailureReason why, std::string msg) {
    return {false, 0.0, why, std::move(msg)};
  }
};

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  // Starts a run of `budget` evaluations. Same space, budget, seed and tells give the same asks.
  virtual void begin(const SearchSpace& space, std::size_t budget, std::uint64_t seed) = 0;
  // Next point to evaluate, in unit coordinates.
  [[nodiscard]] virtual std::vector<double> ask() = 0;
  // Several points at once (batch BO); the default asks sequentially, which only suits
  // optimisers whose asks do not depend on pending tells.
  [[nodiscard]] virtual std::vector<std::vector<double>> ask_batch(std::size_t q) {
    std::vector<std::vector<double>> out;
    for (std::size_t i = 0; i < q; ++i) out.push_back(ask());
    return out;
  }
  virtual void tell(std::span<const double> unit_x, const Outcome& outcome) = 0;
  // How many of the next asks are already fixed: asking that many one after another, and only
  // then telling their outcomes in the order asked, must give the same points (and the same asks
  // after them) as alternating ask and tell. A space-filling design or a random search knows
  // its points before any cost; a sequential method knows one. Callers with several workers ask
  // that many together and evaluate them at once, which changes no number. Never below 1.
  [[nodiscard]] virtual std::size_t independent_asks() const { return 1; }
};

// A black-box problem: a space and an evaluate function on physical coordinates.
class Problem {
 public:
  virtual ~Problem() = default;
  [[nodiscard]] virtual const SearchSpace& space() const = 0;
  [[nodiscard]] virtual Outcome evaluate(std::span<const double> physical_x) = 0;
  [[nodiscard]] virtual std::optional<double> known_minimum() const { return std::nullopt; }
};

}  // namespace simtune
