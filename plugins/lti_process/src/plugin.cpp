#include "simtune/plugin.hpp"

#include "lti_process.hpp"

SIMTUNE_REGISTER_PLANT(simtune::lti_process::LtiProcess, "lti.process", "1.0.0",
                       "Linear process (transfer function, state space or Astrom-Hagglund "
                       "benchmark preset) with dead time, integrated by SUNDIALS CVODE");
SIMTUNE_PLUGIN_LIBRARY("lti_process")
