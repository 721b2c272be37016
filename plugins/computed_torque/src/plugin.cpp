#include "simtune/plugin.hpp"

#include "computed_torque.hpp"

SIMTUNE_REGISTER_CONTROLLER(simtune::computed_torque::ComputedTorque, "computed_torque", "1.0.0",
                            "Computed-torque tracking on the controller's own robot model, with "
                            "an optional feed-forward of the IMU-measured base motion");
SIMTUNE_PLUGIN_LIBRARY("computed_torque")
