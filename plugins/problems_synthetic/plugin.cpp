// Plugin entry point for the synthetic benchmark problems.
#include "simtune/plugin.hpp"

#include "synthetic_problem.hpp"

SIMTUNE_REGISTER_PROBLEM(simtune::synthetic::SyntheticProblem, "synthetic", "1.0.0",
                         "Branin, Hartmann-3/6, Rosenbrock-5, Ackley-5 with known minima");
SIMTUNE_PLUGIN_LIBRARY("problems.synthetic")
