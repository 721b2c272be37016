#pragma once
// lti.process: a linear process (transfer function, state space or an Astrom-Hagglund benchmark
// preset) with input dead time, actuator saturation and lag, measurement delay and noise, and a
// reference schedule (set-point step, load step), integrated by CVODE between control ticks.
#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "simtune/parameters.hpp"
#include "simtune/plant.hpp"
#include "state_space.hpp"
#include "zoh_stepper.hpp"

namespace simtune::lti_process {

class LtiProcess final : public Plant {
 public:
  static Schema schema();
  explicit LtiProcess(const Parameters& params);

  [[nodiscard]] const PlantInfo& info() const override { return info_; }
  void reset(std::uint64_t seed) override;
  void observe(Observation& out) const override;
  void observe_truth(std::span<double> out) const override;
  StepStatus step(std::span<const double> effort) override;
  [[nodiscard]] nlohmann::json episode_stats() const override;
  // CVODE's tolerances factor^5 tighter (floored at 1e-15 and 1e-20); false for exact_zoh, which
  // has no numerical error to refine.
  bool refine_numerics(int factor) override;

  // The process model without delays, lag and saturation (for tests and reports).
  [[nodiscard]] const StateSpace& process() const { return process_; }
  [[nodiscard]] const std::string& formula() const { return formula_; }
  [[nodiscard]] const std::vector<int>& input_delay_ticks() const { return delay_ticks_; }

 private:
  [[nodiscard]] double reference(std::size_t channel, double t) const;
  void record_measurement();

  PlantInfo info_;
  StateSpace process_;
  std::string formula_;
  // The augmented system (actuator lag states first, then the process), input w = [u; load].
  Eigen::MatrixXd a_, b_, c_, d_;
  std::unique_ptr<ZohStepper> stepper_;
  std::string method_;
  double rtol_ = 0, atol_ = 0;

  std::size_t channels_ = 0;
  double period_ = 0;
  std::vector<double> effort_limit_, noise_std_;
  std::vector<double> reference_initial_, reference_step_, load_size_;
  double reference_step_time_ = 0, load_time_ = 0, divergence_bound_ = 0;
  std::vector<int> delay_ticks_;  // per input
  int sensor_delay_ = 0;

  // State.
  Eigen::VectorXd x_, state_rate_, w_, y_true_, y_rate_;
  std::vector<std::vector<double>> input_delay_;   // ring buffers per input
  std::vector<double> measured_ring_, rate_ring_;  // (sensor_delay_ + 1) x channels
  std::int64_t tick_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::int64_t steps_at_reset_ = 0, evaluations_at_reset_ = 0;
};

}  // namespace simtune::lti_process
