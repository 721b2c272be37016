#include "hyperparameter_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <numbers>

namespace simtune::gp_ei {

HyperparameterPriors HyperparameterPriors::for_dimension(std::size_t dims) {
  HyperparameterPriors p;
  p.lengthscale = {std::numbers::sqrt2 + 0.5 * std::log(static_cast<double>(dims)), std::sqrt(3.0)};
  return p;
}

MarginalLikelihood::MarginalLikelihood(KernelFamily family, bool ard, const Eigen::MatrixXd& X,
                                       const Eigen::VectorXd& y)
    : family_(family),
      lengthscale_count_(ard ? static_cast<std::size_t>(X.rows()) : 1),
      n_(X.cols()),
      y_(y) {
  sq_diffs_.assign(lengthscale_count_, Eigen::MatrixXd::Zero(n_, n_));
  for (Eigen::Index a = 0; a < n_; ++a)
    for (Eigen::Index b = 0; b < a; ++b)
      for (Eigen::Index i = 0; i < X.rows(); ++i) {
        const double d = X(i, a) - X(i, b);
        auto& m = sq_diffs_[ard ? static_cast<std::size_t>(i) : 0];
        m(a, b) += d * d;
        m(b, a) = m(a, b);
      }
  K_.resize(n_, n_);
  r2_.resize(n_, n_);
  dk_.resize(n_, n_);
  W_.resize(n_, n_);
}

double MarginalLikelihood::evaluate(const double* theta, double* grad) {
  const std::size_t m = lengthscale_count_;
  const double sf2 = std::exp(theta[m]);
  const double sn2 = std::exp(theta[m + 1]);
  r2_.setZero();
  for (std::size_t i = 0; i < m; ++i) r2_ += sq_diffs_[i] * std::exp(-2.0 * theta[i]);
  for (Eigen::Index a = 0; a < n_; ++a)
    for (Eigen::Index b = 0; b <= a; ++b) {
      double k = 0, dk = 0;
      kernel_value_and_d_r2(family_, r2_(a, b), k, dk);
      K_(a, b) = K_(b, a) = sf2 * k;
      dk_(a, b) = dk_(b, a) = sf2 * dk;
    }
  Eigen::MatrixXd Ky = K_;
  Ky.diagonal().array() += sn2 + 1e-10 * sf2;
  Eigen::LLT<Eigen::MatrixXd> chol(Ky);
  if (chol.info() != Eigen::Success) {
    if (grad) std::fill(grad, grad + parameter_count(), 0.0);
    return -std::numeric_limits<double>::infinity();
  }
  const Eigen::VectorXd alpha = chol.solve(y_);
  double log_det = 0.0;
  for (Eigen::Index a = 0; a < n_; ++a) log_det += std::log(chol.matrixLLT()(a, a));
  const double value = -0.5 * y_.dot(alpha) - log_det -
                       0.5 * static_cast<double>(n_) * std::log(2.0 * std::numbers::pi);
  if (grad) {
    // d/dtheta = 0.5 tr((alpha alpha^T - Ky^-1) dKy/dtheta)  (Rasmussen & Williams eq. 5.9).
    // K^-1 = L^-T L^-1 from the triangular inverse: a third of the work of solving K X = I.
    Eigen::MatrixXd l_inv = Eigen::MatrixXd::Identity(n_, n_);
    chol.matrixL().solveInPlace(l_inv);
    W_.noalias() = alpha * alpha.transpose();
    W_.noalias() -= l_inv.transpose() * l_inv;
    for (std::size_t i = 0; i < m; ++i) {
      // dK/dlog l_i = k'(r2) * (-2 sq_diff_i / l_i^2).
      const double inv_l2 = std::exp(-2.0 * theta[i]);
      grad[i] = -inv_l2 * (W_.array() * dk_.array() * sq_diffs_[i].array()).sum();
    }
    grad[m] = 0.5 * (W_.array() * K_.array()).sum();
    grad[m + 1] = 0.5 * sn2 * W_.trace();
  }
  return value;
}

GpHyperparameters to_hyperparameters(const std::vector<double>& theta, bool ard, std::size_t dims) {
  GpHyperparameters h;
  const std::size_t m = ard ? dims : 1;
  for (std::size_t i = 0; i < m; ++i) h.lengthscales.push_back(std::exp(theta[i]));
  h.signal_variance = std::exp(theta[m]);
  h.noise_variance = std::exp(theta[m + 1]);
  return h;
}

std::vector<double> to_theta(const GpHyperparameters& hyper) {
  std::vector<double> theta;
  for (double l : hyper.lengthscales) theta.push_back(std::log(l));
  theta.push_back(std::log(hyper.signal_variance));
  theta.push_back(std::log(hyper.noise_variance));
  return theta;
}

namespace {

struct MapObjective {
  MarginalLikelihood* likelihood;
  std::vector<LogNormalPrior> priors;  // one per theta entry
};

double map_objective(unsigned n, const double* theta, double* grad, void* data) {
  auto* obj = static_cast<MapObjective*>(data);
  double value = obj->likelihood->evaluate(theta, grad);
  if (!std::isfinite(value)) return -1e300;
  for (unsigned j = 0; j < n; ++j) {
    const auto& p = obj->priors[j];
    const double z = (theta[j] - p.mu) / p.sigma;
    value -= 0.5 * z * z;
    if (grad) grad[j] -= z / p.sigma;
  }
  return value;
}

}  // namespace

GpHyperparameters fit_hyperparameters(KernelFamily family, bool ard, const Eigen::MatrixXd& X,
                                      const Eigen::VectorXd& y, const HyperparameterPriors& priors,
                                      const HyperparameterBounds& bounds,
                                      const std::optional<GpHyperparameters>& warm_start,
                                      const FitOptions& options, std::mt19937_64& rng) {
  const auto dims = static_cast<std::size_t>(X.rows());
  MarginalLikelihood likelihood(family, ard, X, y);
  const std::size_t m = likelihood.parameter_count() - 2;
  MapObjective objective{&likelihood, {}};
  std::vector<double> lower, upper;
  for (std::size_t i = 0; i < m; ++i) {
    objective.priors.push_back(priors.lengthscale);
    lower.push_back(std::log(bounds.lengthscale_min));
    upper.push_back(std::log(bounds.lengthscale_max));
  }
  objective.priors.push_back(priors.signal);
  lower.push_back(std::log(bounds.signal_min));
  upper.push_back(std::log(bounds.signal_max));
  objective.priors.push_back(priors.noise);
  lower.push_back(std::log(bounds.noise_min));
  upper.push_back(std::log(bounds.noise_max));
  const std::size_t p = lower.size();

  auto clamp_theta = [&](std::vector<double>& theta) {
    for (std::size_t j = 0; j < p; ++j) theta[j] = std::clamp(theta[j], lower[j], upper[j]);
  };

  std::vector<std::vector<double>> starts;
  if (warm_start && warm_start->lengthscales.size() == m) starts.push_back(to_theta(*warm_start));
  {
    // A neutral start: length-scale 0.3 sqrt(d) (a quarter-box correlation), unit signal, the
    // noise prior's median.
    std::vector<double> theta(m, std::log(0.3 * std::sqrt(static_cast<double>(dims))));
    theta.push_back(0.0);
    theta.push_back(priors.noise.mu);
    starts.push_back(theta);
  }
  std::normal_distribution<double> normal(0.0, 1.0);
  for (std::size_t r = 0; r + 1 < options.restarts; ++r) {
    std::vector<double> theta(p);
    for (std::size_t j = 0; j < p; ++j)
      theta[j] = objective.priors[j].mu + objective.priors[j].sigma * normal(rng);
    starts.push_back(theta);
  }

  std::vector<double> best_theta;
  double best_value = -std::numeric_limits<double>::infinity();
  for (auto& theta : starts) {
    clamp_theta(theta);
    nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(p));
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_max_objective(&map_objective, &objective);
    opt.set_maxeval(options.max_evaluations);
    opt.set_ftol_rel(1e-9);
    opt.set_xtol_rel(1e-6);
    double value = -std::numeric_limits<double>::infinity();
    try {
      opt.optimize(theta, value);
    } catch (const std::exception&) {
      // Roundoff-limited line searches still leave theta at the best point found.
      value = map_objective(static_cast<unsigned>(p), theta.data(), nullptr, &objective);
    }
    if (std::isfinite(value) && value > best_value) {
      best_value = value;
      best_theta = theta;
    }
  }
  if (best_theta.empty()) best_theta = starts.front();
  return to_hyperparameters(best_theta, ard, dims);
}

}  // namespace simtune::gp_ei
