// Plugin entry point for the comparator optimisers.
#include "simtune/plugin.hpp"

#include "nlopt_search.hpp"
#include "random_search.hpp"
#include "sobol_search.hpp"

SIMTUNE_REGISTER_OPTIMIZER(simtune::baseline_optimizers::RandomSearch, "random_search", "1.0.0",
                           "Uniform random points in the unit cube after the initial guesses");
SIMTUNE_REGISTER_OPTIMIZER(simtune::baseline_optimizers::SobolSearch, "sobol", "1.0.0",
                           "Sobol' sequence (Joe-Kuo direction numbers), optionally shifted");
SIMTUNE_REGISTER_OPTIMIZER(simtune::baseline_optimizers::NloptSearch, "nlopt", "1.0.0",
                           "NLopt BOBYQA / Nelder-Mead / COBYLA / Subplex with restarts");
SIMTUNE_PLUGIN_LIBRARY("baseline_optimizers")
