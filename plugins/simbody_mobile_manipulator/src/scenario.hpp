#pragma once
// A scenario file (YAML, models/scenarios/*.yaml): the base's prescribed planar motion, each
// joint's reference schedule, the events metrics refer to, and optionally the payload. The file
// format is documented in docs/plant.md ("Scenario files").
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "base_trajectory.hpp"
#include "joint_reference.hpp"
#include "simtune/plant.hpp"

namespace simtune::mobile_manipulator {

// Motion limits the file is checked against. Defaults: the MiR100 simulation's diff-drive limits
// (DFKI-NI/mir_robot, mir_description/config/diffdrive_controller.yaml: 1.0 m/s, 2.0 m/s^2,
// 1.5 rad/s, 2.5 rad/s^2); jerk limits allow 10 ms ramps.
struct MotionLimits {
  double base_speed = 1.0;         // [m/s]
  double base_acceleration = 2.0;  // [m/s^2]
  double base_jerk = 400.0;        // [m/s^3]
  double yaw_rate = 1.5;           // [rad/s]
  double yaw_acceleration = 2.5;   // [rad/s^2]
  double yaw_jerk = 500.0;         // [rad/s^3]
};

struct ScenarioPayload {
  std::optional<double> mass;                 // [kg]
  std::optional<std::array<double, 3>> com;   // [m] in the payload link frame
  std::optional<std::array<double, 3>> size;  // [m] box edges
};

struct Scenario {
  std::string file;
  std::string name;
  std::string description;
  double duration = 0;  // [s]
  MotionLimits limits;
  BaseTrajectory base;
  std::vector<double> initial_pose;    // [rad], one per channel
  std::vector<JointReference> joints;  // one per channel
  std::vector<PlantEvent> events;      // sorted by time
  ScenarioPayload payload;
};

// Reads and checks a scenario for a robot with these channels. Throws simtune::InputError listing
// every problem with file:line:column, the key path, the value found and what is allowed.
Scenario load_scenario(const std::string& path, const std::vector<ChannelInfo>& channels);

}  // namespace simtune::mobile_manipulator
