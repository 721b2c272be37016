#include "synthetic_functions.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace simtune::synthetic {
namespace {

constexpr double kPi = std::numbers::pi;

// Hartmann family: f(x) = -sum_i alpha_i exp(-sum_j A_ij (x_j - P_ij)^2), constants from
// Surjanovic & Bingham (hart3.m, hart6.m).
constexpr std::array<double, 4> kHartmannAlpha{1.0, 1.2, 3.0, 3.2};
constexpr std::array<std::array<double, 3>, 4> kHartmann3A{
    {{3.0, 10.0, 30.0}, {0.1, 10.0, 35.0}, {3.0, 10.0, 30.0}, {0.1, 10.0, 35.0}}};
constexpr std::array<std::array<double, 3>, 4> kHartmann3P{{{0.3689, 0.1170, 0.2673},
                                                            {0.4699, 0.4387, 0.7470},
                                                            {0.1091, 0.8732, 0.5547},
                                                            {0.0381, 0.5743, 0.8828}}};
constexpr std::array<std::array<double, 6>, 4> kHartmann6A{{{10.0, 3.0, 17.0, 3.5, 1.7, 8.0},
                                                            {0.05, 10.0, 17.0, 0.1, 8.0, 14.0},
                                                            {3.0, 3.5, 1.7, 10.0, 17.0, 8.0},
                                                            {17.0, 8.0, 0.05, 10.0, 0.1, 14.0}}};
constexpr std::array<std::array<double, 6>, 4> kHartmann6P{
    {{0.1312, 0.1696, 0.5569, 0.0124, 0.8283, 0.5886},
     {0.2329, 0.4135, 0.8307, 0.3736, 0.1004, 0.9991},
     {0.2348, 0.1451, 0.3522, 0.2883, 0.3047, 0.6650},
     {0.4047, 0.8828, 0.8732, 0.5743, 0.1091, 0.0381}}};

template <std::size_t D>
double hartmann(std::span<const double> x, const std::array<std::array<double, D>, 4>& a,
                const std::array<std::array<double, D>, 4>& p) {
  double sum = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    double inner = 0.0;
    for (std::size_t j = 0; j < D; ++j) inner += a[i][j] * (x[j] - p[i][j]) * (x[j] - p[i][j]);
    sum += kHartmannAlpha[i] * std::exp(-inner);
  }
  return -sum;
}

std::vector<Dimension> cube(const std::string& prefix, std::size_t d, double lo, double hi) {
  std::vector<Dimension> box;
  for (std::size_t i = 0; i < d; ++i) box.push_back({prefix + std::to_string(i + 1), lo, hi});
  return box;
}

std::vector<FunctionInfo> make_functions() {
  std::vector<FunctionInfo> list;
  list.push_back({Function::kBranin,
                  "branin",
                  {{"x1", -5.0, 10.0}, {"x2", 0.0, 15.0}},
                  0.397887,
                  {{-kPi, 12.275}, {kPi, 2.275}, {3.0 * kPi, 2.475}}});
  list.push_back({Function::kHartmann3,
                  "hartmann3",
                  cube("x", 3, 0.0, 1.0),
                  -3.86278,
                  {{0.114614, 0.555649, 0.852547}}});
  list.push_back({Function::kHartmann6,
                  "hartmann6",
                  cube("x", 6, 0.0, 1.0),
                  -3.32237,
                  {{0.20169, 0.150011, 0.476874, 0.275332, 0.311652, 0.6573}}});
  // Rosenbrock on the library's usual box [-5, 10]^d: the minimiser (1, ..., 1) sits at 40 % of
  // each range, and the centre (2.5, ...) costs about 5.6e3, so no optimiser is rewarded for a
  // centre bias.
  list.push_back(
      {Function::kRosenbrock5, "rosenbrock5", cube("x", 5, -5.0, 10.0), 0.0, {{1, 1, 1, 1, 1}}});
  list.push_back({Function::kAckley5, "ackley5", cube("x", 5, -3.0, 7.0), 0.0, {{0, 0, 0, 0, 0}}});
  return list;
}

}  // namespace

const std::vector<FunctionInfo>& all_functions() {
  static const std::vector<FunctionInfo> list = make_functions();
  return list;
}

const std::vector<std::string>& function_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& f : all_functions()) out.push_back(f.name);
    return out;
  }();
  return names;
}

const FunctionInfo& function_info(std::string_view name) {
  for (const auto& f : all_functions())
    if (f.name == name) return f;
  throw std::out_of_range("unknown synthetic function '" + std::string(name) + "'");
}

const FunctionInfo& function_info(Function function) {
  for (const auto& f : all_functions())
    if (f.function == function) return f;
  throw std::out_of_range("unknown synthetic function");
}

double branin(std::span<const double> x) {
  const double b = 5.1 / (4.0 * kPi * kPi);
  const double c = 5.0 / kPi;
  const double t = 1.0 / (8.0 * kPi);
  const double q = x[1] - b * x[0] * x[0] + c * x[0] - 6.0;
  return q * q + 10.0 * (1.0 - t) * std::cos(x[0]) + 10.0;
}

double hartmann3(std::span<const double> x) { return hartmann<3>(x, kHartmann3A, kHartmann3P); }

double hartmann6(std::span<const double> x) { return hartmann<6>(x, kHartmann6A, kHartmann6P); }

double rosenbrock(std::span<const double> x) {
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    const double a = x[i + 1] - x[i] * x[i];
    const double b = x[i] - 1.0;
    sum += 100.0 * a * a + b * b;
  }
  return sum;
}

double ackley(std::span<const double> x) {
  // a = 20, b = 0.2, c = 2 pi (the library's recommended values).
  const double n = static_cast<double>(x.size());
  double squares = 0.0;
  double cosines = 0.0;
  for (double xi : x) {
    squares += xi * xi;
    cosines += std::cos(2.0 * kPi * xi);
  }
  return -20.0 * std::exp(-0.2 * std::sqrt(squares / n)) - std::exp(cosines / n) + 20.0 +
         std::numbers::e;
}

double evaluate(Function function, std::span<const double> x) {
  switch (function) {
    case Function::kBranin:
      return branin(x);
    case Function::kHartmann3:
      return hartmann3(x);
    case Function::kHartmann6:
      return hartmann6(x);
    case Function::kRosenbrock5:
      return rosenbrock(x);
    case Function::kAckley5:
      return ackley(x);
  }
  throw std::logic_error("unhandled synthetic function");
}

}  // namespace simtune::synthetic
