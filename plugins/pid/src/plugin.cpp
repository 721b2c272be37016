#include "simtune/plugin.hpp"

#include "pid_controller.hpp"

SIMTUNE_REGISTER_CONTROLLER(simtune::pid::PidController, "pid", "1.0.0",
                            "One PID per joint with derivative filter, anti-windup and "
                            "Ziegler-Nichols tuning (ultimate gain or relay)");
SIMTUNE_PLUGIN_LIBRARY("pid")
