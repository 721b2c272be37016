#pragma once
// `pid`: one PID per owned joint, u = kp e + ki int e + kd de/dt (law: ../law/pid_law.hpp), with
// optional Ziegler-Nichols tuning (tuning.method: ziegler_nichols) run by the calibrate stage
// (run_experiment per joint, then conclude).
#include <string>
#include <vector>

#include "pid_law.hpp"
#include "simtune/controller.hpp"
#include "simtune/parameters.hpp"

namespace simtune::pid {

class PidController final : public Controller, public Calibratable, public ExposesLinearGains {
 public:
  static Schema schema();
  explicit PidController(const Parameters& params);

  void bind(const PlantInfo& info, std::span<const std::size_t> channels) override;
  void reset() override;
  void update(const Observation& obs, std::span<double> effort) override;

  [[nodiscard]] std::vector<std::string> telemetry_names() const override;
  void telemetry(std::span<double> out) const override;

  [[nodiscard]] Calibratable* calibratable() override { return this; }
  [[nodiscard]] const ExposesLinearGains* linear_gains_source() const override { return this; }

  [[nodiscard]] bool needs_calibration() const override;
  // One Ziegler-Nichols experiment per owned joint (ZieglerNicholsTuner).
  [[nodiscard]] std::size_t experiment_count() const override { return channels_.size(); }
  nlohmann::json run_experiment(std::size_t index, Experiment& experiment) override;
  Calibration conclude(std::span<const nlohmann::json> results) override;

  [[nodiscard]] std::optional<LinearGains> linear_gains(const std::string& channel) const override;
  [[nodiscard]] const Parameters& parameters() const { return params_; }

 private:
  Parameters params_;
  PlantInfo info_;
  std::vector<std::size_t> channels_;
  std::vector<std::string> names_;
  std::vector<LinearGains> gains_;
  std::vector<pid_law::PidLaw> laws_;
  std::vector<pid_law::LawTerms> terms_;
  bool bound_ = false;
};

}  // namespace simtune::pid
