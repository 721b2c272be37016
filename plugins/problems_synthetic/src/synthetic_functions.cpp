#include "synthetic_functions.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace simtune::problems_synthetic {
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

std::vector<Dimension> cube(std::size_t d, double lo, double hi, bool log = false) {
  std::vector<Dimension> box;
  for (std::size_t i = 0; i < d; ++i) {
    // Appended, not "x" + std::to_string(...): GCC 12 reports a false -Wrestrict on the
    // std::string::replace that the inlined operator+ expands to.
    std::string name = "x";
    name += std::to_string(i + 1);
    box.push_back({std::move(name), lo, hi, log});
  }
  return box;
}

constexpr const char* kVlse = "Surjanovic & Bingham, Virtual Library of Simulation Experiments";
constexpr const char* kJamilYang = "Jamil & Yang 2013";

// Styblinski-Tang's minimiser per coordinate: the root of 4x^3 - 32x + 5 = 0 near -2.9, and its
// value per coordinate (both to double precision; the library quotes -2.903534 and -39.16599).
constexpr double kStyblinskiTangX = -2.903534027771177;
constexpr double kStyblinskiTangF = -39.16616570377141;

// The separable ellipsoid's optimum in log10-gain coordinates (BBOB draws x_opt uniformly in
// [-4, 4]^d; this one is fixed so that results are comparable across runs).
constexpr std::array<double, 6> kEllipsoidOptimum{1.0, -0.5, 2.0, 0.3, -1.5, 0.7};

// Styblinski-Tang of u = 2 log10(k) - 1: gains k in [1e-2, 1e3] map onto the standard [-5, 5].
double styblinski_tang_gain(double u) { return std::pow(10.0, (u + 1.0) / 2.0); }

std::vector<FunctionInfo> make_functions() {
  std::vector<FunctionInfo> list;
  list.push_back({Function::kBranin,
                  "branin",
                  "multimodal",
                  {{"x1", -5.0, 10.0}, {"x2", 0.0, 15.0}},
                  0.397887,
                  {{-kPi, 12.275}, {kPi, 2.275}, {3.0 * kPi, 2.475}},
                  kVlse});
  list.push_back({Function::kHartmann3,
                  "hartmann3",
                  "multimodal",
                  cube(3, 0.0, 1.0),
                  -3.86278,
                  {{0.114614, 0.555649, 0.852547}},
                  kVlse});
  list.push_back({Function::kHartmann6,
                  "hartmann6",
                  "multimodal",
                  cube(6, 0.0, 1.0),
                  -3.32237,
                  {{0.20169, 0.150011, 0.476874, 0.275332, 0.311652, 0.6573}},
                  kVlse});
  // Rosenbrock on the library's usual box [-5, 10]^d: the minimiser (1, ..., 1) sits at 40 % of
  // each range, and the centre (2.5, ...) costs about 5.6e3, so no optimiser is rewarded for a
  // centre bias.
  list.push_back({Function::kRosenbrock5,
                  "rosenbrock5",
                  "valley",
                  cube(5, -5.0, 10.0),
                  0.0,
                  {{1, 1, 1, 1, 1}},
                  kVlse});
  list.push_back({Function::kAckley5,
                  "ackley5",
                  "multimodal",
                  cube(5, -3.0, 7.0),
                  0.0,
                  {{0, 0, 0, 0, 0}},
                  std::string(kVlse) + "; box shifted from [-32.768, 32.768]^d"});
  list.push_back(
      {Function::kSixHumpCamel,
       "six_hump_camel",
       "multimodal",
       {{"x1", -3.0, 3.0}, {"x2", -2.0, 2.0}},
       -1.0316284534898774,
       {{0.08984201310031807, -0.7126564030207396}, {-0.08984201310031807, 0.7126564030207396}},
       kVlse});
  list.push_back({Function::kGoldsteinPrice,
                  "goldstein_price",
                  "multimodal",
                  cube(2, -2.0, 2.0),
                  3.0,
                  {{0.0, -1.0}},
                  kVlse});
  // Easom is flat (|f| < 1e-4) outside a disc of radius ~3 around (pi, pi): on the library's
  // [-100, 100]^2 no method finds it in 30 evaluations; on [-5, 10]^2 the disc covers about 13 %
  // of the box, which leaves a plateau large enough to defeat a local method started outside it.
  list.push_back({Function::kEasom,
                  "easom",
                  "plateau",
                  cube(2, -5.0, 10.0),
                  -1.0,
                  {{kPi, kPi}},
                  std::string(kVlse) + "; box narrowed from [-100, 100]^2"});
  list.push_back({Function::kStyblinskiTang4,
                  "styblinski_tang4",
                  "multimodal",
                  cube(4, -5.0, 5.0),
                  4.0 * kStyblinskiTangF,
                  {std::vector<double>(4, kStyblinskiTangX)},
                  kVlse});
  list.push_back({Function::kDixonPrice4,
                  "dixon_price4",
                  "valley",
                  cube(4, -10.0, 10.0),
                  0.0,
                  // x_i = 2^-((2^i - 2) / 2^i)
                  {{1.0, 0.7071067811865476, 0.5946035575013605, 0.5452538663326288}},
                  kVlse});
  list.push_back({Function::kRastrigin4,
                  "rastrigin4",
                  "multimodal",
                  cube(4, -3.0, 7.0),
                  0.0,
                  {{0, 0, 0, 0}},
                  std::string(kVlse) + "; box shifted from [-5.12, 5.12]^d"});
  list.push_back({Function::kZakharov6,
                  "zakharov6",
                  "plateau",
                  cube(6, -5.0, 10.0),
                  0.0,
                  {std::vector<double>(6, 0.0)},
                  kVlse});
  list.push_back({Function::kTrid6,
                  "trid6",
                  "bowl",
                  cube(6, -36.0, 36.0),
                  -50.0,
                  {{6, 10, 12, 12, 10, 6}},  // x_i = i (d + 1 - i)
                  kVlse});
  list.push_back({Function::kPowell8,
                  "powell8",
                  "valley",
                  cube(8, -4.0, 5.0),
                  0.0,
                  {std::vector<double>(8, 0.0)},
                  kVlse});
  list.push_back({Function::kLevy10,
                  "levy10",
                  "multimodal",
                  cube(10, -10.0, 10.0),
                  0.0,
                  {std::vector<double>(10, 1.0)},
                  kVlse});
  list.push_back({Function::kRosenbrock4Log,
                  "rosenbrock4_log",
                  "valley",
                  cube(4, 1e-2, 1e2, true),
                  0.0,
                  {std::vector<double>(4, 10.0)},
                  std::string(kVlse) + " (Rosenbrock) of log10 of the gains"});
  {
    std::vector<double> at;
    for (double u : kEllipsoidOptimum) at.push_back(std::pow(10.0, u));
    list.push_back({Function::kEllipsoid6Log,
                    "ellipsoid6_log",
                    "bowl",
                    cube(6, 1e-3, 1e3, true),
                    0.0,
                    {at},
                    "Hansen et al. 2009, BBOB f2 (separable ellipsoid, condition 1e6, without the "
                    "oscillation transform) of log10 of the gains"});
  }
  list.push_back({Function::kStyblinskiTang3Log,
                  "styblinski_tang3_log",
                  "multimodal",
                  cube(3, 1e-2, 1e3, true),
                  3.0 * kStyblinskiTangF,
                  {std::vector<double>(3, styblinski_tang_gain(kStyblinskiTangX))},
                  std::string(kVlse) + " (Styblinski-Tang) of 2 log10(k) - 1, k in [1e-2, 1e3]"});
  // The held-out functions. Shekel's published minimum (-10.5364 at (4, 4, 4, 4)) is rounded;
  // these are its minimiser and value polished to 1e-12 (Nelder-Mead from (4, 4, 4, 4)).
  list.push_back({Function::kShekel4,
                  "shekel4",
                  "multimodal",
                  cube(4, 0.0, 10.0),
                  -10.536443153483530,
                  {{4.00074687, 3.99950948, 4.00074687, 3.99950948}},
                  std::string(kVlse) + " (m = 10)"});
  list.push_back({Function::kColville4,
                  "colville4",
                  "valley",
                  cube(4, -10.0, 10.0),
                  0.0,
                  {{1, 1, 1, 1}},
                  std::string(kVlse) + "; " + kJamilYang});
  list.push_back({Function::kBeale,
                  "beale",
                  "valley",
                  cube(2, -4.5, 4.5),
                  0.0,
                  {{3.0, 0.5}},
                  std::string(kVlse) + "; " + kJamilYang});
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

double six_hump_camel(std::span<const double> x) {
  const double a = x[0] * x[0], b = x[1] * x[1];
  return (4.0 - 2.1 * a + a * a / 3.0) * a + x[0] * x[1] + (-4.0 + 4.0 * b) * b;
}

double goldstein_price(std::span<const double> x) {
  const double x1 = x[0], x2 = x[1];
  const double s = x1 + x2 + 1.0;
  const double t = 2.0 * x1 - 3.0 * x2;
  const double a =
      1.0 + s * s * (19.0 - 14.0 * x1 + 3.0 * x1 * x1 - 14.0 * x2 + 6.0 * x1 * x2 + 3.0 * x2 * x2);
  const double b =
      30.0 +
      t * t * (18.0 - 32.0 * x1 + 12.0 * x1 * x1 + 48.0 * x2 - 36.0 * x1 * x2 + 27.0 * x2 * x2);
  return a * b;
}

double easom(std::span<const double> x) {
  const double a = x[0] - kPi, b = x[1] - kPi;
  return -std::cos(x[0]) * std::cos(x[1]) * std::exp(-a * a - b * b);
}

double styblinski_tang(std::span<const double> x) {
  double sum = 0.0;
  for (double xi : x) sum += xi * xi * xi * xi - 16.0 * xi * xi + 5.0 * xi;
  return 0.5 * sum;
}

double dixon_price(std::span<const double> x) {
  double sum = (x[0] - 1.0) * (x[0] - 1.0);
  for (std::size_t i = 1; i < x.size(); ++i) {
    const double t = 2.0 * x[i] * x[i] - x[i - 1];
    sum += static_cast<double>(i + 1) * t * t;
  }
  return sum;
}

double rastrigin(std::span<const double> x) {
  double sum = 10.0 * static_cast<double>(x.size());
  for (double xi : x) sum += xi * xi - 10.0 * std::cos(2.0 * kPi * xi);
  return sum;
}

double zakharov(std::span<const double> x) {
  double squares = 0.0, weighted = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    squares += x[i] * x[i];
    weighted += 0.5 * static_cast<double>(i + 1) * x[i];
  }
  const double w2 = weighted * weighted;
  return squares + w2 + w2 * w2;
}

double trid(std::span<const double> x) {
  double sum = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sum += (x[i] - 1.0) * (x[i] - 1.0);
    if (i > 0) sum -= x[i] * x[i - 1];
  }
  return sum;
}

double powell(std::span<const double> x) {
  double sum = 0.0;
  for (std::size_t i = 0; i + 3 < x.size(); i += 4) {
    const double a = x[i] + 10.0 * x[i + 1];
    const double b = x[i + 2] - x[i + 3];
    const double c = x[i + 1] - 2.0 * x[i + 2];
    const double e = x[i] - x[i + 3];
    sum += a * a + 5.0 * b * b + c * c * c * c + 10.0 * e * e * e * e;
  }
  return sum;
}

double levy(std::span<const double> x) {
  auto w = [&](std::size_t i) { return 1.0 + (x[i] - 1.0) / 4.0; };
  const std::size_t d = x.size();
  const double s0 = std::sin(kPi * w(0));
  double sum = s0 * s0;
  for (std::size_t i = 0; i + 1 < d; ++i) {
    const double wi = w(i);
    const double s = std::sin(kPi * wi + 1.0);
    sum += (wi - 1.0) * (wi - 1.0) * (1.0 + 10.0 * s * s);
  }
  const double wd = w(d - 1);
  const double sd = std::sin(2.0 * kPi * wd);
  return sum + (wd - 1.0) * (wd - 1.0) * (1.0 + sd * sd);
}

double rosenbrock_log(std::span<const double> x) {
  std::vector<double> u(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) u[i] = std::log10(x[i]);
  return rosenbrock(u);
}

double ellipsoid_log(std::span<const double> x) {
  const std::size_t d = kEllipsoidOptimum.size();
  double sum = 0.0;
  for (std::size_t i = 0; i < d; ++i) {
    const double z = std::log10(x[i]) - kEllipsoidOptimum[i];
    sum += std::pow(10.0, 6.0 * static_cast<double>(i) / static_cast<double>(d - 1)) * z * z;
  }
  return sum;
}

double styblinski_tang_log(std::span<const double> x) {
  std::vector<double> u(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) u[i] = 2.0 * std::log10(x[i]) - 1.0;
  return styblinski_tang(u);
}

// Shekel's foxholes: 10 wells of depth 1/beta_i at the columns of C (shekel.m).
constexpr std::array<double, 10> kShekelBeta{0.1, 0.2, 0.2, 0.4, 0.4, 0.6, 0.3, 0.7, 0.5, 0.5};
constexpr std::array<std::array<double, 10>, 4> kShekelC{
    {{4.0, 1.0, 8.0, 6.0, 3.0, 2.0, 5.0, 8.0, 6.0, 7.0},
     {4.0, 1.0, 8.0, 6.0, 7.0, 9.0, 3.0, 1.0, 2.0, 3.6},
     {4.0, 1.0, 8.0, 6.0, 3.0, 2.0, 5.0, 8.0, 6.0, 7.0},
     {4.0, 1.0, 8.0, 6.0, 7.0, 9.0, 3.0, 1.0, 2.0, 3.6}}};

double shekel(std::span<const double> x) {
  double sum = 0.0;
  for (std::size_t i = 0; i < kShekelBeta.size(); ++i) {
    double inner = kShekelBeta[i];
    for (std::size_t j = 0; j < 4; ++j) inner += (x[j] - kShekelC[j][i]) * (x[j] - kShekelC[j][i]);
    sum += 1.0 / inner;
  }
  return -sum;
}

double colville(std::span<const double> x) {
  const double a = x[0] * x[0] - x[1], b = x[2] * x[2] - x[3];
  return 100.0 * a * a + (x[0] - 1.0) * (x[0] - 1.0) + (x[2] - 1.0) * (x[2] - 1.0) + 90.0 * b * b +
         10.1 * ((x[1] - 1.0) * (x[1] - 1.0) + (x[3] - 1.0) * (x[3] - 1.0)) +
         19.8 * (x[1] - 1.0) * (x[3] - 1.0);
}

double beale(std::span<const double> x) {
  const double a = 1.5 - x[0] + x[0] * x[1];
  const double b = 2.25 - x[0] + x[0] * x[1] * x[1];
  const double c = 2.625 - x[0] + x[0] * x[1] * x[1] * x[1];
  return a * a + b * b + c * c;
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
    case Function::kSixHumpCamel:
      return six_hump_camel(x);
    case Function::kGoldsteinPrice:
      return goldstein_price(x);
    case Function::kEasom:
      return easom(x);
    case Function::kStyblinskiTang4:
      return styblinski_tang(x);
    case Function::kDixonPrice4:
      return dixon_price(x);
    case Function::kRastrigin4:
      return rastrigin(x);
    case Function::kZakharov6:
      return zakharov(x);
    case Function::kTrid6:
      return trid(x);
    case Function::kPowell8:
      return powell(x);
    case Function::kLevy10:
      return levy(x);
    case Function::kRosenbrock4Log:
      return rosenbrock_log(x);
    case Function::kEllipsoid6Log:
      return ellipsoid_log(x);
    case Function::kStyblinskiTang3Log:
      return styblinski_tang_log(x);
    case Function::kShekel4:
      return shekel(x);
    case Function::kColville4:
      return colville(x);
    case Function::kBeale:
      return beale(x);
  }
  throw std::logic_error("unhandled synthetic function");
}

}  // namespace simtune::problems_synthetic
