#pragma once
// example.gravity_pd: a joint-space PD controller that learns its own gravity compensation.
//
//   u = kp (q_ref - q) + kd (qd_ref - qd) + g_hat
//
// A PD alone holds a joint against gravity only with a standing error e = tau_g / kp. Instead of a
// model of the robot (masses, centres of mass, the payload), the controller estimates the static
// torque from its own effort: while the joint is nearly still, what the PD still has to push is
// the part of the load the estimate does not yet cover, so
//
//   g_hat <- g_hat + (dt / T) * (kp e + kd de/dt)     while |qd| <= still_velocity
//
// and g_hat converges to tau_g with time constant about T, driving the standing error to zero.
// The estimate freezes while the joint moves fast (dynamics, not gravity, dominate the effort)
// and while the effort saturates (anti-windup), and it is clamped to a fraction of the effort
// limit. It is model-free and per joint: it does not know that gravity depends on the pose, so it
// re-learns after large moves.
#include <cstddef>
#include <optional>
#include <simtune/controller.hpp>
#include <simtune/parameters.hpp>
#include <simtune/plant.hpp>
#include <span>
#include <string>
#include <vector>

namespace example {

class GravityEstimatingPd final : public simtune::Controller, public simtune::ExposesLinearGains {
 public:
  static simtune::Schema schema();
  explicit GravityEstimatingPd(const simtune::Parameters& params);

  // Throws simtune::ParameterError for combinations that depend on the plant: a per-joint list of
  // the wrong length, relative gains without init.kp, an estimate faster than 10 control periods.
  void bind(const simtune::PlantInfo& info, std::span<const std::size_t> channels) override;
  void reset() override;
  void update(const simtune::Observation& obs, std::span<double> effort) override;

  [[nodiscard]] std::vector<std::string> telemetry_names() const override;
  void telemetry(std::span<double> out) const override;

  // With the estimate always adapting, the law is a PID:
  //   u = (kp + kd/T) e + (kp/T) int(e) + kd de/dt,
  // which is what other controllers seeded from this one (`seed_from_baseline`) receive.
  [[nodiscard]] const simtune::ExposesLinearGains* linear_gains_source() const override {
    return this;
  }
  [[nodiscard]] std::optional<simtune::LinearGains> linear_gains(
      const std::string& channel) const override;

  // The current estimate of the joint's static torque, for tests.
  [[nodiscard]] double gravity_estimate(std::size_t owned_index) const {
    return joints_.at(owned_index).estimate;
  }

 private:
  struct Joint {
    std::size_t channel = 0;  // index into the plant's channels
    std::string name;
    double kp = 0;
    double kd = 0;
    double effort_limit = 0;
    double estimate_limit = 0;  // |g_hat| <= this
    double estimate = 0;        // g_hat
  };

  simtune::Parameters params_;  // kept for bind(): per-joint lists need the channel count
  bool estimate_enabled_;
  double time_constant_;
  double still_velocity_;
  double estimate_limit_fraction_;
  bool relative_;
  double gain_ = 0;  // dt / T
  std::vector<Joint> joints_;
};

}  // namespace example
