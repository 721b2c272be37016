#pragma once
// The Simbody side of the plant behind a header that includes no Simbody: Debian's Simbody 3.7
// headers do not compile as C++20 (its index types compare through an implicit int conversion,
// which C++20's reversed operator== candidates make ambiguous), so the translation units that
// include Simbody are compiled as C++17 and everything else talks to them through this class.
// This header and the ones it includes must stay C++17-clean.
//
// Equations of motion. The base's planar motion is prescribed (q, q', q'' from the trajectory);
// the arm's joint accelerations solve
//   (M_aa(q) + diag(I_r)) q''_a = tau(t) - friction(q'_a) - bias_a(t, q, q')
// where M_aa is the arm block of the rigid multibody mass matrix, I_r the drives' reflected rotor
// inertia (the armature: n^2 J of a rotor J behind a gear n, which loads only its own joint), and
// bias_a = M_ab q''_b + C(q, q') - g(q) the residual of inverse dynamics with the arm's
// accelerations zero and the base's prescribed. Both come from Simbody's Position and Velocity
// stages and its composite-body-inertia operator: M_aa by the composite-rigid-body method, the
// bias from the same composite inertias (the base's acceleration and gravity act on the arm as
// rigid fields) and the per-body centrifugal forces of the Velocity stage (simbody_simulation.cpp
// says how). Tests hold M against Simbody's calcM, the bias against its inverse dynamics
// (calcResidualForceIgnoringConstraints), and the trajectory against MuJoCo's
// (bench/plant/test_mujoco_peer.cpp). The rotor's own inertia J on the parent body (I_r / n^2,
// about 1e-5 kg*m^2 for n = 100) is neglected. The state (q_a, q'_a) is integrated by
// Boost.Odeint, fixed-step (aligned with the control ticks, where the input is discontinuous) or
// error-controlled.
#include <Eigen/Geometry>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "actuator_model.hpp"
#include "base_trajectory.hpp"
#include "robot_description.hpp"

namespace simtune::mobile_manipulator {

class SimbodySimulation {
 public:
  struct Settings {
    std::string method = "rk4";  // see simulation_integrator_names()
    int substeps = 1;            // fixed-step methods: integrator steps per advance_to() call
    double accuracy = 1e-6;      // error-controlled methods: relative (and absolute) tolerance
    double gravity = 9.80665;    // [m/s^2] along -z
    std::vector<double> rotor_inertia;  // [kg*m^2] per actuated joint (armature)
    bool merge_fixed_joints = true;     // false: one welded body per link
  };
  enum class Advance { kOk, kFailed };

  // `base` and `actuators` must outlive the simulation. Throws ParameterError for bad settings.
  SimbodySimulation(const RobotDescription& robot, const BaseTrajectory* base,
                    const ActuatorModel* actuators, const Settings& settings);
  ~SimbodySimulation();
  SimbodySimulation(const SimbodySimulation&) = delete;
  SimbodySimulation& operator=(const SimbodySimulation&) = delete;

  // Time 0, joint positions q0 [rad], joint velocities zero. May allocate.
  void reset(const std::vector<double>& q0);
  // Advances from time() to t1 with the drive inputs of the current tick. Never throws; on
  // kFailed `message` holds the reason (truncated to `size`). No allocation.
  Advance advance_to(double t1, char* message, std::size_t size);

  // Makes the numerics `factor` (>= 1) times finer: factor times the substeps of a fixed-step
  // method, or a tolerance factor^p tighter for an error-controlled method of order p (about
  // factor times shorter steps), floored at 1e-14. The equations of motion are unchanged.
  void refine(int factor);
  [[nodiscard]] int substeps() const;
  [[nodiscard]] double accuracy() const;

  [[nodiscard]] double time() const;
  void joint_state(std::vector<double>& q, std::vector<double>& qd) const;  // sizes preset
  void link_poses(std::vector<Eigen::Isometry3d>& poses) const;             // size preset
  // Kinetic energy of the rigid bodies and of the rotors (1/2 I_r q'^2) plus gravitational
  // potential energy [J], with the base at rest (for conservation tests).
  [[nodiscard]] double total_energy() const;
  [[nodiscard]] long steps() const;            // integrator steps since reset (accepted)
  [[nodiscard]] long rhs_evaluations() const;  // evaluations of the equations of motion

  // The matrix the integrator solves with at configuration q (base at its start pose):
  // M_aa(q) + diag(I_r), and the rigid block M_aa(q) alone. Row-major, channels x channels.
  [[nodiscard]] std::vector<double> drive_mass_matrix(const std::vector<double>& q) const;
  [[nodiscard]] std::vector<double> rigid_mass_matrix(const std::vector<double>& q) const;
  // The arm's bias M_ab q''_b + C(q, q') - g(q) [N*m] at (q, q') with the base's motion at time
  // t: as the equations of motion compute it or, with `inverse_dynamics`, from Simbody's
  // calcResidualForceIgnoringConstraints. For tests.
  [[nodiscard]] std::vector<double> arm_bias(const std::vector<double>& q,
                                             const std::vector<double>& qd, double t,
                                             bool inverse_dynamics) const;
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

// Names accepted by Settings::method, the default first.
const std::vector<std::string>& simulation_integrator_names();
// True for the error-controlled methods (they use `accuracy`, not `substeps`).
bool simulation_integrator_is_adaptive(const std::string& method);

}  // namespace simtune::mobile_manipulator
