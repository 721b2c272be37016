// The plugin library: registers each class under its plugin name and defines the manifest that
// the simtune loader reads. Nothing else in a plugin needs to know about the ABI.
#include <simtune/plugin.hpp>

#include "effort_weighted_ise.hpp"
#include "gravity_estimating_pd.hpp"

SIMTUNE_REGISTER_CONTROLLER(example::GravityEstimatingPd, "example.gravity_pd", "1.0.0",
                            "PD with a model-free, on-line gravity torque estimate");
SIMTUNE_REGISTER_OBJECTIVE(example::EffortWeightedIse, "example.effort_weighted_ise", "1.0.0",
                           "ISE plus weighted effort normalised by the effort limits");
SIMTUNE_PLUGIN_LIBRARY("example_plugins")
