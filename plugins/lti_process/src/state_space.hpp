#pragma once
// Continuous-time linear models: x' = A x + B u, y = C x + D u.
#include <Eigen/Dense>
#include <span>
#include <vector>

namespace simtune::lti_process {

struct StateSpace {
  Eigen::MatrixXd a, b, c, d;
  [[nodiscard]] Eigen::Index states() const { return a.rows(); }
  [[nodiscard]] Eigen::Index inputs() const { return b.cols(); }
  [[nodiscard]] Eigen::Index outputs() const { return c.rows(); }
};

// Coefficients in descending powers of s: {1, 2, 1} is s^2 + 2 s + 1.
using Polynomial = std::vector<double>;

Polynomial multiply(const Polynomial& p, const Polynomial& q);
Polynomial power(const Polynomial& p, int n);

// Controllable canonical realisation of num(s)/den(s). Needs deg num <= deg den, deg den >= 1 and
// a non-zero leading denominator coefficient; throws std::invalid_argument saying which.
StateSpace from_transfer_function(const Polynomial& num, const Polynomial& den);

// Row-major lists to matrices; throws std::invalid_argument when the sizes do not fit.
StateSpace from_lists(std::span<const double> a, std::span<const double> b,
                      std::span<const double> c, std::span<const double> d, int inputs);

}  // namespace simtune::lti_process
