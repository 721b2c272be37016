#include "computed_torque.hpp"

#include <algorithm>
#include <cmath>

#include "simtune/error.hpp"

namespace simtune::computed_torque {

Schema ComputedTorque::schema() {
  Schema s;
  robot_model::add_model_parameters(s);
  s.choice("gains", "natural_frequency", {"natural_frequency", "explicit"},
           "natural_frequency: Kp = omega^2, Kd = 2 zeta omega, Ki = integral_factor omega^3; "
           "explicit: kp, kd, ki as given");
  s.real_list("omega", std::vector<double>{30.0},
              "closed-loop natural frequency per joint (gains: natural_frequency)")
      .with_unit("rad/s")
      .with_bounds(0.1, 1e4)
      .make_tunable(Scale::kLog);
  s.real_list("zeta", std::vector<double>{1.0}, "closed-loop damping ratio per joint")
      .with_bounds(0.05, 10.0)
      .make_tunable(Scale::kLinear);
  s.real_list("integral_factor", std::vector<double>{0.0},
              "Ki = integral_factor * omega^3 (gains: natural_frequency); 0 = no integral")
      .with_bounds(0.0, 10.0)
      .make_tunable(Scale::kLinear);
  s.real_list("kp", std::vector<double>{900.0}, "position gain per joint (gains: explicit)")
      .with_unit("1/s^2")
      .with_bounds(0.0, 1e8)
      .make_tunable(Scale::kLog);
  s.real_list("kd", std::vector<double>{60.0}, "velocity gain per joint (gains: explicit)")
      .with_unit("1/s")
      .with_bounds(0.0, 1e5)
      .make_tunable(Scale::kLog);
  s.real_list("ki", std::vector<double>{0.0}, "integral gain per joint (gains: explicit)")
      .with_unit("1/s^3")
      .with_bounds(0.0, 1e10)
      .make_tunable(Scale::kLog);
  s.boolean("base_feed_forward", false,
            "add the model's torques for the base motion the plant's IMU measures "
            "(imu.accel_x, imu.accel_y, imu.gyro_z, imu.angular_accel_z)");
  s.real("velocity.time_constant", 0.0,
         "first-order filter on the measured joint velocities used by the law; 0 = none")
      .with_unit("s")
      .with_bounds(0.0, 1.0);
  return s;
}

ComputedTorque::ComputedTorque(const Parameters& params) : params_(params) {
  model_ = std::make_unique<robot_model::RobotModel>(robot_model::read_model_belief(params_));
  base_feed_forward_ = params_.boolean("base_feed_forward");
  velocity_filter_ = params_.real("velocity.time_constant");
}

void ComputedTorque::bind(const PlantInfo& info, std::span<const std::size_t> channels) {
  channels_.assign(channels.begin(), channels.end());
  map_ = robot_model::map_joints(*model_, info, channels, "computed_torque");
  if (base_feed_forward_) imu_.bind(info, "base_feed_forward", "computed_torque");
  const std::size_t n = channels_.size();
  names_.clear();
  for (std::size_t c : channels_) names_.push_back(info.channels[c].name);
  kp_.assign(n, 0.0);
  ki_.assign(n, 0.0);
  kd_.assign(n, 0.0);
  if (params_.string("gains") == "natural_frequency") {
    const auto w = params_.reals_for("omega", n);
    const auto z = params_.reals_for("zeta", n);
    const auto f = params_.reals_for("integral_factor", n);
    for (std::size_t j = 0; j < n; ++j) {
      kp_[j] = w[j] * w[j];
      kd_[j] = 2 * z[j] * w[j];
      ki_[j] = f[j] * w[j] * w[j] * w[j];
    }
  } else {
    kp_ = params_.reals_for("kp", n);
    kd_ = params_.reals_for("kd", n);
    ki_ = params_.reals_for("ki", n);
  }
  limit_.clear();
  for (std::size_t c : channels_) limit_.push_back(info.channels[c].effort_limit);
  period_ = info.control_period;
  const std::size_t m = model_->dof();
  q_.assign(m, 0.0);
  qd_.assign(m, 0.0);
  v_.assign(m, 0.0);
  tau_.assign(m, 0.0);
  integral_.assign(n, 0.0);
  error_.assign(n, 0.0);
}

void ComputedTorque::reset() {
  std::fill(integral_.begin(), integral_.end(), 0.0);
  std::fill(error_.begin(), error_.end(), 0.0);
  std::fill(tau_.begin(), tau_.end(), 0.0);
  first_ = true;
}

void ComputedTorque::update(const Observation& obs, std::span<double> effort) {
  const std::size_t m = model_->dof();
  const double a = velocity_filter_ / (velocity_filter_ + period_);
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t c = map_.channel_of_joint[k];
    q_[k] = obs.q[c];
    qd_[k] = first_ || a == 0 ? obs.qd[c] : a * qd_[k] + (1 - a) * obs.qd[c];
    v_[k] = obs.qdd_ref[c];  // joints of other controllers: their reference acceleration
  }
  first_ = false;
  for (std::size_t j = 0; j < channels_.size(); ++j) {
    const std::size_t k = map_.joint_of_owned[j], c = channels_[j];
    error_[j] = obs.q_ref[c] - q_[k];
    v_[k] += kd_[j] * (obs.qd_ref[c] - qd_[k]) + kp_[j] * error_[j] + ki_[j] * integral_[j];
  }
  const robot_model::BaseMotion base =
      base_feed_forward_ ? imu_.read(obs) : robot_model::BaseMotion{};
  model_->inverse_dynamics(q_.data(), qd_.data(), v_.data(), base, {true, base_feed_forward_, true},
                           tau_.data());
  for (std::size_t j = 0; j < channels_.size(); ++j) {
    const std::size_t k = map_.joint_of_owned[j];
    const double u = std::clamp(tau_[k], -limit_[j], limit_[j]);
    // Conditional integration: no integration while the output saturates in the error's sense.
    const bool saturated = u != tau_[k] && (tau_[k] > 0) == (error_[j] > 0);
    if (ki_[j] != 0 && !saturated) integral_[j] += period_ * error_[j];
    effort[channels_[j]] = u;
  }
}

std::vector<std::string> ComputedTorque::telemetry_names() const {
  std::vector<std::string> names;
  for (const auto& n : names_) {
    names.push_back(n + ".e");
    names.push_back(n + ".v");
    names.push_back(n + ".u");
  }
  return names;
}

void ComputedTorque::telemetry(std::span<double> out) const {
  std::size_t i = 0;
  for (std::size_t j = 0; j < channels_.size(); ++j) {
    const std::size_t k = map_.joint_of_owned[j];
    out[i++] = error_[j];
    out[i++] = v_[k];
    out[i++] = std::clamp(tau_[k], -limit_[j], limit_[j]);
  }
}

}  // namespace simtune::computed_torque
