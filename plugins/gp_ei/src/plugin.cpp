// Plugin entry point for the GP-EI Bayesian optimiser.
#include "simtune/plugin.hpp"

#include "gp_ei_optimizer.hpp"
#include "gp_hybrid_optimizer.hpp"

SIMTUNE_REGISTER_OPTIMIZER(simtune::gp_ei::GpEiOptimizer, "gp_ei", "1.0.0",
                           "Gaussian-process Bayesian optimisation with log expected improvement");
SIMTUNE_REGISTER_OPTIMIZER(simtune::gp_ei::GpHybridOptimizer, "gp_hybrid", "1.0.0",
                           "GP-EI handing over to a quadratic trust-region step when EI stalls");
SIMTUNE_PLUGIN_LIBRARY("gp_ei")
