#include "state_space.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace simtune::lti_process {

Polynomial multiply(const Polynomial& p, const Polynomial& q) {
  if (p.empty() || q.empty()) return {};
  Polynomial out(p.size() + q.size() - 1, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = 0; j < q.size(); ++j) out[i + j] += p[i] * q[j];
  return out;
}

Polynomial power(const Polynomial& p, int n) {
  Polynomial out{1.0};
  for (int i = 0; i < n; ++i) out = multiply(out, p);
  return out;
}

namespace {
Polynomial strip_leading_zeros(const Polynomial& p) {
  std::size_t first = 0;
  while (first + 1 < p.size() && p[first] == 0.0) ++first;
  return Polynomial(p.begin() + static_cast<std::ptrdiff_t>(first), p.end());
}
}  // namespace

StateSpace from_transfer_function(const Polynomial& num_in, const Polynomial& den_in) {
  const Polynomial den = strip_leading_zeros(den_in);
  const Polynomial num = strip_leading_zeros(num_in);
  if (den.size() < 2 || den[0] == 0.0)
    throw std::invalid_argument(
        "the denominator needs degree >= 1 and a non-zero leading "
        "coefficient");
  if (num.empty()) throw std::invalid_argument("the numerator is empty");
  const std::size_t n = den.size() - 1;
  if (num.size() > den.size())
    throw std::invalid_argument("the transfer function is improper: numerator degree " +
                                std::to_string(num.size() - 1) + " > denominator degree " +
                                std::to_string(n));
  // Normalise to a monic denominator and pad the numerator to n + 1 coefficients.
  std::vector<double> a(n + 1), b(n + 1, 0.0);
  for (std::size_t i = 0; i <= n; ++i) a[i] = den[i] / den[0];
  for (std::size_t i = 0; i < num.size(); ++i) b[n + 1 - num.size() + i] = num[i] / den[0];

  StateSpace ss;
  const auto ni = static_cast<Eigen::Index>(n);
  ss.a = Eigen::MatrixXd::Zero(ni, ni);
  ss.b = Eigen::MatrixXd::Zero(ni, 1);
  ss.c = Eigen::MatrixXd::Zero(1, ni);
  ss.d = Eigen::MatrixXd::Constant(1, 1, b[0]);
  for (Eigen::Index i = 0; i < ni; ++i) {
    ss.a(0, i) = -a[static_cast<std::size_t>(i) + 1];
    ss.c(0, i) = b[static_cast<std::size_t>(i) + 1] - b[0] * a[static_cast<std::size_t>(i) + 1];
    if (i + 1 < ni) ss.a(i + 1, i) = 1.0;
  }
  ss.b(0, 0) = 1.0;
  return ss;
}

StateSpace from_lists(std::span<const double> a, std::span<const double> b,
                      std::span<const double> c, std::span<const double> d, int inputs) {
  const auto n = static_cast<Eigen::Index>(std::llround(std::sqrt(double(a.size()))));
  if (n < 1 || static_cast<std::size_t>(n * n) != a.size())
    throw std::invalid_argument("A has " + std::to_string(a.size()) +
                                " entries; expected n*n (row-major) for n states");
  const Eigen::Index m = inputs;
  if (m < 1 || b.size() != static_cast<std::size_t>(n * m))
    throw std::invalid_argument("B has " + std::to_string(b.size()) + " entries; expected " +
                                std::to_string(n * m) + " (states x inputs, row-major)");
  if (c.empty() || c.size() % static_cast<std::size_t>(n) != 0)
    throw std::invalid_argument("C has " + std::to_string(c.size()) +
                                " entries; expected outputs x " + std::to_string(n));
  const Eigen::Index p = static_cast<Eigen::Index>(c.size()) / n;
  if (!d.empty() && d.size() != static_cast<std::size_t>(p * m))
    throw std::invalid_argument("D has " + std::to_string(d.size()) + " entries; expected " +
                                std::to_string(p * m) + " (outputs x inputs) or none");
  StateSpace ss;
  ss.a.resize(n, n);
  ss.b.resize(n, m);
  ss.c.resize(p, n);
  ss.d = Eigen::MatrixXd::Zero(p, m);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) ss.a(i, j) = a[static_cast<std::size_t>(i * n + j)];
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < m; ++j) ss.b(i, j) = b[static_cast<std::size_t>(i * m + j)];
  for (Eigen::Index i = 0; i < p; ++i)
    for (Eigen::Index j = 0; j < n; ++j) ss.c(i, j) = c[static_cast<std::size_t>(i * n + j)];
  if (!d.empty())
    for (Eigen::Index i = 0; i < p; ++i)
      for (Eigen::Index j = 0; j < m; ++j) ss.d(i, j) = d[static_cast<std::size_t>(i * m + j)];
  return ss;
}

}  // namespace simtune::lti_process
