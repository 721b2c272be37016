#pragma once
// The Simbody plant's control tick with MuJoCo in place of Simbody, for bench_plant's side-by-side
// measurement: the same scenario, drives (saturation, zero-order hold, exact first-order torque
// lag, viscous and smoothed Coulomb friction), encoder (delay, quantisation, noise, differenced
// velocity), IMU and clearance monitor, copied from a constructed MobileManipulatorPlant, and the
// same Boost.Odeint RK4 at `integrator.substeps` steps per tick; only the equations of motion are
// evaluated by MujocoArm. Supports the plant's fixed-step rk4 and `reference_mode: scenario`.
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include "mobile_manipulator_plant.hpp"
#include "mujoco_arm.hpp"
#include "simtune/parameters.hpp"

namespace simtune::mobile_manipulator {

class MujocoPeerPlant {
 public:
  // `params`: the complete parameters `plant` was built from. Throws ParameterError for a setting
  // the peer does not model.
  MujocoPeerPlant(const MobileManipulatorPlant& plant, const Parameters& params);

  [[nodiscard]] const PlantInfo& info() const { return info_; }
  void reset(std::uint64_t seed);
  void observe(Observation& out) const;
  StepStatus step(std::span<const double> effort);  // no allocation
  [[nodiscard]] const std::vector<double>& true_positions() const { return q_; }
  // steps, rhs_evaluations and, with the monitor on, min_clearance_m (as the plant's keys).
  [[nodiscard]] nlohmann::json episode_stats() const;
  [[nodiscard]] const MujocoArm& arm() const { return arm_; }

 private:
  void derivative(const std::vector<double>& x, std::vector<double>& dxdt, double t);

  PlantInfo info_;
  Scenario scenario_;
  ActuatorModel actuators_;
  SensorModel sensor_;
  ImuModel imu_;
  MujocoArm arm_;
  std::unique_ptr<CollisionMonitor> collisions_;
  std::size_t collision_every_ = 0;
  double period_ = 1e-3;
  int substeps_ = 1;
  double limit_margin_ = 0.5;

  boost::numeric::odeint::runge_kutta4<std::vector<double>> rk4_;
  std::vector<double> x_;  // [q_a, q'_a]
  std::vector<double> q_, qd_, joint_force_, qdd_;
  std::vector<Eigen::Isometry3d> link_poses_;
  std::uint64_t tick_ = 0;
  long steps_ = 0, evaluations_ = 0;
  bool singular_ = false;
  StepStatus failure_{};
};

}  // namespace simtune::mobile_manipulator
