#include "simtune/plugin.hpp"

#include "dob_pid.hpp"

SIMTUNE_REGISTER_CONTROLLER(simtune::dob_pid::DobPid, "dob_pid", "1.0.0",
                            "One PID per joint inside a disturbance observer (nominal inertia from "
                            "the controller's model or given, first-order Q-filter)");
SIMTUNE_PLUGIN_LIBRARY("dob_pid")
