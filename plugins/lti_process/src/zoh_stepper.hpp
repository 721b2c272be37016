#pragma once
// Advances x' = A x + B w over one control period with w held constant (zero-order hold).
#include <Eigen/Dense>
#include <cstdint>
#include <memory>

namespace simtune::lti_process {

class ZohStepper {
 public:
  virtual ~ZohStepper() = default;
  // x(t) -> x(t + h) in place. Returns false on failure (see failure()). Allocation-free.
  virtual bool advance(Eigen::VectorXd& x, const Eigen::VectorXd& w, double t, double h) = 0;
  [[nodiscard]] virtual const char* failure() const { return ""; }
  // Internal integrator steps and right-hand-side evaluations since construction.
  [[nodiscard]] virtual std::int64_t internal_steps() const { return 0; }
  [[nodiscard]] virtual std::int64_t rhs_evaluations() const { return 0; }
};

enum class CvodeMethod { kBdf, kAdams };

// CVODE (SUNDIALS): BDF with a dense Newton solver and the exact Jacobian A (stiff processes), or
// Adams-Moulton with fixed-point iteration. Restarted at every tick because w jumps there.
std::unique_ptr<ZohStepper> make_cvode_stepper(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                               CvodeMethod method, double rtol, double atol);

// The exact discretisation x+ = Phi x + Gamma w with [Phi Gamma; 0 I] = exp([A B; 0 0] h).
std::unique_ptr<ZohStepper> make_exact_stepper(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                               double h);

}  // namespace simtune::lti_process
