#pragma once
// The plant's equations of motion written out for tests, in the plant's own (world) frame: the
// residual M u' + C - f_gravity of Simbody's inverse dynamics with the base's world pose, velocity
// and acceleration as the plant loads them (SimbodySimulation's derivative), and the arm's q, q',
// q''. With the rotor inertia and friction added this is the torque that produces q'' in the
// plant. C++17 (it includes Simbody); the header is C++17- and C++20-clean.
#include <vector>

#include "base_trajectory.hpp"
#include "robot_description.hpp"

namespace simtune::mobile_manipulator::testing {

std::vector<double> plant_frame_residual(const RobotDescription& robot, double gravity,
                                         const BaseKinematics& base, const std::vector<double>& q,
                                         const std::vector<double>& qd,
                                         const std::vector<double>& qdd);

}  // namespace simtune::mobile_manipulator::testing
