#pragma once
// simbody.mobile_manipulator: a robot arm (URDF) on a kinematically prescribed mobile base, with a
// scenario (base motion, joint references, events, payload), realistic drives and sensors, a
// choice of Simbody integrators and an FCL clearance monitor. See docs/plant.md.

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "actuator_model.hpp"
#include "collision_monitor.hpp"
#include "imu_model.hpp"
#include "robot_description.hpp"
#include "scenario.hpp"
#include "sensor_model.hpp"
#include "simbody_simulation.hpp"
#include "simtune/parameters.hpp"
#include "simtune/plant.hpp"

namespace simtune::mobile_manipulator {

enum class ReferenceMode { kScenario, kHold };

class MobileManipulatorPlant final : public Plant {
 public:
  static Schema schema();
  explicit MobileManipulatorPlant(const Parameters& params);
  ~MobileManipulatorPlant() override;
  MobileManipulatorPlant(const MobileManipulatorPlant&) = delete;
  MobileManipulatorPlant& operator=(const MobileManipulatorPlant&) = delete;

  [[nodiscard]] const PlantInfo& info() const override { return info_; }
  void reset(std::uint64_t seed) override;
  void observe(Observation& out) const override;
  void observe_truth(std::span<double> out) const override;
  StepStatus step(std::span<const double> effort) override;
  [[nodiscard]] nlohmann::json episode_stats() const override;
  bool refine_numerics(int factor) override;

  // For tests and benchmarks: the model behind the plant.
  [[nodiscard]] const RobotDescription& robot() const { return robot_; }
  [[nodiscard]] const Scenario& scenario() const { return scenario_; }
  [[nodiscard]] const SimbodySimulation& simulation() const { return *simulation_; }
  // The drive, encoder and IMU models as configured (a peer engine in bench/plant copies them).
  [[nodiscard]] const ActuatorModel& actuators() const { return actuators_; }
  [[nodiscard]] const SensorModel& sensor() const { return sensor_; }
  [[nodiscard]] const ImuModel& imu() const { return imu_; }
  [[nodiscard]] double time() const { return simulation_->time(); }
  [[nodiscard]] double total_energy() const { return simulation_->total_energy(); }
  [[nodiscard]] const std::vector<double>& true_positions() const { return q_true_; }
  [[nodiscard]] const std::vector<double>& true_velocities() const { return qd_true_; }
  [[nodiscard]] double payload_mass() const { return payload_mass_; }
  // False with payload.link "": the URDF's links are used as written, no payload is reported.
  [[nodiscard]] bool has_payload() const { return has_payload_; }

 private:
  StepStatus fail(StepCode code, const char* detail);
  void check_collisions();

  RobotDescription robot_;
  Scenario scenario_;
  PlantInfo info_;
  ReferenceMode reference_mode_ = ReferenceMode::kScenario;
  double payload_mass_ = 0;
  bool has_payload_ = false;
  // The model's own divergence guard (divergence.joint_margin) on the true joint state: the URDF
  // has no end stops, so far past a limit the arm is no longer the modelled one.
  double model_limit_margin_ = 0.5;
  std::string integrator_method_;
  double accuracy_ = 1e-6;
  int substeps_ = 1;

  ActuatorModel actuators_;
  SensorModel sensor_;
  ImuModel imu_;
  std::unique_ptr<SimbodySimulation> simulation_;
  std::unique_ptr<CollisionMonitor> collisions_;
  std::size_t collision_every_ = 0;  // ticks between checks; 0 = off
  bool stop_on_contact_ = false;

  // Episode state.
  std::uint64_t tick_ = 0;
  double period_ = 1e-3;
  std::vector<double> q_true_, qd_true_;
  std::vector<Eigen::Isometry3d> link_poses_;
  double clearance_ = 1e300;
  StepStatus failure_{};
  char detail_[160] = {};
  std::chrono::steady_clock::duration wall_{};
  // Offsets into PlantInfo::extra_names (measured) and truth_names (ground truth).
  std::size_t extra_imu_ = 0;
  std::size_t truth_base_ = 0, truth_payload_ = 0, truth_clearance_ = 0, truth_torque_ = 0,
              truth_q_ = 0, truth_qd_ = 0;
};

}  // namespace simtune::mobile_manipulator
