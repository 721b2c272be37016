// One experiment of a controller's calibration, run like a trial: a fresh instance of the
// controller, bound as the set binds it, runs Calibratable::run_experiment on plants of this
// factory. Wherever the executor runs it (a thread, an isolated child, an MPI rank), it is this
// function, so the experiment's result cannot depend on where it ran.
#include <memory>

#include "trial/trial.hpp"

namespace simtune {

namespace {

// A Plant that owns a plugin instance: lets a calibrating plugin own plants created by another
// library while deletion still runs in the library that created them. Counts its episodes
// (resets), so that a study can say how many episodes a calibration ran.
class OwnedPlant final : public Plant {
 public:
  OwnedPlant(Instance<Plant> inner, std::int64_t* episodes)
      : inner_(std::move(inner)), episodes_(episodes) {}
  const PlantInfo& info() const override { return inner_->info(); }
  void reset(std::uint64_t seed) override {
    ++*episodes_;
    inner_->reset(seed);
  }
  void observe(Observation& out) const override { inner_->observe(out); }
  void observe_truth(std::span<double> out) const override { inner_->observe_truth(out); }
  StepStatus step(std::span<const double> effort) override { return inner_->step(effort); }
  nlohmann::json episode_stats() const override { return inner_->episode_stats(); }
  bool refine_numerics(int factor) override { return inner_->refine_numerics(factor); }

 private:
  Instance<Plant> inner_;
  std::int64_t* episodes_;
};

class FactoryExperiment final : public Experiment {
 public:
  FactoryExperiment(const TrialFactory& factory, std::uint64_t seed)
      : factory_(factory), seed_(seed) {}
  std::unique_ptr<Plant> make_plant() override {
    return std::make_unique<OwnedPlant>(factory_.make_plant(), &episodes_);
  }
  std::uint64_t seed() const override { return seed_; }
  [[nodiscard]] std::int64_t episodes() const { return episodes_; }

 private:
  const TrialFactory& factory_;
  std::uint64_t seed_;
  std::int64_t episodes_ = 0;
};

}  // namespace

TrialResult TrialFactory::run_calibration_experiment(const ResolvedController& member,
                                                     std::size_t index,
                                                     std::uint64_t experiment_seed) const {
  FactoryExperiment experiment(*this, experiment_seed);
  TrialResult r;
  const std::string who = member.record ? member.record->name : std::string("?");
  try {
    if (!member.record) throw RuntimeFailure("no controller to calibrate");
    auto controller = registry_.create<Controller>(*member.record, member.params);
    controller->bind(info_, member.channels);
    Calibratable* calibration = controller->calibratable();
    if (!calibration) throw RuntimeFailure("controller '" + who + "' cannot calibrate itself");
    const std::size_t count = calibration->experiment_count();
    if (index >= count)
      throw RuntimeFailure("controller '" + who + "' has " + std::to_string(count) +
                           " calibration experiment(s), asked for #" + std::to_string(index));
    r.experiment_result = calibration->run_experiment(index, experiment);
    r.outcome = Outcome::success(0.0);
    r.episode.ok = true;
  } catch (const std::exception& e) {
    r = TrialResult::failed(FailureReason::kControllerError, e.what());
  } catch (...) {
    r = TrialResult::failed(FailureReason::kControllerError,
                            "it threw an exception not derived from std::exception");
  }
  r.experiment_episodes = experiment.episodes();
  return r;
}

}  // namespace simtune
