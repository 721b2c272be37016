#pragma once
// What the controller measures: joint positions delayed by a whole number of control ticks,
// quantised to the encoder resolution and with seeded Gaussian noise; velocities either from the
// backward difference of successive measured positions (what a drive without a tachometer does)
// or the true velocity with the same delay.
#include <cstdint>
#include <random>
#include <span>
#include <vector>

namespace simtune::mobile_manipulator {

enum class VelocitySource { kDifference, kTrue };

class SensorModel {
 public:
  struct Config {
    std::size_t channels = 0;
    std::size_t delay_ticks = 1;  // [ticks]
    double quantisation = 0;      // [rad]; 0 = none
    double noise_std = 0;         // [rad]
    VelocitySource velocity = VelocitySource::kDifference;
    double period = 1e-3;  // [s], control period
  };

  SensorModel() = default;
  explicit SensorModel(Config config);

  // Starts an episode at rest-or-not state (q, qd): fills the delay line with it. May allocate.
  void reset(std::uint64_t seed, std::span<const double> q, std::span<const double> qd);
  // Records the true state at a tick boundary and updates the measurement. No allocation.
  void sample(std::span<const double> q, std::span<const double> qd);

  [[nodiscard]] const std::vector<double>& q() const { return measured_q_; }
  [[nodiscard]] const std::vector<double>& qd() const { return measured_qd_; }

 private:
  void measure();
  Config config_;
  std::vector<double> history_q_, history_qd_;  // ring of delay_ticks + 1 samples
  std::size_t head_ = 0;                        // slot of the newest sample
  std::vector<double> measured_q_, measured_qd_, previous_q_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

}  // namespace simtune::mobile_manipulator
