#include "local_quadratic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <numeric>

namespace simtune::gp_ei {
namespace {

// Ridge on the Hessian coefficients of an underdetermined fit (see the header): small enough not
// to bias the fit, large enough to make it unique.
constexpr double kHessianRidge = 1e-10;
constexpr std::size_t kRandomStarts = 4;
// Points farther from the centre than this many radii (Euclidean, per sqrt(d)) are not fitted.
constexpr double kFitReach = 3.0;

struct Quadratic {
  double c = 0;
  Eigen::VectorXd g;
  Eigen::MatrixXd H;
  [[nodiscard]] double value(const double* s) const {
    const auto d = g.size();
    const Eigen::Map<const Eigen::VectorXd> v(s, d);
    return c + g.dot(v) + 0.5 * v.dot(H * v);
  }
};

struct BoxedQuadratic {
  const Quadratic* q;
};

double model_objective(unsigned n, const double* s, double* grad, void* data) {
  const Quadratic& q = *static_cast<BoxedQuadratic*>(data)->q;
  if (grad) {
    const Eigen::Map<const Eigen::VectorXd> v(s, n);
    Eigen::Map<Eigen::VectorXd>(grad, n) = q.g + q.H * v;
  }
  return q.value(s);
}

}  // namespace

std::optional<QuadraticStep> quadratic_step(const std::vector<std::vector<double>>& points,
                                            const std::vector<double>& costs,
                                            const std::vector<double>& centre, double radius,
                                            std::mt19937_64& rng) {
  const std::size_t d = centre.size();
  const std::size_t n = points.size();
  if (n < d + 2) return std::nullopt;
  const std::size_t full = (d + 1) * (d + 2) / 2;
  // The nearest points: a full quadratic's worth plus d spare for smoothing, or all there are.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  auto dist2 = [&](std::size_t k) {
    double r = 0;
    for (std::size_t i = 0; i < d; ++i)
      r += (points[k][i] - centre[i]) * (points[k][i] - centre[i]);
    return r;
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return dist2(a) < dist2(b); });
  // Points far outside the trust region would bend a local model towards the global shape.
  std::size_t near = 0;
  while (near < n &&
         std::sqrt(dist2(order[near])) <= kFitReach * radius * std::sqrt(static_cast<double>(d)))
    ++near;
  const std::size_t m = std::min(near, full + d);
  if (m < d + 2) return std::nullopt;
  order.resize(m);

  // Costs relative to the best of the fit set, scaled by their spread, for conditioning.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t k : order) {
    lo = std::min(lo, costs[k]);
    hi = std::max(hi, costs[k]);
  }
  const double scale = hi > lo ? hi - lo : 1.0;

  const auto rows = static_cast<Eigen::Index>(m + full - d - 1);
  const auto cols = static_cast<Eigen::Index>(full);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows, cols);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(rows);
  for (std::size_t r = 0; r < m; ++r) {
    const auto& x = points[order[r]];
    std::vector<double> s(d);
    for (std::size_t i = 0; i < d; ++i) s[i] = (x[i] - centre[i]) / radius;
    const auto row = static_cast<Eigen::Index>(r);
    Eigen::Index col = 0;
    A(row, col++) = 1.0;
    for (std::size_t i = 0; i < d; ++i) A(row, col++) = s[i];
    for (std::size_t i = 0; i < d; ++i)
      for (std::size_t j = i; j < d; ++j) A(row, col++) = i == j ? 0.5 * s[i] * s[i] : s[i] * s[j];
    b(row) = (costs[order[r]] - lo) / scale;
  }
  const double ridge = m >= full ? 0.0 : kHessianRidge;
  for (Eigen::Index k = 0; k < cols - static_cast<Eigen::Index>(d) - 1; ++k)
    A(static_cast<Eigen::Index>(m) + k, static_cast<Eigen::Index>(d) + 1 + k) = ridge;
  const Eigen::VectorXd theta = A.colPivHouseholderQr().solve(b);
  if (!theta.allFinite()) return std::nullopt;

  Quadratic q;
  q.c = theta(0);
  q.g = theta.segment(1, static_cast<Eigen::Index>(d));
  q.H.resize(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(d));
  {
    Eigen::Index col = static_cast<Eigen::Index>(d) + 1;
    for (std::size_t i = 0; i < d; ++i)
      for (std::size_t j = i; j < d; ++j) {
        const auto a = static_cast<Eigen::Index>(i), c = static_cast<Eigen::Index>(j);
        q.H(a, c) = q.H(c, a) = theta(col++);
      }
  }

  // Box of the trust region in scaled coordinates, clipped to the unit cube.
  std::vector<double> lower(d), upper(d);
  for (std::size_t i = 0; i < d; ++i) {
    lower[i] = std::max(-1.0, -centre[i] / radius);
    upper[i] = std::min(1.0, (1.0 - centre[i]) / radius);
  }
  BoxedQuadratic data{&q};
  std::vector<std::vector<double>> starts;
  starts.emplace_back(d, 0.0);
  {
    // The steepest-descent point at the box edge (a Cauchy-like start).
    std::vector<double> s(d);
    const double gnorm = q.g.lpNorm<Eigen::Infinity>();
    for (std::size_t i = 0; i < d; ++i)
      s[i] = gnorm > 0 ? std::clamp(-q.g(static_cast<Eigen::Index>(i)) / gnorm, lower[i], upper[i])
                       : 0.0;
    starts.push_back(std::move(s));
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (std::size_t r = 0; r < kRandomStarts; ++r) {
    std::vector<double> s(d);
    for (std::size_t i = 0; i < d; ++i) s[i] = lower[i] + (upper[i] - lower[i]) * unit(rng);
    starts.push_back(std::move(s));
  }
  std::vector<double> best_s(d, 0.0);
  double best = q.value(best_s.data());
  for (auto& s : starts) {
    nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(d));
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_min_objective(&model_objective, &data);
    opt.set_maxeval(200);
    opt.set_xtol_rel(1e-10);
    double value = q.value(s.data());
    try {
      opt.optimize(s, value);
    } catch (const std::exception&) {
      value = q.value(s.data());  // roundoff-limited line search: keep where it stopped
    }
    for (std::size_t i = 0; i < d; ++i) s[i] = std::clamp(s[i], lower[i], upper[i]);
    value = q.value(s.data());
    if (value < best) {
      best = value;
      best_s = s;
    }
  }
  QuadraticStep step;
  step.x.resize(d);
  for (std::size_t i = 0; i < d; ++i)
    step.x[i] = std::clamp(centre[i] + radius * best_s[i], 0.0, 1.0);
  step.model_centre = lo + scale * q.c;
  step.predicted_decrease = scale * (q.c - best);
  step.fitted_points = m;
  return step;
}

std::vector<std::vector<double>> coordinate_design(const std::vector<double>& centre,
                                                   double radius) {
  const std::size_t d = centre.size();
  std::vector<std::vector<double>> design;
  for (std::size_t k = 0; k < 2 * d; ++k) {
    const std::size_t i = k % d;
    const bool first = k < d;
    std::vector<double> x = centre;
    // Both steps on one side when the other leaves the cube, as BOBYQA does at a bound, so that
    // every axis keeps three distinct points.
    if (centre[i] + radius > 1.0)
      x[i] = centre[i] - (first ? 1.0 : 2.0) * radius;
    else if (centre[i] - radius < 0.0)
      x[i] = centre[i] + (first ? 1.0 : 2.0) * radius;
    else
      x[i] = centre[i] + (first ? 1.0 : -1.0) * radius;
    x[i] = std::clamp(x[i], 0.0, 1.0);
    design.push_back(std::move(x));
  }
  return design;
}

std::vector<double> geometry_point(const std::vector<std::vector<double>>& points,
                                   const std::vector<double>& centre, double radius,
                                   std::mt19937_64& rng) {
  const std::size_t d = centre.size();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> best;
  double best_gap = -1;
  // Candidates: the 2d coordinate steps of BOBYQA's initial set (centre +- radius e_i), then
  // random points of the trust region.
  for (std::size_t k = 0; k < 2 * d + 256; ++k) {
    std::vector<double> x(d);
    if (k < 2 * d) {
      x = centre;
      const std::size_t i = k / 2;
      x[i] = std::clamp(centre[i] + (k % 2 == 0 ? radius : -radius), 0.0, 1.0);
    } else {
      for (std::size_t i = 0; i < d; ++i) {
        const double lo = std::max(0.0, centre[i] - radius);
        const double hi = std::min(1.0, centre[i] + radius);
        x[i] = lo + (hi - lo) * unit(rng);
      }
    }
    double gap = std::numeric_limits<double>::infinity();
    for (const auto& p : points) {
      double r = 0;
      for (std::size_t i = 0; i < d; ++i) r += (p[i] - x[i]) * (p[i] - x[i]);
      gap = std::min(gap, r);
    }
    // The pattern points win unless a random point is clearly farther from the known ones.
    if (k < 2 * d ? gap > best_gap : gap > 4.0 * best_gap) {
      best_gap = gap;
      best = std::move(x);
    }
  }
  return best;
}

}  // namespace simtune::gp_ei
