#include "actuator_model.hpp"

#include <algorithm>

namespace simtune::mobile_manipulator {

ActuatorModel::ActuatorModel(Config config)
    : config_(std::move(config)),
      lag_rate_(config_.lag > 0 ? 1.0 / config_.lag : 0.0),
      command_(config_.effort_limit.size(), 0.0),
      torque_at_start_(config_.effort_limit.size(), 0.0) {}

void ActuatorModel::reset() {
  std::fill(command_.begin(), command_.end(), 0.0);
  std::fill(torque_at_start_.begin(), torque_at_start_.end(), 0.0);
  tick_start_ = 0;
}

void ActuatorModel::begin_tick(double t0, const double* effort) {
  for (std::size_t j = 0; j < command_.size(); ++j) {
    torque_at_start_[j] = torque(j, t0);
    const double limit = config_.effort_limit[j];
    command_[j] = std::clamp(effort[j], -limit, limit);
  }
  tick_start_ = t0;
}

}  // namespace simtune::mobile_manipulator
