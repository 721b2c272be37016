#pragma once
// Joint drives: effort saturation, zero-order hold of the command over one control period, a
// first-order torque lag, and joint friction (viscous + smoothed Coulomb). The lag is integrated
// exactly: with the command u held from the tick start t0, the applied torque is
//   tau(t) = u + (tau(t0) - u) * exp(-(t - t0) / lag),
// so it needs no extra integrator state and is exact at any integrator stage.
// (C++17-clean: it is included by the Simbody translation units, see simbody_simulation.hpp.)
#include <cmath>
#include <vector>

namespace simtune::mobile_manipulator {

class ActuatorModel {
 public:
  struct Config {
    std::vector<double> effort_limit;  // [N*m] per joint, > 0
    double lag = 0;                    // [s]; 0 = the torque follows the command instantly
    std::vector<double> viscous;       // [N*m*s/rad] per joint
    std::vector<double> coulomb;       // [N*m] per joint
    double smoothing_velocity = 0.01;  // [rad/s]; Coulomb friction = coulomb * tanh(qd / this)
  };

  ActuatorModel() = default;
  explicit ActuatorModel(Config config);

  // Starts a tick at time t0 with these (already finite) efforts: saturates them and remembers
  // the torque reached so far as the lag's initial value. No allocation.
  // `effort` has size() values.
  void begin_tick(double t0, const double* effort);
  void reset();

  [[nodiscard]] double torque(std::size_t joint, double t) const {
    if (lag_rate_ == 0.0) return command_[joint];
    const double decay = std::exp(-(t - tick_start_) * lag_rate_);
    return command_[joint] + (torque_at_start_[joint] - command_[joint]) * decay;
  }
  [[nodiscard]] double friction(std::size_t joint, double qd) const {
    const double coulomb = config_.coulomb[joint];
    const double smooth =
        coulomb == 0.0 ? 0.0 : coulomb * std::tanh(qd / config_.smoothing_velocity);
    return config_.viscous[joint] * qd + smooth;
  }
  [[nodiscard]] std::size_t size() const { return command_.size(); }
  [[nodiscard]] const Config& config() const { return config_; }
  [[nodiscard]] double command(std::size_t joint) const { return command_[joint]; }

 private:
  Config config_;
  double lag_rate_ = 0;  // 1 / lag [1/s]
  double tick_start_ = 0;
  std::vector<double> command_;          // saturated effort held this tick [N*m]
  std::vector<double> torque_at_start_;  // applied torque at the tick start [N*m]
};

}  // namespace simtune::mobile_manipulator
