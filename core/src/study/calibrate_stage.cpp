// The calibrate stage: every member of the named sets that needs calibration (e.g. a PID tuned by
// a Ziegler-Nichols experiment) runs its experiments on fresh plants; the calibrated parameters
// replace the member's, journaled so that a resumed run does not repeat them. The experiments of
// every member (one per joint for ZN) are independent, so they go to the run's executor in one
// batch: they run at once under --jobs, in isolated children under --isolate and on other ranks
// under MPI, and their results come back by index, so the calibration does not depend on where
// or in which order they ran.
#include <iostream>
#include <memory>

#include "params/params_json.hpp"
#include "study/seeds.hpp"
#include "study/stages.hpp"
#include "study/study.hpp"

namespace simtune {

namespace {

// A member that wants calibration, and where its experiments are in the stage's batch.
struct CalibrationJob {
  std::string set_name;
  std::size_t member = 0;
  std::uint64_t seed = 0;
  std::size_t first_task = 0;
  std::size_t experiments = 0;
  bool from_journal = false;
  nlohmann::json result;  // as journaled: {parameters, report, episodes, wall_seconds} or failed
};

std::string member_label(const std::string& set_name, std::size_t m) {
  return set_name + "[" + std::to_string(m) + "]";
}

// The calibration from its experiments' results (in index order); throws the first failure's
// message.
Calibration conclude_calibration(const TrialFactory& factory, const ResolvedController& member,
                                 std::span<const TrialResult> experiments) {
  std::vector<nlohmann::json> results;
  for (const TrialResult& r : experiments) {
    if (!r.outcome.ok) throw RuntimeFailure(r.outcome.message);
    results.push_back(r.experiment_result);
  }
  auto controller = factory.registry().create<Controller>(*member.record, member.params);
  controller->bind(factory.plant_info(), member.channels);
  Calibratable* calibration = controller->calibratable();
  if (!calibration)
    throw RuntimeFailure("controller '" + member.record->name + "' cannot calibrate itself");
  return calibration->conclude(results);
}

// The journal entry of a calibration: {parameters, report, episodes, wall_seconds}, or {failed,
// error, episodes, wall_seconds} when it failed (journaled as well: the failure and its episode
// count stay with the run, and a --resume reports the same failure instead of repeating the
// experiments).
nlohmann::json calibration_entry(const TrialFactory& factory, const CalibrationJob& job,
                                 const ResolvedController& member,
                                 std::span<const TrialResult> experiments, double wall_seconds) {
  std::int64_t episodes = 0;
  for (const TrialResult& r : experiments) episodes += r.experiment_episodes;
  std::string failure;
  Calibration cal;
  try {
    cal = conclude_calibration(factory, member, experiments);
  } catch (const std::exception& e) {
    failure = e.what();
  } catch (...) {
    failure = "it threw an exception not derived from std::exception";
  }
  if (!failure.empty())
    return {{"failed", true},
            {"error", "calibration of " + member_label(job.set_name, job.member) + " (" +
                          member.record->name + ") failed: " + failure},
            {"episodes", episodes},
            {"wall_seconds", wall_seconds}};
  return {{"parameters", to_json(cal.parameters)},
          {"report", cal.report},
          {"episodes", episodes},
          {"wall_seconds", wall_seconds}};
}

}  // namespace

Calibration calibrate_controller(const TrialFactory& factory, const ResolvedController& member,
                                 std::uint64_t seed, std::int64_t* episodes) {
  auto controller = factory.registry().create<Controller>(*member.record, member.params);
  controller->bind(factory.plant_info(), member.channels);
  Calibratable* calibration = controller->calibratable();
  if (!calibration)
    throw RuntimeFailure("controller '" + member.record->name + "' cannot calibrate itself");
  std::vector<TrialResult> experiments;
  if (episodes) *episodes = 0;
  for (std::size_t i = 0; i < calibration->experiment_count(); ++i) {
    experiments.push_back(factory.run_calibration_experiment(member, i, seed));
    if (episodes) *episodes += experiments.back().experiment_episodes;
    if (!experiments.back().outcome.ok) break;
  }
  return conclude_calibration(factory, member, experiments);
}

std::uint64_t calibration_seed(const Spec& spec, std::size_t stage_index,
                               const std::string& set_name, std::size_t member) {
  return derive_seed(spec.seed, {stage_index, hash_name(set_name), member});
}

CalibrateStageSummary run_calibrate_stage(const StageContext& ctx, StudyState& state) {
  CalibrateStageSummary out;
  out.controllers = ctx.stage.as<CalibrateStageSpec>().sets;
  const PlantInfo& info = ctx.factory.plant_info();
  const auto index = static_cast<std::int64_t>(ctx.index);
  // Which members want calibration, from the journal or as experiments of one batch.
  std::vector<CalibrationJob> jobs;
  std::vector<TrialTask> tasks;
  for (const auto& name : ctx.stage.as<CalibrateStageSpec>().sets) {
    const ResolvedSet& set = state.sets.at(name);
    out.results[name];  // a set with nothing to calibrate is listed too
    for (std::size_t m = 0; m < set.members.size(); ++m) {
      const ResolvedController& member = set.members[m];
      auto controller = ctx.registry.create<Controller>(*member.record, member.params);
      controller->bind(info, member.channels);
      if (!wants_calibration(*controller)) continue;
      CalibrationJob& job = jobs.emplace_back();
      job.set_name = name;
      job.member = m;
      job.seed = calibration_seed(ctx.spec, ctx.index, name, m);
      const std::string who = member_label(name, m) + " " + member.record->name;
      if (auto saved = ctx.journal.find_calibration(index, name, static_cast<std::int64_t>(m))) {
        job.from_journal = true;
        job.result = *saved;
        ctx.progress(ctx.tag() + " " + who + ": from the journal", true);
        continue;
      }
      job.first_task = tasks.size();
      job.experiments = controller->calibratable()->experiment_count();
      for (std::size_t e = 0; e < job.experiments; ++e) {
        TrialTask& task = tasks.emplace_back();
        task.set.name = name;
        task.set.members = {member};
        task.seed = job.seed;
        task.experiment = e;
      }
      ctx.progress(
          ctx.tag() + " " + who + ": " + std::to_string(job.experiments) + " experiment(s) ...",
          true);
    }
  }
  // Every member's wall_seconds is the batch's: their experiments ran together.
  const auto t0 = Clock::now();
  if (!tasks.empty()) ctx.executor.evaluate(tasks);
  const double wall_seconds = seconds_since(t0);
  std::vector<TrialResult> results;
  for (TrialTask& t : tasks) results.push_back(std::move(t.result));
  for (CalibrationJob& job : jobs) {
    if (job.from_journal) continue;
    const ResolvedController& member = state.sets.at(job.set_name).members[job.member];
    job.result = calibration_entry(
        ctx.factory, job, member,
        std::span<const TrialResult>(results).subspan(job.first_task, job.experiments),
        wall_seconds);
    ctx.journal.record_calibration(index, job.set_name, static_cast<std::int64_t>(job.member),
                                   job.result);
  }
  // Counted as if run, also from the journal: a resumed run's summary says what an
  // uninterrupted one says.
  for (const CalibrationJob& job : jobs)
    state.calibration_episodes += job.result.value("episodes", std::int64_t{0});
  for (const CalibrationJob& job : jobs) {
    const std::string& name = job.set_name;
    const nlohmann::json& result = job.result;
    ResolvedController& member = state.sets.at(name).members[job.member];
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
    out.results[name].push_back({job.member, member.record->name, result.at("report"),
                                 result.at("parameters"), result.value("episodes", std::int64_t{0}),
                                 result.value("wall_seconds", 0.0)});
  }
  return out;
}

}  // namespace simtune
