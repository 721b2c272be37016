#include "acquisition_maximiser.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <numeric>

namespace simtune::gp_ei {
namespace {

double max_norm_distance(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

bool excluded(const std::vector<double>& x, const std::vector<std::vector<double>>& exclude) {
  return std::any_of(exclude.begin(), exclude.end(),
                     [&](const auto& e) { return max_norm_distance(x, e) < 1e-6; });
}

struct LocalObjective {
  const Acquisition* acquisition;
  std::vector<double> best_x;
  double best_value = -std::numeric_limits<double>::infinity();
};

double local_objective(unsigned /*n*/, const double* x, double* grad, void* data) {
  auto* obj = static_cast<LocalObjective*>(data);
  const double value = obj->acquisition->evaluate(x, grad);
  if (value > obj->best_value) {
    obj->best_value = value;
    obj->best_x.assign(x, x + obj->acquisition->dims());
  }
  return value;
}

}  // namespace

MaximiserResult maximise_acquisition(const Acquisition& acquisition,
                                     const std::vector<std::vector<double>>& anchors,
                                     const std::vector<std::vector<double>>& exclude,
                                     const MaximiserOptions& options, std::mt19937_64& rng) {
  const std::size_t d = acquisition.dims();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const std::size_t n_local =
      anchors.empty() ? 0
                      : static_cast<std::size_t>(options.local_fraction *
                                                 static_cast<double>(options.candidates));
  std::vector<std::vector<double>> candidates;
  candidates.reserve(options.candidates);
  for (std::size_t c = 0; c < options.candidates; ++c) {
    std::vector<double> x(d);
    if (c < n_local) {
      // Around an anchor, at one of three scales: fine polishing to a wide look-around.
      const auto& a = anchors[c % anchors.size()];
      constexpr double kScales[3] = {0.01, 0.05, 0.15};
      const double scale = kScales[(c / anchors.size()) % 3];
      for (std::size_t i = 0; i < d; ++i) x[i] = std::clamp(a[i] + scale * normal(rng), 0.0, 1.0);
    } else {
      for (double& xi : x) xi = unit(rng);
    }
    candidates.push_back(std::move(x));
  }
  std::vector<double> scores;
  {
    Eigen::MatrixXd X(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(candidates.size()));
    for (std::size_t c = 0; c < candidates.size(); ++c)
      for (std::size_t i = 0; i < d; ++i)
        X(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)) = candidates[c][i];
    acquisition.evaluate_many(X, scores);
  }
  std::vector<std::size_t> order(candidates.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return scores[a] > scores[b]; });

  // Polish the best candidates that are distinct from each other and from the exclusions.
  std::vector<std::size_t> starts;
  for (std::size_t idx : order) {
    if (starts.size() >= options.local_starts) break;
    if (excluded(candidates[idx], exclude)) continue;
    const bool distinct = std::none_of(starts.begin(), starts.end(), [&](std::size_t s) {
      return max_norm_distance(candidates[s], candidates[idx]) < 1e-3;
    });
    if (distinct) starts.push_back(idx);
  }

  MaximiserResult best{{}, -std::numeric_limits<double>::infinity()};
  for (std::size_t idx : starts) {
    LocalObjective obj{&acquisition, candidates[idx], scores[idx]};
    std::vector<double> x = candidates[idx];
    try {
      nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(d));
      opt.set_lower_bounds(0.0);
      opt.set_upper_bounds(1.0);
      opt.set_max_objective(&local_objective, &obj);
      opt.set_maxeval(options.local_evaluations);
      opt.set_xtol_rel(1e-7);
      opt.set_ftol_rel(1e-10);
      double value = 0;
      opt.optimize(x, value);
    } catch (const std::exception&) {
      // Keep the best point the search visited.
    }
    for (double& xi : obj.best_x) xi = std::clamp(xi, 0.0, 1.0);
    if (obj.best_value > best.value && !excluded(obj.best_x, exclude)) {
      best = {obj.best_x, obj.best_value};
    }
  }
  if (best.x.empty()) {
    for (std::size_t idx : order)
      if (!excluded(candidates[idx], exclude)) return {candidates[idx], scores[idx]};
    return {candidates[order.front()], scores[order.front()]};
  }
  return best;
}

}  // namespace simtune::gp_ei
