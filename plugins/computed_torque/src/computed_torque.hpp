#pragma once
// `computed_torque`: the classic model-based tracking law on the controller's own robot model
// (libs/robot_model), for every owned joint j of the model's joints k:
//   v_k = qdd_ref_k + Kd_k (qd_ref_k - qd_k) + Kp_k (q_ref_k - q_k) + Ki_k * int(q_ref_k - q_k)
//         (v_k = qdd_ref_k for joints another controller owns)
//   tau = (M^(q) + diag(I_r^)) v + c^(q, qd) + g^(q) + friction^(qd) [+ b^(q, qd; base)]
// with the gains per joint or from a natural frequency w and damping z (Kp = w^2, Kd = 2 z w,
// Ki = integral_factor * w^3), b^ the torques the IMU-measured base motion induces (option
// base_feed_forward), q, qd the measured joint state (all joints) and tau saturated at the joint's
// effort limit (the integral is frozen while the output saturates). docs/controllers.md.
#include <memory>
#include <string>
#include <vector>

#include "model_parameters.hpp"
#include "robot_model.hpp"
#include "simtune/controller.hpp"
#include "simtune/parameters.hpp"

namespace simtune::computed_torque {

class ComputedTorque final : public Controller {
 public:
  static Schema schema();
  explicit ComputedTorque(const Parameters& params);

  void bind(const PlantInfo& info, std::span<const std::size_t> channels) override;
  void reset() override;
  void update(const Observation& obs, std::span<double> effort) override;

  [[nodiscard]] std::vector<std::string> telemetry_names() const override;
  void telemetry(std::span<double> out) const override;

 private:
  Parameters params_;
  std::unique_ptr<robot_model::RobotModel> model_;
  robot_model::JointMap map_;
  robot_model::ImuBaseMotion imu_;
  bool base_feed_forward_ = false;
  std::vector<std::size_t> channels_;
  std::vector<std::string> names_;
  std::vector<double> kp_, ki_, kd_, limit_;  // per owned channel
  double period_ = 1e-3;
  double velocity_filter_ = 0;  // [s]
  // Per model joint: measured q, filtered qd, commanded acceleration, torque.
  std::vector<double> q_, qd_, v_, tau_;
  std::vector<double> integral_, error_;  // per owned channel
  bool first_ = true;
};

}  // namespace simtune::computed_torque
