#pragma once
// The base's inertial measurement unit, as a controller would read it: the specific force
// (acceleration minus gravity: a resting IMU reads +g on z) and the angular rate of the base, both
// in the base frame (x along the heading, z up), and the base's angular acceleration about z,
// either differenced from successive gyro samples or as its own (delayed, noisy) channel. The IMU
// samples at `rate` (held between samples, on whole control ticks), delays by whole ticks and adds
// a constant bias and seeded Gaussian noise per axis. Fed with the base's exact kinematics.
#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "base_trajectory.hpp"

namespace simtune::mobile_manipulator {

enum class AngularAcceleration { kDifference, kChannel };

class ImuModel {
 public:
  static constexpr std::size_t kSignals = 7;  // accel x y z, gyro x y z, angular accel z
  struct Config {
    double period = 1e-3;                // [s] control period
    std::size_t every_ticks = 1;         // ticks between samples (from the IMU rate)
    std::size_t delay_ticks = 0;         // [ticks]
    double gravity = 9.80665;            // [m/s^2] along -z of the world
    double accel_noise_std = 0;          // [m/s^2]
    double gyro_noise_std = 0;           // [rad/s]
    double angular_accel_noise_std = 0;  // [rad/s^2], channel mode only
    std::array<double, 3> accel_bias{};  // [m/s^2]
    std::array<double, 3> gyro_bias{};   // [rad/s]
    AngularAcceleration angular_acceleration = AngularAcceleration::kDifference;
  };

  ImuModel() = default;
  explicit ImuModel(const Config& config);

  // Starts an episode with the base's kinematics at t = 0 (fills the delay line). May allocate.
  void reset(std::uint64_t seed, const BaseKinematics& k);
  // Records the base's kinematics at control tick `tick` (its time). No allocation.
  void sample(std::uint64_t tick, const BaseKinematics& k);
  // The measured signals, in the order of signal_names().
  [[nodiscard]] const std::array<double, kSignals>& measured() const { return measured_; }
  static const std::array<const char*, kSignals>& signal_names();

 private:
  [[nodiscard]] std::array<double, kSignals> exact(const BaseKinematics& k) const;
  void measure();

  Config config_;
  std::vector<std::array<double, kSignals>> history_;  // ring of delay_ticks + 1 exact samples
  std::size_t head_ = 0;
  std::array<double, kSignals> measured_{};
  double previous_gyro_z_ = 0;
  bool first_ = true;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace simtune::mobile_manipulator
