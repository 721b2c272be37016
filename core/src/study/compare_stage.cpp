// The compare stage: every named set on the run's episode seed, journaled, with its trace written
// to DIR/traces/compare_<set>.csv.
#include <map>

#include "store/trace_csv.hpp"
#include "study/case_table.hpp"
#include "study/stages.hpp"
#include "study/study.hpp"
#include "trial/set_json.hpp"
#include "trial/trial_record.hpp"

namespace simtune {

namespace {

// Every set of the stage on every episode of its cases (the case's seeds, the same for every
// set), through the executor; each episode journaled under its case's name; one table per role
// (train, held_out, or "cases" when the stage names no roles) against the stage's first set.
CompareCasesSummary compare_on_cases(const StageContext& ctx, StudyState& state) {
  const StageSpec& stage = ctx.stage;
  const std::vector<std::string>& sets = stage.as<CompareStageSpec>().sets;
  const std::vector<CaseEpisode> episodes =
      case_episodes(stage, ctx.factories.first_case(ctx.index));
  std::vector<TrialTask> tasks;
  for (const auto& name : sets)
    for (const CaseEpisode& e : episodes) {
      TrialTask& task = tasks.emplace_back();
      task.factory = e.factory;
      task.set = state.sets.at(name);
      task.seed = case_episode_seed(ctx.spec, stage.cases[e.case_index].name, e.seed_index);
    }
  ctx.executor.evaluate(tasks);
  CompareCasesSummary out;
  out.baseline = sets.front();
  std::map<std::string, std::vector<CaseOutcome>> by_role;
  std::vector<std::string> roles;
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const CaseEpisode& e = episodes[t % episodes.size()];
    const PlantCase& pc = stage.cases[e.case_index];
    const std::string& set = sets[t / episodes.size()];
    TrialRecord r;
    r.stage_index = static_cast<std::int64_t>(ctx.index);
    r.stage = "compare";
    r.trial = e.seed_index;
    r.case_name = pc.name;
    r.controller_set = set;
    r.parameters = {{"role", pc.role}};
    fill_result(r, tasks[t].result);
    ctx.journal.record(r);
    if (!r.ok) state.had_failures = true;
    const std::string role = pc.role.empty() ? "cases" : pc.role;
    if (!by_role.count(role)) roles.push_back(role);
    by_role[role].push_back({e.label, set, r.ok, r.ok ? r.cost : 0.0, r.metrics});
    out.results.push_back(CaseEpisodeSummary::of(r, e.seed_index, role));
  }
  for (const auto& role : roles) {
    std::vector<CaseTableRow>& table = out.tables[role];
    table = case_table(by_role[role], sets, sets.front());
    for (const CaseTableRow& row : table) {
      std::string line = ctx.tag(role) + " " + row.controller_set + ": ";
      line += row.cost_mean ? "mean J = " + short_number(*row.cost_mean)
                            : std::string("every episode failed");
      if (row.wins)
        line += ", " + std::to_string(*row.wins) + " wins / " + std::to_string(*row.losses) +
                " losses vs " + sets.front();
      ctx.progress(line, true);
    }
  }
  for (const auto& c : stage.cases) out.names[c.role.empty() ? "cases" : c.role].push_back(c.name);
  return out;
}

}  // namespace

CompareStageSummary run_compare_stage(const StageContext& ctx, StudyState& state) {
  const auto t0 = Clock::now();
  const StageSpec& stage = ctx.stage;
  const std::vector<std::string>& sets = stage.as<CompareStageSpec>().sets;
  // Every set's episode through the executor, keeping its trace: the trace files come from the
  // episode itself, so it always runs again (a journaled result of an earlier, killed attempt
  // is kept: the episode is deterministic, so they agree), and --isolate and MPI cover it like
  // any trial.
  std::vector<TrialTask> tasks(sets.size());
  for (std::size_t i = 0; i < sets.size(); ++i) {
    tasks[i].set = state.sets.at(sets[i]);
    tasks[i].seed = episode_seed(ctx.spec);
    tasks[i].keep_trace = ctx.options.write_traces;
  }
  ctx.executor.evaluate(tasks);
  std::vector<TrialRecord> records(sets.size());
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const auto& name = sets[i];
    TrialRecord& r = records[i];
    r.stage_index = static_cast<std::int64_t>(ctx.index);
    r.stage = "compare";
    r.trial = 0;
    r.controller_set = name;
    r.parameters = describe_set(state.sets.at(name), ctx.factory.plant_info());
    fill_result(r, tasks[i].result);
  }
  CompareStageSummary out;
  out.controllers = sets;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const auto& r = records[i];
    ctx.journal.record(r);
    static const Trace kNoTrace;  // the plant or the set could not be built
    if (ctx.options.write_traces)
      write_trace_csv(tasks[i].result.trace ? *tasks[i].result.trace : kNoTrace,
                      ctx.options.out_dir / "traces" / ("compare_" + r.controller_set + ".csv"));
    if (!r.ok) state.had_failures = true;
    out.results[r.controller_set] = state.compare[r.controller_set] = EpisodeSummary::of(r);
    ctx.progress(ctx.tag() + " " + r.controller_set + ": " +
                     (r.ok ? "J = " + short_number(r.cost)
                           : "failed (" + std::string(to_string(r.reason)) + "): " + r.message),
                 true);
  }
  if (!stage.cases.empty()) out.cases = compare_on_cases(ctx, state);
  out.wall_seconds = seconds_since(t0);
  return out;
}

}  // namespace simtune
