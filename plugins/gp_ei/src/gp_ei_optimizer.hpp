#pragma once
// gp_ei: Bayesian optimisation with a Gaussian process and (log) expected improvement.
//
// begin() lays out the initial design: the space's initial guesses, then `initial_design` points of
// a space-filling design. After that every ask refits the GP hyper-parameters (MAP, several
// restarts) on the successful trials, standardised, and returns the maximiser of
// log EI + log P(feasible) found by multi-start L-BFGS. Failed trials are kept out of the GP and
// teach a feasibility classifier instead (acquisition.hpp). ask_batch(q) proposes q points with
// kriging believer, constant liar or local penalisation; points asked and not yet told are
// treated as pending batch members by later asks too. With q = 1 and a tell after every ask it is
// the sequential algorithm. Deterministic for a seed. Algorithm and parameters: docs/optimizers.md.
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "acquisition_maximiser.hpp"
#include "gaussian_process.hpp"
#include "hyperparameter_fit.hpp"
#include "simtune/optimizer.hpp"
#include "simtune/parameters.hpp"
#include "space_filling_design.hpp"

namespace simtune::optimizer_support {
class SobolSequence;
}

namespace simtune::gp_ei {

enum class BatchStrategy { kKrigingBeliever, kConstantLiar, kLocalPenalisation };

class GpEiOptimizer : public Optimizer {
 public:
  static Schema schema();
  explicit GpEiOptimizer(const Parameters& params);
  ~GpEiOptimizer() override;

  void begin(const SearchSpace& space, std::size_t budget, std::uint64_t seed) override;
  [[nodiscard]] std::vector<double> ask() override;
  [[nodiscard]] std::vector<std::vector<double>> ask_batch(std::size_t q) override;
  // The initial guesses and the space-filling design left to ask: no cost decides them.
  [[nodiscard]] std::size_t independent_asks() const override;
  void tell(std::span<const double> unit_x, const Outcome& outcome) override;

  // Introspection (tests, reports).
  [[nodiscard]] std::size_t design_size() const { return design_.size(); }
  [[nodiscard]] std::size_t successes() const { return y_ok_.size(); }
  [[nodiscard]] std::size_t failures() const { return x_failed_.size(); }
  // Number of training points of the objective GP at the last proposal (0 before the first).
  [[nodiscard]] std::size_t regression_size() const { return regression_size_; }
  [[nodiscard]] const std::optional<GpHyperparameters>& hyperparameters() const { return hyper_; }

 private:
  struct StandardisedData {
    Eigen::MatrixXd X;
    Eigen::VectorXd y;
  };
  [[nodiscard]] HyperparameterPriors priors() const;
  [[nodiscard]] std::vector<double> transformed_costs() const;
  [[nodiscard]] StandardisedData standardised_successes() const;
  std::vector<double> propose(const std::vector<std::vector<double>>& pending);
  std::vector<double> fallback_point();

  // Configuration.
  KernelFamily family_;
  bool ard_;
  std::int64_t initial_design_;  // -1: automatic
  DesignKind design_kind_;
  double xi_;
  bool log_transform_;
  FitOptions fit_options_;
  MaximiserOptions maximiser_options_;
  HyperparameterBounds bounds_;
  BatchStrategy strategy_;
  double lengthscale_prior_median_;

  // Run state.
  SearchSpace space_;
  std::size_t dims_ = 0;
  std::vector<std::vector<double>> design_;
  std::size_t next_design_ = 0;
  std::unique_ptr<optimizer_support::SobolSequence> fallback_;
  std::mt19937_64 rng_;
  std::vector<std::vector<double>> x_ok_;
  std::vector<double> y_ok_;
  std::vector<std::vector<double>> x_failed_;
  std::vector<std::vector<double>> pending_;
  std::optional<GpHyperparameters> hyper_;
  std::size_t fitted_on_ = 0;  // successes the hyper-parameters were fitted to
  std::optional<GpHyperparameters> classifier_hyper_;
  std::size_t classifier_fitted_on_ = 0;
  std::size_t regression_size_ = 0;
};

}  // namespace simtune::gp_ei
