#include "gp_hybrid_optimizer.hpp"

#include <algorithm>
#include <cmath>

#include "local_quadratic.hpp"
#include "optimizer_checks.hpp"
#include "simtune/error.hpp"

namespace simtune::gp_ei {
namespace {

constexpr const char* kName = "gp_hybrid";
constexpr double kMaxRadius = 0.5;
constexpr double kGoodRatio = 0.75;
constexpr double kBadRatio = 0.1;
// A model step closer than this (max-norm, in radii) to a known point would only repeat it.
constexpr double kRepeatFraction = 1e-3;

double max_norm(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

}  // namespace

Schema GpHybridOptimizer::schema() {
  Schema s = GpEiOptimizer::schema();
  s.real("local.start", 0.2,
         "fraction of the budget after which the local trust-region phase starts at the latest")
      .with_bounds(0.0, 1.0);
  s.integer("local.stall", 3,
            "GP-EI asks in a row without a better cost after which the local phase starts early")
      .with_bounds(1, 100000);
  s.real("local.initial_radius", -1.0,
         "initial trust-region half-width (unit-cube units); -1 = the distance from the best "
         "point to its (d+1)-th nearest evaluated point, clamped to 0.05..0.2")
      .with_bounds(-1.0, 0.5);
  s.integer("local.patience", 5,
            "local asks in a row without a better cost after which GP-EI takes over again "
            "(steps below the noise level stop improving)")
      .with_bounds(1, 100000);
  s.boolean(
      "local.coordinate_design", true,
      "start each local phase with BOBYQA's 2d coordinate steps around the best point "
      "(centre +- radius e_i) when fewer than 2d + 1 evaluated points lie in the trust region");
  s.real("local.min_radius", 1e-6,
         "trust-region half-width below which the local phase ends and GP-EI continues")
      .with_bounds(1e-12, 0.5);
  return s;
}

GpHybridOptimizer::GpHybridOptimizer(const Parameters& params)
    : global_(params),
      local_start_(params.real("local.start")),
      local_stall_(params.integer("local.stall")),
      initial_radius_(params.real("local.initial_radius")),
      min_radius_(params.real("local.min_radius")),
      local_patience_(params.integer("local.patience")),
      coordinate_design_(params.boolean("local.coordinate_design")) {
  if (initial_radius_ >= 0 && initial_radius_ < min_radius_)
    throw ParameterError("local.initial_radius", "local.initial_radius (" +
                                                     std::to_string(initial_radius_) +
                                                     ") must be -1 or at least local.min_radius (" +
                                                     std::to_string(min_radius_) + ")");
}

void GpHybridOptimizer::begin(const SearchSpace& space, std::size_t budget, std::uint64_t seed) {
  optimizer_support::check_begin(kName, space, budget);
  global_.begin(space, budget, seed);
  space_ = space;
  budget_ = budget;
  dims_ = space.size();
  told_ = 0;
  rng_.seed(seed ^ 0x9e3779b97f4a7c15ULL);
  x_ok_.clear();
  y_ok_.clear();
  x_all_.clear();
  x_failed_.clear();
  best_ = 0;
  since_improvement_ = 0;
  local_ = false;
  radius_ = 0;
  last_local_centre_.reset();
  local_asks_ = 0;
  last_kind_ = AskKind::kGlobal;
}

std::vector<double> GpHybridOptimizer::ask() { return ask_batch(1).front(); }

std::size_t GpHybridOptimizer::independent_asks() const {
  return local_ ? 1 : global_.independent_asks();
}

std::vector<std::vector<double>> GpHybridOptimizer::ask_batch(std::size_t q) {
  if (dims_ == 0) throw RuntimeFailure("gp_hybrid: ask() before begin()");
  maybe_enter_local();
  if (!local_) {
    last_kind_ = AskKind::kGlobal;
    return global_.ask_batch(q);
  }
  // One trust-region point per batch; GP-EI fills the rest (it treats them as pending).
  std::vector<std::vector<double>> batch{local_ask()};
  if (q > 1)
    for (auto& x : global_.ask_batch(q - 1)) batch.push_back(std::move(x));
  return batch;
}

void GpHybridOptimizer::maybe_enter_local() {
  if (local_ || global_.design_size() > told_ || y_ok_.size() < dims_ + 2) return;
  const bool late = static_cast<double>(told_) >= local_start_ * static_cast<double>(budget_);
  const bool stalled = since_improvement_ >= local_stall_;
  if (!late && !stalled) return;
  // A converged local run is not repeated at the same centre: GP-EI must find a better point.
  if (last_local_centre_ && *last_local_centre_ == x_ok_[best_]) return;
  local_ = true;
  local_misses_ = 0;
  last_local_centre_ = x_ok_[best_];
  if (initial_radius_ >= 0) {
    radius_ = initial_radius_;
  } else {
    std::vector<double> gaps;
    for (const auto& x : x_all_)
      if (x != x_ok_[best_]) gaps.push_back(max_norm(x, x_ok_[best_]));
    std::sort(gaps.begin(), gaps.end());
    const double gap = gaps.empty() ? 0.1 : gaps[std::min(gaps.size() - 1, dims_)];
    radius_ = std::clamp(gap, 0.05, 0.2);
  }
  design_pending_.clear();
  if (coordinate_design_) {
    std::size_t inside = 0;
    for (const auto& x : x_all_)
      if (max_norm(x, x_ok_[best_]) <= radius_ * (1 + 1e-9)) ++inside;
    if (inside < 2 * dims_ + 1) design_pending_ = coordinate_design(x_ok_[best_], radius_);
    std::reverse(design_pending_.begin(), design_pending_.end());  // asked front to back
  }
}

void GpHybridOptimizer::leave_local() {
  local_ = false;
  since_improvement_ = 0;
}

std::vector<double> GpHybridOptimizer::local_ask() {
  ++local_asks_;
  last_best_ = y_ok_[best_];
  const auto& centre = x_ok_[best_];
  // Failed points enter the local fit at the worst successful cost, so that the model bends away
  // from them (the GP never sees such a penalty: it would distort its length-scales globally,
  // while here it only shapes the next step inside a small region).
  std::vector<std::vector<double>> xs = x_ok_;
  std::vector<double> ys = y_ok_;
  const double worst = *std::max_element(y_ok_.begin(), y_ok_.end());
  for (const auto& x : x_failed_) {
    xs.push_back(x);
    ys.push_back(worst);
  }
  // BOBYQA's initial set around the centre the local phase started from (not around the moving
  // best point: that would turn the design into a coordinate search that never ends).
  while (!design_pending_.empty()) {
    auto x = std::move(design_pending_.back());
    design_pending_.pop_back();
    const bool known = std::any_of(x_all_.begin(), x_all_.end(), [&](const auto& p) {
      return max_norm(p, x) <= kRepeatFraction * radius_;
    });
    if (known) continue;
    last_kind_ = AskKind::kDesign;
    return x;
  }
  const auto step = quadratic_step(xs, ys, centre, radius_, rng_);
  bool repeats = !step;
  if (step) {
    for (const auto& x : x_all_)
      if (max_norm(x, step->x) < kRepeatFraction * radius_) repeats = true;
    if (step->predicted_decrease <= 0) repeats = true;
  }
  if (repeats) {
    last_kind_ = AskKind::kGeometry;
    return geometry_point(x_all_, centre, radius_, rng_);
  }
  last_kind_ = AskKind::kModel;
  last_predicted_ = step->predicted_decrease;
  last_step_.resize(dims_);
  for (std::size_t i = 0; i < dims_; ++i) last_step_[i] = (step->x[i] - centre[i]) / radius_;
  return step->x;
}

void GpHybridOptimizer::tell(std::span<const double> unit_x, const Outcome& outcome) {
  optimizer_support::check_told_point(kName, space_, unit_x);
  global_.tell(unit_x, outcome);
  ++told_;
  const std::vector<double> x(unit_x.begin(), unit_x.end());
  x_all_.push_back(x);
  const bool ok = outcome.ok && std::isfinite(outcome.cost);
  bool improved = false;
  if (!ok) x_failed_.push_back(x);
  if (ok) {
    x_ok_.push_back(x);
    y_ok_.push_back(outcome.cost);
    if (y_ok_.size() == 1 || outcome.cost < y_ok_[best_]) {
      improved = y_ok_.size() > 1;
      best_ = y_ok_.size() - 1;
    }
  }
  since_improvement_ = improved ? 0 : since_improvement_ + 1;
  if (!local_ || last_kind_ == AskKind::kGlobal) return;

  // Trust-region update for the local point (the first of its batch).
  const AskKind kind = last_kind_;
  last_kind_ = AskKind::kGlobal;
  if (!ok) {
    radius_ *= 0.5;
  } else if (kind == AskKind::kModel) {
    const double ratio = (last_best_ - outcome.cost) / last_predicted_;
    double reach = 0;
    for (double s : last_step_) reach = std::max(reach, std::abs(s));
    if (ratio > kGoodRatio && reach > 0.9)
      radius_ = std::min(2.0 * radius_, kMaxRadius);
    else if (ratio < kBadRatio)
      radius_ *= 0.5;
  }
  // The coordinate design is not expected to improve: it does not count against the patience.
  if (improved)
    local_misses_ = 0;
  else if (kind != AskKind::kDesign)
    ++local_misses_;
  if (local_misses_ >= local_patience_) radius_ = 0;
  if (radius_ < min_radius_) leave_local();
}

}  // namespace simtune::gp_ei
