#include "gp_ei_optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "acquisition.hpp"
#include "optimizer_checks.hpp"
#include "simtune/error.hpp"
#include "sobol_sequence.hpp"

namespace simtune::gp_ei {
namespace {

constexpr const char* kName = "gp_ei";
// Labels of the feasibility classifier and its (fixed) observation noise.
constexpr double kFeasibleLabel = 1.0;
constexpr double kFailedLabel = -1.0;
// The labels are exact: the label noise is fixed at 1e-3 (equal bounds), just enough to keep the
// covariance well conditioned, so that P(feasible) falls steeply next to a failure.
const HyperparameterBounds kClassifierBounds{0.025, 30.0, 0.1, 10.0, 1e-3, 1e-3};
constexpr std::size_t kAnchors = 3;
constexpr double kLogOffsetFraction = 0.1;

std::size_t automatic_design_size(std::size_t dims) { return std::max<std::size_t>(dims + 1, 4); }

Eigen::MatrixXd to_matrix(const std::vector<std::vector<double>>& points, std::size_t dims) {
  Eigen::MatrixXd X(static_cast<Eigen::Index>(dims), static_cast<Eigen::Index>(points.size()));
  for (std::size_t c = 0; c < points.size(); ++c)
    for (std::size_t i = 0; i < dims; ++i)
      X(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)) = points[c][i];
  return X;
}

}  // namespace

Schema GpEiOptimizer::schema() {
  Schema s;
  s.choice("kernel", "matern52_ard", {"se", "se_ard", "matern52", "matern52_ard"},
           "GP covariance: squared exponential or Matern 5/2, one length-scale or one per "
           "dimension (ARD)");
  s.integer("initial_design", -1,
            "space-filling points evaluated after the initial guesses and before the GP takes "
            "over; -1 = max(d + 1, 4), capped by the budget")
      .with_bounds(-1, 100000);
  s.choice("design", "sobol", {"sobol", "lhs"},
           "initial design: shifted Sobol' sequence (d <= 21) or Latin hypercube");
  s.choice("output_transform", "none", {"none", "log"},
           "warp the costs before standardising: none, or log(cost - best + offset) with the "
           "offset a tenth of (median - best)");
  s.real("xi", 0.001, "EI exploration margin, in standard deviations of the observed costs")
      .with_bounds(0.0, 10.0);
  s.integer("restarts", 3, "starts of the hyper-parameter fit besides the previous optimum")
      .with_bounds(1, 100);
  s.integer("candidates", 1000, "random and local candidates scored before the local search")
      .with_bounds(10, 10000000);
  s.integer("local_starts", 5, "best candidates polished by L-BFGS on the acquisition")
      .with_bounds(1, 1000);
  s.real("noise.min", 1e-6, "lower bound of the noise variance (standardised cost units)")
      .with_bounds(1e-12, 10.0);
  s.real("noise.max", 1.0, "upper bound of the noise variance (standardised cost units)")
      .with_bounds(1e-12, 10.0);
  s.real("lengthscale.min", 0.025, "lower bound of the length-scales (unit-cube units)")
      .with_bounds(1e-4, 1e3);
  s.real("lengthscale.max", 30.0, "upper bound of the length-scales (unit-cube units)")
      .with_bounds(1e-4, 1e4);
  s.choice("batch.strategy", "kriging_believer",
           {"kriging_believer", "constant_liar", "local_penalisation"},
           "how ask_batch(q) (and asks with pending points) spread the batch");
  s.real("lengthscale.prior_median", 0.15,
         "median of the log-normal length-scale prior, times sqrt(d) (unit-cube units)")
      .with_bounds(1e-3, 100.0);
  return s;
}

GpEiOptimizer::GpEiOptimizer(const Parameters& params) {
  const std::string& kernel = params.string("kernel");
  family_ =
      kernel.starts_with("matern52") ? KernelFamily::kMatern52 : KernelFamily::kSquaredExponential;
  ard_ = kernel.ends_with("_ard");
  initial_design_ = params.integer("initial_design");
  design_kind_ =
      params.string("design") == "lhs" ? DesignKind::kLatinHypercube : DesignKind::kSobol;
  xi_ = params.real("xi");
  log_transform_ = params.string("output_transform") == "log";
  fit_options_.restarts = static_cast<std::size_t>(params.integer("restarts"));
  maximiser_options_.candidates = static_cast<std::size_t>(params.integer("candidates"));
  maximiser_options_.local_starts = static_cast<std::size_t>(params.integer("local_starts"));
  bounds_.noise_min = params.real("noise.min");
  bounds_.noise_max = params.real("noise.max");
  bounds_.lengthscale_min = params.real("lengthscale.min");
  bounds_.lengthscale_max = params.real("lengthscale.max");
  if (!(bounds_.noise_min < bounds_.noise_max))
    throw ParameterError("noise.min", "noise.min (" + std::to_string(bounds_.noise_min) +
                                          ") must be below noise.max (" +
                                          std::to_string(bounds_.noise_max) + ")");
  if (!(bounds_.lengthscale_min < bounds_.lengthscale_max))
    throw ParameterError("lengthscale.min", "lengthscale.min (" +
                                                std::to_string(bounds_.lengthscale_min) +
                                                ") must be below lengthscale.max (" +
                                                std::to_string(bounds_.lengthscale_max) + ")");
  const std::string& strategy = params.string("batch.strategy");
  strategy_ = strategy == "constant_liar"        ? BatchStrategy::kConstantLiar
              : strategy == "local_penalisation" ? BatchStrategy::kLocalPenalisation
                                                 : BatchStrategy::kKrigingBeliever;
  lengthscale_prior_median_ = params.real("lengthscale.prior_median");
}

GpEiOptimizer::~GpEiOptimizer() = default;

void GpEiOptimizer::begin(const SearchSpace& space, std::size_t budget, std::uint64_t seed) {
  optimizer_support::check_begin(kName, space, budget);
  const std::size_t guesses = space.initial_guesses.size();
  if (guesses > budget)
    throw InputError({{{},
                       "optimizer(gp_ei).evaluations",
                       "the budget (" + std::to_string(budget) + ") is smaller than the " +
                           std::to_string(guesses) + " initial guesses"}});
  std::size_t design_points = 0;
  if (initial_design_ < 0) {
    design_points = std::min(automatic_design_size(space.size()), budget - guesses);
  } else {
    design_points = static_cast<std::size_t>(initial_design_);
    if (guesses + design_points > budget)
      throw ParameterError("initial_design",
                           "the budget of " + std::to_string(budget) + " evaluations is below " +
                               std::to_string(guesses) + " initial guesses + initial_design " +
                               std::to_string(design_points) +
                               "; raise the evaluations or lower initial_design");
  }
  DesignKind kind = design_kind_;
  if (kind == DesignKind::kSobol && space.size() > optimizer_support::SobolSequence::kMaxDimensions)
    kind = DesignKind::kLatinHypercube;  // documented fallback beyond the direction numbers

  space_ = space;
  dims_ = space.size();
  rng_.seed(seed);
  design_ = space.initial_guesses;
  for (auto& p : space_filling_design(kind, design_points, dims_, seed)) design_.push_back(p);
  next_design_ = 0;
  // Points needed before any success: continue the design's Sobol' stream (or random points).
  fallback_.reset();
  if (space.size() <= optimizer_support::SobolSequence::kMaxDimensions) {
    fallback_ = std::make_unique<optimizer_support::SobolSequence>(dims_, seed);
    for (std::size_t k = 0; k < design_points; ++k) fallback_->next();
  }
  x_ok_.clear();
  y_ok_.clear();
  x_failed_.clear();
  pending_.clear();
  hyper_.reset();
  fitted_on_ = 0;
  classifier_hyper_.reset();
  classifier_fitted_on_ = 0;
  regression_size_ = 0;
}

std::vector<double> GpEiOptimizer::ask() { return ask_batch(1).front(); }

std::size_t GpEiOptimizer::independent_asks() const {
  // After the design, whether the next point is a fallback point or a GP proposal, and which,
  // depends on every outcome told.
  return next_design_ < design_.size() ? design_.size() - next_design_ : 1;
}

std::vector<std::vector<double>> GpEiOptimizer::ask_batch(std::size_t q) {
  if (dims_ == 0) throw RuntimeFailure("gp_ei: ask() before begin()");
  std::vector<std::vector<double>> batch;
  for (std::size_t j = 0; j < q; ++j) {
    std::vector<double> x;
    if (next_design_ < design_.size())
      x = design_[next_design_++];
    else if (y_ok_.empty())
      x = fallback_point();
    else
      x = propose(pending_);
    pending_.push_back(x);
    batch.push_back(std::move(x));
  }
  return batch;
}

std::vector<double> GpEiOptimizer::fallback_point() {
  if (fallback_) return fallback_->next();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> x(dims_);
  for (double& xi : x) xi = unit(rng_);
  return x;
}

HyperparameterPriors GpEiOptimizer::priors() const {
  HyperparameterPriors p = HyperparameterPriors::for_dimension(dims_);
  p.lengthscale.mu =
      std::log(lengthscale_prior_median_) + 0.5 * std::log(static_cast<double>(dims_));
  return p;
}

std::vector<double> GpEiOptimizer::transformed_costs() const {
  if (!log_transform_) return y_ok_;
  // log(y - min + offset): monotone, so the minimiser is unchanged, and the few very bad trials
  // that dominate a raw standardisation are compressed. The offset is a fraction of the spread
  // between the best and the median cost, so the best point is not an isolated spike.
  std::vector<double> sorted = y_ok_;
  std::sort(sorted.begin(), sorted.end());
  const double lowest = sorted.front();
  const double median = sorted[sorted.size() / 2];
  double offset = kLogOffsetFraction * (median - lowest);
  if (!(offset > 1e-12 * std::max(1.0, std::abs(lowest)))) offset = std::max(1.0, std::abs(lowest));
  std::vector<double> out(y_ok_.size());
  for (std::size_t k = 0; k < y_ok_.size(); ++k) out[k] = std::log(y_ok_[k] - lowest + offset);
  return out;
}

GpEiOptimizer::StandardisedData GpEiOptimizer::standardised_successes() const {
  const std::vector<double> costs = transformed_costs();
  const auto n = static_cast<double>(costs.size());
  const double mean = std::accumulate(costs.begin(), costs.end(), 0.0) / n;
  double var = 0;
  for (double y : costs) var += (y - mean) * (y - mean);
  const double sd = costs.size() > 1 ? std::sqrt(var / (n - 1)) : 0.0;
  const double scale = sd > 1e-12 * std::max(1.0, std::abs(mean)) ? sd : 1.0;
  StandardisedData data{to_matrix(x_ok_, dims_), Eigen::VectorXd(costs.size())};
  for (std::size_t k = 0; k < costs.size(); ++k)
    data.y(static_cast<Eigen::Index>(k)) = (costs[k] - mean) / scale;
  return data;
}

std::vector<double> GpEiOptimizer::propose(const std::vector<std::vector<double>>& pending) {
  const StandardisedData data = standardised_successes();
  if (!hyper_ || fitted_on_ != y_ok_.size()) {
    hyper_ = fit_hyperparameters(family_, ard_, data.X, data.y, priors(), bounds_, hyper_,
                                 fit_options_, rng_);
    fitted_on_ = y_ok_.size();
  }
  GaussianProcess model(family_, *hyper_, dims_);
  model.fit(data.X, data.y);
  regression_size_ = model.size();

  // Incumbent: the lowest posterior mean at an observed point (robust to observation noise).
  double incumbent = INFINITY;
  for (std::size_t k = 0; k < x_ok_.size(); ++k) {
    double m = 0, v = 0;
    model.predict(x_ok_[k].data(), m, v);
    incumbent = std::min(incumbent, m);
  }
  const double best_observed = data.y.minCoeff();

  // Batch handling: fantasies for KB / CL, penalties for LP.
  std::optional<GaussianProcess> fantasy;
  std::vector<LocalPenalty> penalties;
  double lipschitz = 0;
  if (!pending.empty()) {
    if (strategy_ == BatchStrategy::kLocalPenalisation) {
      std::vector<std::vector<double>> probe = x_ok_;
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      for (int k = 0; k < 200; ++k) {
        std::vector<double> x(dims_);
        for (double& xi : x) xi = unit(rng_);
        probe.push_back(std::move(x));
      }
      lipschitz = estimate_lipschitz(model, probe);
      for (const auto& p : pending) {
        double m = 0, v = 0;
        model.predict(p.data(), m, v);
        penalties.push_back({p, m, std::sqrt(std::max(v, 1e-12))});
      }
    } else {
      std::vector<std::vector<double>> xs = x_ok_;
      Eigen::VectorXd ys = data.y;
      GaussianProcess current = model;
      for (const auto& p : pending) {
        double value = best_observed;  // constant liar: the best observation (CL-min)
        if (strategy_ == BatchStrategy::kKrigingBeliever) {
          double v = 0;
          current.predict(p.data(), value, v);
        }
        xs.push_back(p);
        ys.conservativeResize(ys.size() + 1);
        ys(ys.size() - 1) = value;
        // Fit before assigning: an unfitted Eigen::LLT has an indeterminate info() flag, and
        // copying it is undefined behaviour (UBSan flags it).
        GaussianProcess next(family_, *hyper_, dims_);
        next.fit(to_matrix(xs, dims_), ys);
        current = std::move(next);
      }
      fantasy = std::move(current);
    }
  }

  // Feasibility classifier, once anything failed.
  std::optional<GaussianProcess> feasibility;
  double feasibility_mean = 0;
  if (!x_failed_.empty()) {
    std::vector<std::vector<double>> xs = x_ok_;
    xs.insert(xs.end(), x_failed_.begin(), x_failed_.end());
    Eigen::VectorXd labels(static_cast<Eigen::Index>(xs.size()));
    for (std::size_t k = 0; k < xs.size(); ++k)
      labels(static_cast<Eigen::Index>(k)) = k < x_ok_.size() ? kFeasibleLabel : kFailedLabel;
    feasibility_mean = labels.mean();
    labels.array() -= feasibility_mean;
    const Eigen::MatrixXd X = to_matrix(xs, dims_);
    if (!classifier_hyper_ || classifier_fitted_on_ != xs.size()) {
      // Isotropic SE on the labels, hyper-parameters by the same MAP fit as the objective: the
      // length-scale learns how far failures extend (e.g. a whole half-space of unstable gains).
      classifier_hyper_ =
          fit_hyperparameters(KernelFamily::kSquaredExponential, false, X, labels, priors(),
                              kClassifierBounds, classifier_hyper_, fit_options_, rng_);
      classifier_fitted_on_ = xs.size();
    }
    feasibility.emplace(KernelFamily::kSquaredExponential, *classifier_hyper_, dims_);
    feasibility->fit(X, labels);
  }

  const Acquisition acquisition(fantasy ? *fantasy : model, incumbent, xi_,
                                feasibility ? &*feasibility : nullptr, feasibility_mean,
                                std::move(penalties), lipschitz, best_observed);
  // Anchors: the best observations, where improvement is most likely nearby.
  std::vector<std::size_t> order(y_ok_.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return y_ok_[a] < y_ok_[b]; });
  std::vector<std::vector<double>> anchors;
  for (std::size_t k = 0; k < std::min(kAnchors, order.size()); ++k)
    anchors.push_back(x_ok_[order[k]]);
  return maximise_acquisition(acquisition, anchors, pending, maximiser_options_, rng_).x;
}

void GpEiOptimizer::tell(std::span<const double> unit_x, const Outcome& outcome) {
  optimizer_support::check_told_point(kName, space_, unit_x);
  const std::vector<double> x(unit_x.begin(), unit_x.end());
  const auto it = std::find(pending_.begin(), pending_.end(), x);
  if (it != pending_.end()) pending_.erase(it);
  if (outcome.ok && std::isfinite(outcome.cost)) {
    x_ok_.push_back(x);
    y_ok_.push_back(outcome.cost);
  } else {
    x_failed_.push_back(x);
  }
}

}  // namespace simtune::gp_ei
