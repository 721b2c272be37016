#pragma once
// The Simbody side of the plant behind a header that includes no Simbody: Debian's Simbody 3.7
// headers do not compile as C++20 (its index types compare through an implicit int conversion,
// which C++20's reversed operator== candidates make ambiguous), so the translation units that
// include Simbody are compiled as C++17 and everything else talks to them through this class.
// This header and the ones it includes must stay C++17-clean.
#include <Eigen/Geometry>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "actuator_model.hpp"
#include "base_trajectory.hpp"
#include "robot_description.hpp"

namespace simtune::mobile_manipulator {

class MultibodyModel;

class SimbodySimulation {
 public:
  struct Settings {
    std::string method = "rk_merson";  // see integrator_names()
    double accuracy = 1e-6;
    double fixed_step = 0;              // [s]; 0 = error-controlled
    double gravity = 9.80665;           // [m/s^2] along -z
    std::vector<double> rotor_inertia;  // [kg*m^2] per actuated joint
    bool merge_fixed_joints = true;     // false: one welded body per link
  };
  enum class Advance { kOk, kNoProgress, kEnded, kFailed };

  // `base` and `actuators` must outlive the simulation. Throws ParameterError for bad settings.
  SimbodySimulation(const RobotDescription& robot, const BaseTrajectory* base,
                    const ActuatorModel* actuators, const Settings& settings);
  ~SimbodySimulation();
  SimbodySimulation(const SimbodySimulation&) = delete;
  SimbodySimulation& operator=(const SimbodySimulation&) = delete;

  // Time 0, joint positions q0 [rad], joint velocities zero. May allocate.
  void reset(const std::vector<double>& q0);
  // Advances to t1 after the drive inputs changed. Never throws; on kFailed `message` holds the
  // integrator's reason (truncated to `size`). No allocation on success.
  Advance advance_to(double t1, char* message, std::size_t size);

  [[nodiscard]] double time() const;
  void joint_state(std::vector<double>& q, std::vector<double>& qd) const;  // sizes preset
  void link_poses(std::vector<Eigen::Isometry3d>& poses) const;             // size preset
  [[nodiscard]] double total_energy() const;  // kinetic + gravitational potential [J]
  [[nodiscard]] long steps() const;           // integrator steps since reset
  [[nodiscard]] long realizations() const;

  // Torques [N*m] that hold the arm still at q with the base at rest at its start pose (gravity
  // only), from Simbody's inverse dynamics. For validation.
  [[nodiscard]] std::vector<double> holding_torques(const std::vector<double>& q) const;
  // Realises a fresh default state through Stage::Acceleration; returns the number of mobilized
  // bodies including Ground. For the NDEBUG-pitfall test.
  [[nodiscard]] int realize_default_state() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Names accepted by Settings::method, the default first (C++17-clean copy of integrator_choice).
const std::vector<std::string>& simulation_integrator_names();

}  // namespace simtune::mobile_manipulator
