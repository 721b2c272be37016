#pragma once
// `dob_pid`: a PID per owned joint (the shared law of libs/pid_law) inside a disturbance observer
// (Ohnishi's DOB). Each joint is taken as a nominal inertia J_n driven by u and a lumped
// disturbance (gravity, coupling, friction, base motion, model error); the observer estimates
//   d^ = Q(s) (u - J_n s qd),   Q(s) = g / (s + g)   (g = bandwidth)
// in the velocity form that needs no second derivative: w = Q(u + g J_n qd), d^ = w - g J_n qd,
// with the previous tick's applied (saturated) u, and cancels it: u = PID(e) + d^ (saturated at
// the effort limit). J_n per joint is `nominal_inertia`, or, when that is empty, the diagonal of
// the controller model's M^(q) + I_r^ at the measured q (libs/robot_model). Discretised exactly
// for a held input: w_k = w_{k-1} + (1 - e^{-g h}) (x_k - w_{k-1}).
#include <memory>
#include <string>
#include <vector>

#include "model_parameters.hpp"
#include "pid_law.hpp"
#include "robot_model.hpp"
#include "simtune/controller.hpp"
#include "simtune/parameters.hpp"

namespace simtune::dob_pid {

class DobPid final : public Controller, public ExposesLinearGains {
 public:
  static Schema schema();
  explicit DobPid(const Parameters& params);

  void bind(const PlantInfo& info, std::span<const std::size_t> channels) override;
  void reset() override;
  void update(const Observation& obs, std::span<double> effort) override;

  [[nodiscard]] std::vector<std::string> telemetry_names() const override;
  void telemetry(std::span<double> out) const override;

  [[nodiscard]] const ExposesLinearGains* linear_gains_source() const override { return this; }
  [[nodiscard]] std::optional<LinearGains> linear_gains(const std::string& channel) const override;

 private:
  Parameters params_;
  std::unique_ptr<robot_model::RobotModel> model_;  // null when nominal_inertia is given
  robot_model::JointMap map_;
  std::vector<std::size_t> channels_;
  std::vector<std::string> names_;
  std::vector<LinearGains> gains_;
  std::vector<pid_law::PidLaw> laws_;
  std::vector<double> bandwidth_, alpha_, given_inertia_, limit_;  // per owned joint
  std::vector<double> w_, previous_u_, estimate_, inertia_, pid_, u_, error_;
  std::vector<double> q_, mass_;  // per model joint: q, the diagonal of M + I_r
  bool first_ = true;
};

}  // namespace simtune::dob_pid
