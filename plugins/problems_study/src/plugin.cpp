// Plugin entry point for the study-stage benchmark problem.
#include "simtune/plugin.hpp"

#include "study_stage_problem.hpp"

SIMTUNE_REGISTER_PROBLEM(simtune::problems_study::StudyStageProblem, "study_stage", "1.0.0",
                         "one joint of a spec's tune stage, calibrated as the study does it");
SIMTUNE_PLUGIN_LIBRARY("problems_study")
