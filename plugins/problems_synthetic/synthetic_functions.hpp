#pragma once
// Classic global-optimisation test functions with their boxes and known minima.
//
// Definitions, boxes and minima follow S. Surjanovic and D. Bingham, "Virtual Library of
// Simulation Experiments: Test Functions and Datasets" (Simon Fraser University,
// https://www.sfu.ca/~ssurjano/), except Ackley-5, which is evaluated on the shifted box
// [-3, 7]^5 (simtune issue 5) so that the optimum is not at the centre of the box.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "simtune/optimizer.hpp"

namespace simtune::synthetic {

enum class Function { kBranin, kHartmann3, kHartmann6, kRosenbrock5, kAckley5 };

// Everything a benchmark needs to know about one function.
struct FunctionInfo {
  Function function;
  std::string name;                             // "branin", "hartmann3", ...
  std::vector<Dimension> box;                   // physical search box
  double minimum;                               // known global minimum value
  std::vector<std::vector<double>> minimisers;  // known global minimisers (physical)
};

// All functions, in a fixed order (the order of `function_names()`).
const std::vector<FunctionInfo>& all_functions();
const std::vector<std::string>& function_names();
// Throws std::out_of_range for an unknown name.
const FunctionInfo& function_info(std::string_view name);
const FunctionInfo& function_info(Function function);

// The functions themselves, on physical coordinates (no range checks: callers pass box points).
double branin(std::span<const double> x);
double hartmann3(std::span<const double> x);
double hartmann6(std::span<const double> x);
double rosenbrock(std::span<const double> x);
double ackley(std::span<const double> x);
double evaluate(Function function, std::span<const double> x);

}  // namespace simtune::synthetic
