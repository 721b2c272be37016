#pragma once
// Gaussian-process regression with a zero prior mean (targets are standardised by the caller),
// a stationary kernel with one or per-dimension length-scales, a signal variance and Gaussian
// observation noise. Posterior formulas: Rasmussen & Williams (2006), Algorithm 2.1.
#include <Eigen/Dense>
#include <cstddef>
#include <vector>

#include "kernel.hpp"

namespace simtune::gp_ei {

struct GpHyperparameters {
  std::vector<double> lengthscales;  // one (isotropic) or one per input dimension (ARD)
  double signal_variance = 1.0;
  double noise_variance = 1e-4;
};

class GaussianProcess {
 public:
  GaussianProcess(KernelFamily family, GpHyperparameters hyper, std::size_t dims);

  // X: dims x n, one column per training input; y: n targets. Throws std::runtime_error if the
  // covariance stays indefinite after adding jitter up to 1e-6 of the signal variance.
  void fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y);

  [[nodiscard]] std::size_t size() const { return static_cast<std::size_t>(X_.cols()); }
  [[nodiscard]] std::size_t dims() const { return dims_; }
  [[nodiscard]] const Eigen::MatrixXd& inputs() const { return X_; }
  [[nodiscard]] const GpHyperparameters& hyperparameters() const { return hyper_; }
  [[nodiscard]] KernelFamily family() const { return family_; }

  // Posterior of the latent function (no observation noise) at x (dims values).
  void predict(const double* x, double& mean, double& variance) const;
  // The posterior at many points at once (X: dims x m, one column per point): one triangular
  // solve for all of them, which is what makes scoring a thousand candidates cheap.
  void predict_many(const Eigen::MatrixXd& X, Eigen::VectorXd& mean,
                    Eigen::VectorXd& variance) const;
  // The same, plus d mean/dx and d variance/dx (dims values each).
  void predict_with_gradient(const double* x, double& mean, double& variance, double* d_mean,
                             double* d_variance) const;
  // Kernel between two inputs (with the signal variance).
  [[nodiscard]] double covariance(const double* a, const double* b) const;

 private:
  [[nodiscard]] double scaled_r2(const double* a, const double* b) const;
  void fill_kstar(const double* x) const;

  KernelFamily family_;
  GpHyperparameters hyper_;
  std::size_t dims_;
  std::vector<double> inv_l2_;  // 1 / l_i^2 per dimension (broadcast when isotropic)
  Eigen::MatrixXd X_;
  Eigen::LLT<Eigen::MatrixXd> chol_;
  Eigen::VectorXd alpha_;
  // Scratch for predictions (one GP is used by one thread at a time).
  mutable Eigen::VectorXd kstar_, dk_star_, v_, w_;
};

}  // namespace simtune::gp_ei
