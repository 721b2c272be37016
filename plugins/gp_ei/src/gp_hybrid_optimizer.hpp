#pragma once
// gp_hybrid: GP-EI that hands over to a quadratic trust-region step on the evaluated points when
// expected improvement stops paying, and back to GP-EI when the trust region collapses.
//
// Global phase: exactly gp_ei (same design, GP, fitted noise, feasibility classifier). Local
// phase, entered once `local.start` of the budget is spent or after `local.stall` GP-EI asks in a
// row that did not improve the best cost: a box trust region of half-width r around the best
// point, which first asks BOBYQA's 2d coordinate steps around that point when fewer than 2d + 1
// evaluated points lie in the region (so that the gradient and the Hessian's diagonal are
// determined); then each ask minimises a quadratic fitted to the nearest evaluated points
// (local_quadratic.hpp), or, when that would repeat a known point, samples a point that improves
// the fit's geometry. The ratio of actual to predicted decrease grows r (x2 when > 0.75 at the
// boundary) or shrinks it (/2 when < 0.1, and on failures), as in classical trust-region methods
// (Conn, Gould & Toint, "Trust-Region Methods", SIAM 2000, Algorithm 6.1.1; for derivative-free
// models Conn, Scheinberg & Vicente, "Introduction to Derivative-Free Optimization", SIAM 2009,
// ch. 10-11). The local phase ends when r falls below `local.min_radius` or after
// `local.patience` local model or geometry asks without a better cost (steps below the noise of a
// noisy cost stop improving); GP-EI then continues with every point seen. Every tell reaches the
// inner gp_ei, so its model and classifier always see all trials. Deterministic for a seed.
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "gp_ei_optimizer.hpp"
#include "simtune/optimizer.hpp"
#include "simtune/parameters.hpp"

namespace simtune::gp_ei {

class GpHybridOptimizer : public Optimizer {
 public:
  static Schema schema();
  explicit GpHybridOptimizer(const Parameters& params);

  void begin(const SearchSpace& space, std::size_t budget, std::uint64_t seed) override;
  [[nodiscard]] std::vector<double> ask() override;
  [[nodiscard]] std::vector<std::vector<double>> ask_batch(std::size_t q) override;
  // The global phase's design left to ask (the local phase starts only after all of it is told).
  [[nodiscard]] std::size_t independent_asks() const override;
  void tell(std::span<const double> unit_x, const Outcome& outcome) override;

  // Introspection (tests, reports).
  [[nodiscard]] bool in_local_phase() const { return local_; }
  [[nodiscard]] double radius() const { return radius_; }
  [[nodiscard]] std::size_t local_asks() const { return local_asks_; }

 private:
  enum class AskKind { kGlobal, kModel, kGeometry, kDesign };
  void maybe_enter_local();
  void leave_local();
  [[nodiscard]] std::vector<double> local_ask();

  GpEiOptimizer global_;
  double local_start_;
  std::int64_t local_stall_;
  double initial_radius_;
  double min_radius_;
  std::int64_t local_patience_;
  bool coordinate_design_;

  SearchSpace space_;
  std::size_t budget_ = 0, dims_ = 0, told_ = 0;
  std::mt19937_64 rng_;
  std::vector<std::vector<double>> x_ok_;
  std::vector<double> y_ok_;
  std::vector<std::vector<double>> x_all_;
  std::vector<std::vector<double>> x_failed_;
  std::size_t best_ = 0;  // index into x_ok_/y_ok_ (valid when y_ok_ is not empty)
  std::int64_t since_improvement_ = 0;
  bool local_ = false;
  double radius_ = 0;
  std::optional<std::vector<double>> last_local_centre_;
  std::size_t local_asks_ = 0;
  std::vector<std::vector<double>> design_pending_;  // coordinate design still to ask, last first
  std::int64_t local_misses_ = 0;
  // The ask in flight (one at a time in the local phase).
  AskKind last_kind_ = AskKind::kGlobal;
  double last_predicted_ = 0;
  double last_best_ = 0;
  std::vector<double> last_step_;  // scaled step of the last model ask (max-norm <= 1)
};

}  // namespace simtune::gp_ei
