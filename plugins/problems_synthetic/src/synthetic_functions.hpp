#pragma once
// Standard global-optimisation test functions with their boxes, known minima and minimisers.
//
// Definitions, boxes and minima follow S. Surjanovic and D. Bingham, "Virtual Library of
// Simulation Experiments: Test Functions and Datasets" (Simon Fraser University,
// https://www.sfu.ca/~ssurjano/) and M. Jamil and X.-S. Yang, "A literature survey of benchmark
// functions for global optimisation problems", Int. J. Math. Modelling and Numerical Optimisation
// 4(2) 2013, 150-194; the ellipsoid is the separable ellipsoid f2 of the BBOB suite (N. Hansen et
// al., "Real-parameter black-box optimization benchmarking 2009: noiseless functions
// definitions", INRIA RR-6829). Each FunctionInfo names its source. Where the standard box has its
// optimum at the centre (Ackley, Rastrigin) the box is shifted so that no optimiser is rewarded
// for a centre bias; the `_log` functions are a standard function of the log-gains on a log-scaled
// box, like a controller's gains searched over decades.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "simtune/optimizer.hpp"

namespace simtune::problems_synthetic {

enum class Function {
  kBranin,
  kHartmann3,
  kHartmann6,
  kRosenbrock5,
  kAckley5,
  kSixHumpCamel,
  kGoldsteinPrice,
  kEasom,
  kStyblinskiTang4,
  kDixonPrice4,
  kRastrigin4,
  kZakharov6,
  kTrid6,
  kPowell8,
  kLevy10,
  kRosenbrock4Log,
  kEllipsoid6Log,
  kStyblinskiTang3Log,
  // Held out (docs/optimizers.md, "Held-out problems"): added after the optimisers' defaults were
  // chosen on the functions above, to report them on; never tune a default on these.
  kShekel4,
  kColville4,
  kBeale,
};

// Everything a benchmark needs to know about one function.
struct FunctionInfo {
  Function function;
  std::string name;                             // "branin", "hartmann3", ...
  std::string kind;                             // "multimodal", "valley", "bowl", "plateau"
  std::vector<Dimension> box;                   // physical search box (some dimensions log)
  double minimum;                               // known global minimum value
  std::vector<std::vector<double>> minimisers;  // known global minimisers (physical)
  std::string source;                           // where the definition and minimum come from
};

// All functions, in a fixed order (the order of `function_names()`).
const std::vector<FunctionInfo>& all_functions();
const std::vector<std::string>& function_names();
// Throws std::out_of_range for an unknown name.
const FunctionInfo& function_info(std::string_view name);
const FunctionInfo& function_info(Function function);

// The functions themselves, on physical coordinates (no range checks: callers pass box points).
// The d-dimensional ones take any d their definition allows.
double branin(std::span<const double> x);
double hartmann3(std::span<const double> x);
double hartmann6(std::span<const double> x);
double rosenbrock(std::span<const double> x);
double ackley(std::span<const double> x);
double six_hump_camel(std::span<const double> x);
double goldstein_price(std::span<const double> x);
double easom(std::span<const double> x);
double styblinski_tang(std::span<const double> x);
double dixon_price(std::span<const double> x);
double rastrigin(std::span<const double> x);
double zakharov(std::span<const double> x);
double trid(std::span<const double> x);
double powell(std::span<const double> x);  // d a multiple of 4
double levy(std::span<const double> x);
// The log-gain functions: x are gains on their log-scaled box (see all_functions()).
double rosenbrock_log(std::span<const double> x);
double ellipsoid_log(std::span<const double> x);  // d = 6
double styblinski_tang_log(std::span<const double> x);
double shekel(std::span<const double> x);    // d = 4, m = 10
double colville(std::span<const double> x);  // d = 4
double beale(std::span<const double> x);     // d = 2
double evaluate(Function function, std::span<const double> x);

}  // namespace simtune::problems_synthetic
