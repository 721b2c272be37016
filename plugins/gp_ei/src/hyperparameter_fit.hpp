#pragma once
// Maximum a posteriori GP hyper-parameters: maximise log p(y | theta) + log p(theta) over
// theta = (log l_1..log l_m, log signal variance, log noise variance) inside bounds, with NLopt's
// L-BFGS from several starts (the previous optimum, a default and draws from the priors).
//
// Priors are normal in log space (i.e. log-normal on the positive values):
//   length-scales   LogNormal(sqrt(2) + ln(d)/2, sqrt(3))   (BoTorch >= 0.12, Hvarfner et al. 2024;
//                                                           docs/sources.md [BOTORCH], [HVARFNER])
//   noise variance  LogNormal(-4, 1)                         (BoTorch's default likelihood)
//   signal variance LogNormal(0, 1)                          (targets are standardised)
#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "gaussian_process.hpp"

namespace simtune::gp_ei {

struct LogNormalPrior {
  double mu = 0.0;     // mean of log(value)
  double sigma = 1.0;  // standard deviation of log(value)
};

struct HyperparameterBounds {
  double lengthscale_min = 0.025, lengthscale_max = 30.0;
  double signal_min = 0.05, signal_max = 20.0;
  double noise_min = 1e-6, noise_max = 1.0;
};

struct HyperparameterPriors {
  LogNormalPrior lengthscale;
  LogNormalPrior signal{0.0, 1.0};
  LogNormalPrior noise{-4.0, 1.0};
  static HyperparameterPriors for_dimension(std::size_t dims);
};

struct FitOptions {
  std::size_t restarts = 3;   // starts besides the warm start
  int max_evaluations = 100;  // per start
};

// The log marginal likelihood and its gradient for fixed data (pairwise differences cached).
class MarginalLikelihood {
 public:
  MarginalLikelihood(KernelFamily family, bool ard, const Eigen::MatrixXd& X,
                     const Eigen::VectorXd& y);
  [[nodiscard]] std::size_t parameter_count() const { return lengthscale_count_ + 2; }
  // log p(y | theta); fills grad (parameter_count values) when not null. Returns -inf when the
  // covariance is not positive definite.
  double evaluate(const double* theta, double* grad);

 private:
  KernelFamily family_;
  std::size_t lengthscale_count_;
  Eigen::Index n_;
  std::vector<Eigen::MatrixXd> sq_diffs_;  // per length-scale: (x_a,i - x_b,i)^2 summed per group
  Eigen::VectorXd y_;
  Eigen::MatrixXd K_, r2_, dk_, W_;
};

GpHyperparameters to_hyperparameters(const std::vector<double>& theta, bool ard, std::size_t dims);
std::vector<double> to_theta(const GpHyperparameters& hyper);

// MAP fit. `warm_start` (if given) is tried first. Deterministic for the rng state.
GpHyperparameters fit_hyperparameters(KernelFamily family, bool ard, const Eigen::MatrixXd& X,
                                      const Eigen::VectorXd& y, const HyperparameterPriors& priors,
                                      const HyperparameterBounds& bounds,
                                      const std::optional<GpHyperparameters>& warm_start,
                                      const FitOptions& options, std::mt19937_64& rng);

}  // namespace simtune::gp_ei
