#include "acquisition.hpp"

#include <algorithm>
#include <cmath>

#include "log_ei.hpp"

namespace simtune::gp_ei {
namespace {
constexpr double kMinVariance = 1e-12;  // below this, treat the posterior as exact
constexpr double kFeasibilityScale = 0.2;
}  // namespace

Acquisition::Acquisition(const GaussianProcess& model, double incumbent, double xi,
                         const GaussianProcess* feasibility, double feasibility_mean,
                         std::vector<LocalPenalty> penalties, double lipschitz,
                         double best_observed)
    : model_(model),
      incumbent_(incumbent),
      xi_(xi),
      feasibility_(feasibility),
      feasibility_mean_(feasibility_mean),
      penalties_(std::move(penalties)),
      lipschitz_(lipschitz),
      best_observed_(best_observed),
      d_mean_(model.dims()),
      d_var_(model.dims()) {}

double Acquisition::combine(const double* x, double mean, double var, double feasibility_m) const {
  const double sigma = std::sqrt(std::max(var, kMinVariance));
  double value = std::log(sigma) + log_h((incumbent_ - mean - xi_) / sigma);
  if (feasibility_)
    value += log_normal_cdf((feasibility_m + feasibility_mean_) / kFeasibilityScale);
  for (const auto& p : penalties_) {
    double dist2 = 0;
    for (std::size_t i = 0; i < model_.dims(); ++i)
      dist2 += (x[i] - p.centre[i]) * (x[i] - p.centre[i]);
    value += log_normal_cdf((lipschitz_ * std::sqrt(dist2) - p.mean + best_observed_) / p.sigma);
  }
  return value;
}

void Acquisition::evaluate_many(const Eigen::MatrixXd& X, std::vector<double>& out) const {
  Eigen::VectorXd mean, var, feasibility_m, feasibility_var;
  model_.predict_many(X, mean, var);
  if (feasibility_) feasibility_->predict_many(X, feasibility_m, feasibility_var);
  out.resize(static_cast<std::size_t>(X.cols()));
  for (Eigen::Index c = 0; c < X.cols(); ++c)
    out[static_cast<std::size_t>(c)] =
        combine(&X(0, c), mean(c), var(c), feasibility_ ? feasibility_m(c) : 0.0);
}

double Acquisition::evaluate(const double* x, double* grad) const {
  const std::size_t d = model_.dims();
  double mean = 0, var = 0;
  if (!grad) {
    model_.predict(x, mean, var);
    double m = 0, s2 = 0;
    if (feasibility_) feasibility_->predict(x, m, s2);
    return combine(x, mean, var, m);
  }
  model_.predict_with_gradient(x, mean, var, d_mean_.data(), d_var_.data());
  const bool exact = var < kMinVariance;
  const double sigma = std::sqrt(std::max(var, kMinVariance));
  const double u = (incumbent_ - mean - xi_) / sigma;
  double value = std::log(sigma) + log_h(u);
  const double dlh = d_log_h(u);
  for (std::size_t i = 0; i < d; ++i) {
    const double d_sigma = exact ? 0.0 : d_var_[i] / (2.0 * sigma);
    const double du = (-d_mean_[i] - u * d_sigma) / sigma;
    grad[i] = d_sigma / sigma + dlh * du;
  }

  if (feasibility_) {
    // Probit of the classifier's posterior mean with a fixed sharpness (see the header).
    double m = 0, s2 = 0;
    feasibility_->predict_with_gradient(x, m, s2, d_mean_.data(), d_var_.data());
    const double z = (m + feasibility_mean_) / kFeasibilityScale;
    value += log_normal_cdf(z);
    const double ratio = inverse_mills(z);
    for (std::size_t i = 0; i < d; ++i) grad[i] += ratio * d_mean_[i] / kFeasibilityScale;
  }

  for (const auto& p : penalties_) {
    double dist2 = 0;
    for (std::size_t i = 0; i < d; ++i) dist2 += (x[i] - p.centre[i]) * (x[i] - p.centre[i]);
    const double dist = std::sqrt(dist2);
    const double z = (lipschitz_ * dist - p.mean + best_observed_) / p.sigma;
    value += log_normal_cdf(z);
    if (dist > 0) {
      const double coef = inverse_mills(z) * lipschitz_ / (p.sigma * dist);
      for (std::size_t i = 0; i < d; ++i) grad[i] += coef * (x[i] - p.centre[i]);
    }
  }
  return value;
}

double estimate_lipschitz(const GaussianProcess& model,
                          const std::vector<std::vector<double>>& points) {
  std::vector<double> dm(model.dims()), dv(model.dims());
  double best = 0;
  for (const auto& x : points) {
    double m = 0, v = 0;
    model.predict_with_gradient(x.data(), m, v, dm.data(), dv.data());
    double norm2 = 0;
    for (double g : dm) norm2 += g * g;
    best = std::max(best, std::sqrt(norm2));
  }
  return std::max(best, 1e-7);
}

}  // namespace simtune::gp_ei
