#include "gaussian_process.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace simtune::gp_ei {

GaussianProcess::GaussianProcess(KernelFamily family, GpHyperparameters hyper, std::size_t dims)
    : family_(family), hyper_(std::move(hyper)), dims_(dims), inv_l2_(dims) {
  if (hyper_.lengthscales.size() != 1 && hyper_.lengthscales.size() != dims)
    throw std::invalid_argument("GaussianProcess: need 1 or " + std::to_string(dims) +
                                " length-scales");
  for (std::size_t i = 0; i < dims; ++i) {
    const double l =
        hyper_.lengthscales.size() == 1 ? hyper_.lengthscales[0] : hyper_.lengthscales[i];
    inv_l2_[i] = 1.0 / (l * l);
  }
}

double GaussianProcess::scaled_r2(const double* a, const double* b) const {
  double r2 = 0.0;
  for (std::size_t i = 0; i < dims_; ++i) {
    const double d = a[i] - b[i];
    r2 += d * d * inv_l2_[i];
  }
  return r2;
}

double GaussianProcess::covariance(const double* a, const double* b) const {
  return hyper_.signal_variance * kernel_value(family_, scaled_r2(a, b));
}

void GaussianProcess::fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y) {
  X_ = X;
  const auto n = X.cols();
  Eigen::MatrixXd K(n, n);
  for (Eigen::Index a = 0; a < n; ++a) {
    K(a, a) = hyper_.signal_variance + hyper_.noise_variance;
    for (Eigen::Index b = 0; b < a; ++b) K(a, b) = K(b, a) = covariance(&X(0, a), &X(0, b));
  }
  double jitter = 0.0;
  for (int attempt = 0;; ++attempt) {
    chol_.compute(K);
    if (chol_.info() == Eigen::Success) break;
    if (attempt == 6)
      throw std::runtime_error("GaussianProcess: covariance is not positive definite");
    const double next = jitter == 0.0 ? 1e-12 * hyper_.signal_variance : jitter * 10.0;
    K.diagonal().array() += next - jitter;
    jitter = next;
  }
  alpha_ = chol_.solve(y);
  kstar_.resize(n);
  dk_star_.resize(n);
  v_.resize(n);
  w_.resize(n);
}

void GaussianProcess::fill_kstar(const double* x) const {
  for (Eigen::Index a = 0; a < X_.cols(); ++a) kstar_(a) = covariance(x, &X_(0, a));
}

void GaussianProcess::predict(const double* x, double& mean, double& variance) const {
  fill_kstar(x);
  mean = kstar_.dot(alpha_);
  v_ = chol_.matrixL().solve(kstar_);
  variance = std::max(hyper_.signal_variance - v_.squaredNorm(), 0.0);
}

void GaussianProcess::predict_many(const Eigen::MatrixXd& X, Eigen::VectorXd& mean,
                                   Eigen::VectorXd& variance) const {
  const Eigen::Index n = X_.cols(), m = X.cols();
  Eigen::MatrixXd kstar(n, m);
  for (Eigen::Index c = 0; c < m; ++c)
    for (Eigen::Index a = 0; a < n; ++a) kstar(a, c) = covariance(&X(0, c), &X_(0, a));
  mean.noalias() = kstar.transpose() * alpha_;
  chol_.matrixL().solveInPlace(kstar);
  variance = (hyper_.signal_variance - kstar.colwise().squaredNorm().array()).max(0.0).matrix();
}

void GaussianProcess::predict_with_gradient(const double* x, double& mean, double& variance,
                                            double* d_mean, double* d_variance) const {
  for (Eigen::Index a = 0; a < X_.cols(); ++a) {
    double k = 0, dk = 0;
    kernel_value_and_d_r2(family_, scaled_r2(x, &X_(0, a)), k, dk);
    kstar_(a) = hyper_.signal_variance * k;
    dk_star_(a) = dk;
  }
  mean = kstar_.dot(alpha_);
  v_ = chol_.matrixL().solve(kstar_);
  variance = std::max(hyper_.signal_variance - v_.squaredNorm(), 0.0);
  w_ = chol_.matrixU().solve(v_);  // K^-1 k*
  std::fill(d_mean, d_mean + dims_, 0.0);
  std::fill(d_variance, d_variance + dims_, 0.0);
  for (Eigen::Index a = 0; a < X_.cols(); ++a) {
    const double* xa = &X_(0, a);
    // dk(x, x_a)/dx_i = sf2 k'(r2) 2 (x_i - x_a,i) / l_i^2.
    const double dk = hyper_.signal_variance * dk_star_(a);
    const double coef_mean = dk * alpha_(a);
    const double coef_var = -2.0 * dk * w_(a);
    for (std::size_t i = 0; i < dims_; ++i) {
      const double g = 2.0 * (x[i] - xa[i]) * inv_l2_[i];
      d_mean[i] += coef_mean * g;
      d_variance[i] += coef_var * g;
    }
  }
}

}  // namespace simtune::gp_ei
