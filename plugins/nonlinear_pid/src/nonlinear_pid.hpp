#pragma once
// `nonlinear_pid`: u = Kp(e) e + Ki int e + Kd(e) de/dt per owned joint (gain_schedule.hpp), with
// the derivative filter, limits and anti-windup of the `pid` law (libs/pid_law).
#include <string>
#include <vector>

#include "gain_schedule.hpp"
#include "pid_law.hpp"
#include "simtune/controller.hpp"
#include "simtune/parameters.hpp"

namespace simtune::nonlinear_pid {

class NonlinearPid final : public Controller, public ExposesLinearGains {
 public:
  static Schema schema();
  explicit NonlinearPid(const Parameters& params);

  void bind(const PlantInfo& info, std::span<const std::size_t> channels) override;
  void reset() override;
  void update(const Observation& obs, std::span<double> effort) override;

  [[nodiscard]] std::vector<std::string> telemetry_names() const override;
  void telemetry(std::span<double> out) const override;

  [[nodiscard]] const ExposesLinearGains* linear_gains_source() const override { return this; }
  // The gains at e = 0: kp_min, ki, kd_max (absolute).
  [[nodiscard]] std::optional<LinearGains> linear_gains(const std::string& channel) const override;

  [[nodiscard]] const std::vector<GainShape>& shapes() const { return shapes_; }

 private:
  struct TickGains {
    double kp = 0, kd = 0;
  };
  Parameters params_;
  std::vector<std::size_t> channels_;
  std::vector<std::string> names_;
  std::vector<GainShape> shapes_;
  std::vector<pid_law::PidLaw> laws_;
  std::vector<pid_law::LawTerms> terms_;
  std::vector<TickGains> tick_gains_;
};

}  // namespace simtune::nonlinear_pid
