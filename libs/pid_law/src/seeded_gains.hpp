#pragma once
// Linear PID gains that a tune stage can seed: kp, ki, kd (absolute, or multiples of the seeded
// init.kp, init.ki, init.kd when `relative: true`), shared by the PID-based controllers whose law
// adds a model term (gravity_compensated_pid, dob_pid). With `relative: true` a search range
// `kp: [0.5, 2]` means 0.5-2 x the replaced controller's (e.g. Ziegler-Nichols) kp on each joint.
#include <span>
#include <string>
#include <vector>

#include "simtune/controller.hpp"
#include "simtune/parameters.hpp"

namespace simtune::pid_law {

// Adds kp, ki, kd (tunable, log), init.kp, init.ki, init.kd (seeded_by kp, ki, kd), relative.
void add_seeded_gain_parameters(Schema& schema);
// The absolute gains per owned joint. Throws ParameterError("init.kp" ...) when relative gains
// need a seed that is 0.
std::vector<LinearGains> read_seeded_gains(const Parameters& params,
                                           std::span<const std::string> joint_names);

}  // namespace simtune::pid_law
