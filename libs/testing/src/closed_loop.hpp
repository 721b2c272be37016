#pragma once
// Test helpers: run a controller on a plant in closed loop, and hand a calibrating controller
// fresh plants. The core's episode loop is not used on purpose: these
// tests exercise the plugins on their own.
#include <functional>
#include <initializer_list>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "make_parameters.hpp"
#include "simtune/controller.hpp"
#include "simtune/parameters.hpp"
#include "simtune/plant.hpp"

namespace simtune::testing {

// One recorded tick: the observation before the update and the efforts written.
struct Sample {
  double time = 0;
  std::vector<double> q, q_ref, effort, telemetry;
};

// Runs `ticks` control periods from plant.reset(seed); stops early on a failed step.
inline std::vector<Sample> run_closed_loop(Plant& plant, Controller& controller, std::size_t ticks,
                                           std::uint64_t seed = 1,
                                           StepStatus* last_status = nullptr) {
  const auto& info = plant.info();
  std::vector<std::size_t> all(info.channels.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  controller.bind(info, all);
  controller.reset();
  plant.reset(seed);
  Observation obs;
  std::vector<double> effort(all.size(), 0.0);
  std::vector<double> telemetry(controller.telemetry_names().size(), 0.0);
  std::vector<Sample> out;
  out.reserve(ticks);
  for (std::size_t k = 0; k < ticks; ++k) {
    plant.observe(obs);
    controller.update(obs, effort);
    controller.telemetry(telemetry);
    out.push_back({obs.time, obs.q, obs.q_ref, effort, telemetry});
    const StepStatus status = plant.step(effort);
    if (last_status) *last_status = status;
    if (!status.ok()) break;
  }
  return out;
}

// Fresh plants from a factory, as the core's calibration stage would give them.
class FactoryExperiment final : public Experiment {
 public:
  FactoryExperiment(std::function<std::unique_ptr<Plant>()> factory, std::uint64_t seed)
      : factory_(std::move(factory)), seed_(seed) {}
  std::unique_ptr<Plant> make_plant() override {
    ++plants_made_;
    return factory_();
  }
  [[nodiscard]] std::uint64_t seed() const override { return seed_; }
  [[nodiscard]] int plants_made() const { return plants_made_; }

 private:
  std::function<std::unique_ptr<Plant>()> factory_;
  std::uint64_t seed_;
  int plants_made_ = 0;
};

}  // namespace simtune::testing
