#pragma once
// A controller's own model of the robot arm on its moving base: what the controller *believes*
// the robot is (a URDF it is given, a payload, a scale on the link masses, rotor inertia,
// friction), which may differ from the plant's truth. Built on Simbody from the same URDF reader
// and multibody construction as the plant, so that with the plant's URDF and parameters it
// computes exactly the plant's equations of motion:
//
//   tau = (M(q) + diag(I_r)) q'' + c(q, q') + g(q) + b(q, q'; base) + friction(q')
//
// with M the rigid arm block of the mass matrix, c the Coriolis/centrifugal torques, g the
// torques that hold the arm against gravity, and b the torques that the base's motion induces
// (its linear acceleration and its angular rate and acceleration, in the base frame: the arm's
// dynamics in the accelerating, turning base frame). The base is planar (x, y, yaw).
//
// This header includes no Simbody (its headers are not C++20-clean: docs/architecture.md), so
// controllers compiled as C++20 can use it, and it is C++17 itself (hence pointers, not spans:
// every array has dof() entries, a matrix dof() x dof(), row-major). All per-tick calls are
// allocation-free.
#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace simtune::robot_model {

// What the controller believes. Defaults: the plant's defaults (docs/plant.md).
struct ModelBelief {
  std::string urdf;                                      // path of the URDF the controller is given
  std::string payload_link = "payload";                  // "" = use the URDF's links as written
  double payload_mass = 3.5;                             // [kg]
  std::array<double, 3> payload_com{0.0, 0.0, 0.12};     // [m] in the payload link frame
  std::array<double, 3> payload_size{0.08, 0.22, 0.25};  // [m] solid box (inertia)
  double link_mass_scale = 1.0;            // multiplies every other link's mass and inertia
  std::vector<double> rotor_inertia{0.1};  // [kg*m^2] per joint or one for all
  std::vector<double> viscous{0.0};        // [N*m*s/rad] per joint or one for all; 0 = unmodelled
  std::vector<double> coulomb{0.0};        // [N*m]
  double smoothing_velocity = 0.01;        // [rad/s] coulomb * tanh(qd / this)
  double gravity = 9.80665;                // [m/s^2] along -z
  bool merge_fixed_joints = true;
};

// The planar base's motion as a base-mounted IMU gives it: the horizontal acceleration of the base
// origin (not the specific force) and the angular rate and acceleration about z, in the base frame.
struct BaseMotion {
  double ax = 0, ay = 0;        // [m/s^2]
  double yaw_rate = 0;          // [rad/s]
  double yaw_acceleration = 0;  // [rad/s^2]
};

class RobotModel {
 public:
  // Throws simtune::ParameterError naming the key ("model", "payload.link", ...) on bad input.
  explicit RobotModel(const ModelBelief& belief);
  ~RobotModel();
  RobotModel(const RobotModel&) = delete;
  RobotModel& operator=(const RobotModel&) = delete;

  [[nodiscard]] std::size_t dof() const;
  [[nodiscard]] const std::vector<std::string>& joint_names() const;  // URDF order (channels)
  [[nodiscard]] const std::vector<double>& rotor_inertia() const;

  // M(q) + diag(I_r), row-major dof x dof (`with_rotor` false: M(q) alone).
  void mass_matrix(const double* q, double* out, bool with_rotor = true);
  // g(q): the torques that hold the arm still at q on a base at rest.
  void gravity(const double* q, double* out);
  // c(q, q'): Coriolis and centrifugal torques on a base at rest, no gravity.
  void coriolis(const double* q, const double* qd, double* out);
  // b(q, q'; base): the torques the base's motion induces, no gravity (zero on a base at rest).
  void base_torques(const double* q, const double* qd, const BaseMotion& base, double* out);
  // g(q) + b(q, q'; base) in two passes (gravity() and base_torques() take three).
  void gravity_plus_base_torques(const double* q, const double* qd, const BaseMotion& base,
                                 double* out);
  // The diagonal of M(q) + diag(I_r) (`with_rotor` false: of M(q)), without the whole matrix.
  void mass_matrix_diagonal(const double* q, double* out, bool with_rotor = true);
  // The modelled friction torque at q' (0 when unmodelled).
  void friction(const double* qd, double* out) const;
  // The whole right-hand side: (M + diag(I_r)) q'' + c + g + b + friction. One Simbody pass.
  void inverse_dynamics(const double* q, const double* qd, const double* qdd,
                        const BaseMotion& base, double* out);
  // The same with chosen terms: gravity on/off, base motion on/off, friction on/off.
  struct Terms {
    bool gravity = true;
    bool base = true;
    bool friction = true;
  };
  void inverse_dynamics(const double* q, const double* qd, const double* qdd,
                        const BaseMotion& base, const Terms& terms, double* out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace simtune::robot_model
