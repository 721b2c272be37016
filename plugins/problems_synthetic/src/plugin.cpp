// Plugin entry point for the synthetic benchmark problems.
#include "simtune/plugin.hpp"

#include "synthetic_problem.hpp"

SIMTUNE_REGISTER_PROBLEM(
    simtune::problems_synthetic::SyntheticProblem, "synthetic", "1.0.0",
    "18 standard test functions (2-10 dimensions, three on log-scaled boxes) with known minima");
SIMTUNE_PLUGIN_LIBRARY("problems_synthetic")
