#pragma once
// Ziegler-Nichols tuning of the `pid` controller: the tuning.* parameters, and the tuner that runs
// one independent experiment per owned joint on fresh plants and turns Ku, Tu into gains.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "simtune/controller.hpp"
#include "simtune/parameters.hpp"
#include "simtune/plant.hpp"
#include "zn_experiment.hpp"

namespace simtune::pid {

void add_tuning_parameters(Schema& schema);

class ZieglerNicholsTuner {
 public:
  ZieglerNicholsTuner(const Parameters& params, const PlantInfo& info,
                      std::span<const std::size_t> channels);
  // The experiment on owned joint j, on its own plants of `experiment` (independent of every
  // other joint's, so that the core may run them at once): {"entry": the joint's report with its
  // Ku, Tu and gains, "warnings": [...]}.
  [[nodiscard]] nlohmann::json run_joint(std::size_t j, Experiment& experiment) const;
  // From every joint's run_joint result, in joint order: the parameters with kp, ki, kd filled
  // and tuning.method = none, and the report.
  [[nodiscard]] Calibration conclude(std::span<const nlohmann::json> results) const;

  // The experiment settings of owned joint j on a plant with `info` (exposed for tests).
  [[nodiscard]] ExperimentConfig config_for(std::size_t j, const PlantInfo& info) const;

 private:
  // Ku, Tu searched again on a plant with finer numerics.
  struct NumericsCheck {
    nlohmann::json report;
    std::string warning;  // empty: within tuning.numerics_tolerance
  };
  NumericsCheck check_numerics(Experiment& experiment, const ExperimentConfig& cfg,
                               const UltimateGainResult& found) const;

  const Parameters& params_;
  PlantInfo info_;
  std::vector<std::size_t> channels_;
};

}  // namespace simtune::pid
