#include "simtune/plugin.hpp"

#include "nonlinear_pid.hpp"

SIMTUNE_REGISTER_CONTROLLER(simtune::nonlinear_pid::NonlinearPid, "nonlinear_pid", "1.0.0",
                            "Nonlinear adaptive PID: Kp(e) = kp_max - (kp_max - kp_min) "
                            "sech(tau_p e), Kd(e) = kd_max exp(-tau_d e^2), Ki constant");
SIMTUNE_PLUGIN_LIBRARY("nonlinear_pid")
