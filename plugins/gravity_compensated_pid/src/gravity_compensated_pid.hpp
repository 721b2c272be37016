#pragma once
// `gravity_compensated_pid`: one PID per owned joint (the shared law of libs/pid_law) plus the
// feed-forward of the controller's own robot model (libs/robot_model) at the measured joint angles:
//   u_j = PID_j(e_j) + g^_j(q)  [+ b^_j(q, qd; base)]
// g^ the torque that holds the arm against gravity, b^ the torque the IMU-measured base motion
// induces (option base_feed_forward). The feed-forward enters the law before its saturation, so
// anti-windup sees the whole output. Gains kp, ki, kd are absolute or, with `relative: true`,
// multiples of the seeded init.* gains (a tune stage writes the replaced PID's gains there).
#include <memory>
#include <string>
#include <vector>

#include "model_parameters.hpp"
#include "pid_law.hpp"
#include "robot_model.hpp"
#include "simtune/controller.hpp"
#include "simtune/parameters.hpp"

namespace simtune::gravity_compensated_pid {

class GravityCompensatedPid final : public Controller, public ExposesLinearGains {
 public:
  static Schema schema();
  explicit GravityCompensatedPid(const Parameters& params);

  void bind(const PlantInfo& info, std::span<const std::size_t> channels) override;
  void reset() override;
  void update(const Observation& obs, std::span<double> effort) override;

  [[nodiscard]] std::vector<std::string> telemetry_names() const override;
  void telemetry(std::span<double> out) const override;

  [[nodiscard]] const ExposesLinearGains* linear_gains_source() const override { return this; }
  [[nodiscard]] std::optional<LinearGains> linear_gains(const std::string& channel) const override;

 private:
  Parameters params_;
  std::unique_ptr<robot_model::RobotModel> model_;
  robot_model::JointMap map_;
  robot_model::ImuBaseMotion imu_;
  bool base_feed_forward_ = false;
  std::vector<std::size_t> channels_;
  std::vector<std::string> names_;
  std::vector<LinearGains> gains_;
  std::vector<pid_law::PidLaw> laws_;
  std::vector<pid_law::LawTerms> terms_;
  std::vector<double> q_, qd_, feed_forward_;  // per model joint; g^ [+ b^]
};

}  // namespace simtune::gravity_compensated_pid
