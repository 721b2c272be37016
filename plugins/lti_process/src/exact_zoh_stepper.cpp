#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "zoh_stepper.hpp"

namespace simtune::lti_process {
namespace {

class ExactZohStepper final : public ZohStepper {
 public:
  ExactZohStepper(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double h) : period_(h) {
    const Eigen::Index n = a.rows(), m = b.cols();
    Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + m, n + m);
    augmented.topLeftCorner(n, n) = a * h;
    augmented.topRightCorner(n, m) = b * h;
    const Eigen::MatrixXd e = augmented.exp();
    phi_ = e.topLeftCorner(n, n);
    gamma_ = e.topRightCorner(n, m);
    next_ = Eigen::VectorXd::Zero(n);
  }

  bool advance(Eigen::VectorXd& x, const Eigen::VectorXd& w, double /*t*/, double h) override {
    if (std::abs(h - period_) > 1e-12 * period_) return false;  // built for one period only
    next_.noalias() = phi_ * x;
    next_.noalias() += gamma_ * w;
    x = next_;
    ++steps_;
    return true;
  }
  [[nodiscard]] const char* failure() const override {
    return "the exact ZOH stepper was built for another control period";
  }
  [[nodiscard]] std::int64_t internal_steps() const override { return steps_; }

 private:
  double period_;
  Eigen::MatrixXd phi_, gamma_;
  Eigen::VectorXd next_;
  std::int64_t steps_ = 0;
};

}  // namespace

std::unique_ptr<ZohStepper> make_exact_stepper(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                               double h) {
  return std::make_unique<ExactZohStepper>(a, b, h);
}

}  // namespace simtune::lti_process
