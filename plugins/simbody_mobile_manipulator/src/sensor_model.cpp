#include "sensor_model.hpp"

#include <cmath>

namespace simtune::mobile_manipulator {

SensorModel::SensorModel(Config config) : config_(config) {
  const std::size_t slots = config_.delay_ticks + 1;
  history_q_.assign(slots * config_.channels, 0.0);
  history_qd_.assign(slots * config_.channels, 0.0);
  measured_q_.assign(config_.channels, 0.0);
  measured_qd_.assign(config_.channels, 0.0);
  previous_q_.assign(config_.channels, 0.0);
}

void SensorModel::reset(std::uint64_t seed, std::span<const double> q, std::span<const double> qd) {
  rng_.seed(seed);
  noise_.reset();
  const std::size_t n = config_.channels;
  for (std::size_t slot = 0; slot <= config_.delay_ticks; ++slot) {
    for (std::size_t j = 0; j < n; ++j) {
      history_q_[slot * n + j] = q[j];
      history_qd_[slot * n + j] = qd[j];
    }
  }
  head_ = 0;
  measure();
  previous_q_ = measured_q_;
  // At the start the difference has no history: report the (delayed) true velocity.
  for (std::size_t j = 0; j < n; ++j) measured_qd_[j] = qd[j];
}

void SensorModel::sample(std::span<const double> q, std::span<const double> qd) {
  const std::size_t n = config_.channels;
  head_ = (head_ + 1) % (config_.delay_ticks + 1);
  for (std::size_t j = 0; j < n; ++j) {
    history_q_[head_ * n + j] = q[j];
    history_qd_[head_ * n + j] = qd[j];
  }
  for (std::size_t j = 0; j < n; ++j) previous_q_[j] = measured_q_[j];
  measure();
  if (config_.velocity == VelocitySource::kDifference) {
    for (std::size_t j = 0; j < n; ++j) {
      measured_qd_[j] = (measured_q_[j] - previous_q_[j]) / config_.period;
    }
  }
}

void SensorModel::measure() {
  const std::size_t n = config_.channels;
  // The oldest slot in the ring is the one after the head: delay_ticks samples ago.
  const std::size_t oldest = (head_ + 1) % (config_.delay_ticks + 1);
  for (std::size_t j = 0; j < n; ++j) {
    double q = history_q_[oldest * n + j];
    if (config_.quantisation > 0) q = config_.quantisation * std::round(q / config_.quantisation);
    if (config_.noise_std > 0) q += config_.noise_std * noise_(rng_);
    measured_q_[j] = q;
    if (config_.velocity == VelocitySource::kTrue) measured_qd_[j] = history_qd_[oldest * n + j];
  }
}

}  // namespace simtune::mobile_manipulator
