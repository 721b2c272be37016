#include "imu_model.hpp"

#include <cmath>

namespace simtune::mobile_manipulator {

ImuModel::ImuModel(const Config& config) : config_(config) {
  if (config_.every_ticks == 0) config_.every_ticks = 1;
}

const std::array<const char*, ImuModel::kSignals>& ImuModel::signal_names() {
  static const std::array<const char*, kSignals> names = {
      "imu.accel_x", "imu.accel_y", "imu.accel_z",        "imu.gyro_x",
      "imu.gyro_y",  "imu.gyro_z",  "imu.angular_accel_z"};
  return names;
}

std::array<double, ImuModel::kSignals> ImuModel::exact(const BaseKinematics& k) const {
  // World-frame acceleration of the base origin into the base frame (rotation by -yaw). The base
  // is planar: no roll or pitch, so gravity is along the base's -z and the gyro reads only z.
  const double c = std::cos(k.pose.yaw), s = std::sin(k.pose.yaw);
  return {c * k.ax + s * k.ay, -s * k.ax + c * k.ay, config_.gravity, 0.0, 0.0,
          k.yaw_rate,          k.yaw_acceleration};
}

void ImuModel::reset(std::uint64_t seed, const BaseKinematics& k) {
  // A stream of its own, so that the IMU's noise does not shift the encoders' (and vice versa).
  rng_.seed(seed ^ 0x9E3779B97F4A7C15ULL);
  noise_.reset();
  history_.assign(config_.delay_ticks + 1, exact(k));
  head_ = 0;
  first_ = true;
  measure();
}

void ImuModel::sample(std::uint64_t tick, const BaseKinematics& k) {
  head_ = (head_ + 1) % history_.size();
  history_[head_] = exact(k);
  if (tick % config_.every_ticks == 0) measure();
}

void ImuModel::measure() {
  const auto& d = history_[(head_ + 1) % history_.size()];  // the oldest: delay_ticks ago
  for (std::size_t a = 0; a < 3; ++a) {
    measured_[a] = d[a] + config_.accel_bias[a] +
                   (config_.accel_noise_std > 0 ? config_.accel_noise_std * noise_(rng_) : 0.0);
    measured_[3 + a] = d[3 + a] + config_.gyro_bias[a] +
                       (config_.gyro_noise_std > 0 ? config_.gyro_noise_std * noise_(rng_) : 0.0);
  }
  if (config_.angular_acceleration == AngularAcceleration::kChannel) {
    measured_[6] =
        d[6] + (config_.angular_accel_noise_std > 0 ? config_.angular_accel_noise_std * noise_(rng_)
                                                    : 0.0);
  } else {
    const double h = config_.period * static_cast<double>(config_.every_ticks);
    measured_[6] = first_ ? 0.0 : (measured_[5] - previous_gyro_z_) / h;
  }
  previous_gyro_z_ = measured_[5];
  first_ = false;
}

}  // namespace simtune::mobile_manipulator
