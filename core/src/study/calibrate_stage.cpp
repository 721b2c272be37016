// The calibrate stage: every member of the named sets that needs calibration (e.g. a PID tuned by
// a Ziegler-Nichols experiment) runs its experiments on fresh plants; the calibrated parameters
// replace the member's, journaled so that a resumed run does not repeat them.
#include <iostream>
#include <memory>

#include "params/params_json.hpp"
#include "study/seeds.hpp"
#include "study/stages.hpp"
#include "study/study.hpp"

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
  StepStatus step(std::span<const double> effort) override { return inner_->step(effort); }
  nlohmann::json episode_stats() const override { return inner_->episode_stats(); }
  bool refine_numerics(int factor) override { return inner_->refine_numerics(factor); }

 private:
  Instance<Plant> inner_;
  std::int64_t* episodes_;
};

class StudyExperiment final : public Experiment {
 public:
  StudyExperiment(const TrialFactory& factory, std::uint64_t seed)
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

// Runs member m's calibration, or takes it from the journal: {parameters, report, episodes,
// wall_seconds}, or {failed, error, episodes, wall_seconds} when it failed.
nlohmann::json calibration_of(const StageContext& ctx, StudyState& state,
                              const std::string& set_name, std::size_t m,
                              const ResolvedController& member) {
  const auto index = static_cast<std::int64_t>(ctx.index);
  const std::string who = set_name + "[" + std::to_string(m) + "]";
  if (auto saved = ctx.journal.find_calibration(index, set_name, static_cast<std::int64_t>(m))) {
    // Counted as if run: a resumed run's summary says what an uninterrupted one says.
    state.calibration_episodes += saved->value("episodes", std::int64_t{0});
    ctx.progress(ctx.tag() + " " + who + " " + member.record->name + ": from the journal", true);
    return *saved;
  }
  ctx.progress(ctx.tag() + " " + who + " " + member.record->name + " ...", true);
  const auto t0 = Clock::now();
  Calibration cal;
  std::string failure;
  std::int64_t episodes = 0;
  try {
    cal = calibrate_controller(ctx.factory, member,
                               calibration_seed(ctx.spec, ctx.index, set_name, m), &episodes);
  } catch (const std::exception& e) {
    failure = e.what();
  } catch (...) {
    failure = "it threw an exception not derived from std::exception";
  }
  state.calibration_episodes += episodes;
  nlohmann::json result;
  if (!failure.empty()) {
    // Journaled as well: the failure and its episode count stay with the run, and a --resume
    // reports the same failure instead of repeating the experiments.
    result = {
        {"failed", true},
        {"error", "calibration of " + who + " (" + member.record->name + ") failed: " + failure},
        {"episodes", episodes},
        {"wall_seconds", seconds_since(t0)}};
  } else {
    result = {{"parameters", to_json(cal.parameters)},
              {"report", cal.report},
              {"episodes", episodes},
              {"wall_seconds", seconds_since(t0)}};
  }
  ctx.journal.record_calibration(index, set_name, static_cast<std::int64_t>(m), result);
  return result;
}

}  // namespace

Calibration calibrate_controller(const TrialFactory& factory, const ResolvedController& member,
                                 std::uint64_t seed, std::int64_t* episodes) {
  auto controller = factory.registry().create<Controller>(*member.record, member.params);
  controller->bind(factory.plant_info(), member.channels);
  StudyExperiment experiment(factory, seed);
  // Counted also when the calibration throws: a failed one says how many episodes it ran.
  struct Count {
    const StudyExperiment& experiment;
    std::int64_t* out;
    ~Count() {
      if (out) *out = experiment.episodes();
    }
  } count{experiment, episodes};
  Calibratable* calibration = controller->calibratable();
  if (!calibration)
    throw RuntimeFailure("controller '" + member.record->name + "' cannot calibrate itself");
  return calibration->calibrate(experiment);
}

std::uint64_t calibration_seed(const Spec& spec, std::size_t stage_index,
                               const std::string& set_name, std::size_t member) {
  return derive_seed(spec.seed, {stage_index, hash_name(set_name), member});
}

CalibrateStageSummary run_calibrate_stage(const StageContext& ctx, StudyState& state) {
  CalibrateStageSummary out;
  out.controllers = ctx.stage.as<CalibrateStageSpec>().sets;
  const PlantInfo& info = ctx.factory.plant_info();
  for (const auto& name : ctx.stage.as<CalibrateStageSpec>().sets) {
    ResolvedSet& set = state.sets.at(name);
    std::vector<CalibrationSummary>& set_reports = out.results[name];
    for (std::size_t m = 0; m < set.members.size(); ++m) {
      auto& member = set.members[m];
      auto controller = ctx.registry.create<Controller>(*member.record, member.params);
      controller->bind(info, member.channels);
      if (!wants_calibration(*controller)) continue;
      const nlohmann::json result = calibration_of(ctx, state, name, m, member);
      if (result.value("failed", false))
        throw RuntimeFailure(result.value("error", std::string("calibration failed")) + " (after " +
                             std::to_string(result.value("episodes", std::int64_t{0})) +
                             " calibration episodes)");
      if (result.at("report").is_object() && result.at("report").contains("warnings"))
        for (const auto& w : result.at("report").at("warnings"))
          std::cerr << "warning: " << (w.is_string() ? w.get<std::string>() : w.dump()) << '\n';
      member.params = parameters_from_json(result.at("parameters"), member.record->schema,
                                           "calibration of " + name);
      member.calibration = result.at("report");
      if (result.at("report").is_object() && result.at("report").contains("summary"))
        ctx.progress("  " + result.at("report").at("summary").dump(), true);
      set_reports.push_back({m, member.record->name, result.at("report"), result.at("parameters"),
                             result.value("episodes", std::int64_t{0}),
                             result.value("wall_seconds", 0.0)});
    }
  }
  return out;
}

}  // namespace simtune
