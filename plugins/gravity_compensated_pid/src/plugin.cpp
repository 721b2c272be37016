#include "simtune/plugin.hpp"

#include "gravity_compensated_pid.hpp"

SIMTUNE_REGISTER_CONTROLLER(simtune::gravity_compensated_pid::GravityCompensatedPid,
                            "gravity_compensated_pid", "1.0.0",
                            "One PID per joint plus the controller model's gravity torque, with "
                            "an optional feed-forward of the IMU-measured base motion");
SIMTUNE_PLUGIN_LIBRARY("gravity_compensated_pid")
