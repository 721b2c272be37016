// The compare stage: every named set on the run's episode seed, journaled, with its trace written
// to DIR/traces/compare_<set>.csv.
#include "exec/parallel.hpp"
#include "store/trace_csv.hpp"
#include "store/trial_record.hpp"
#include "study/stages.hpp"
#include "study/study.hpp"
#include "trial/set_json.hpp"

namespace simtune {

nlohmann::json run_compare_stage(const StageContext& ctx, StudyState& state) {
  const auto t0 = Clock::now();
  const StageSpec& stage = ctx.stage;
  std::vector<TrialRecord> records(stage.sets.size());
  std::vector<Trace> traces(stage.sets.size());
  parallel_for(stage.sets.size(), ctx.options.jobs, [&](std::size_t i) {
    const auto& name = stage.sets[i];
    // Always re-run: the trace files come from the episode itself. A journaled result of an
    // earlier, killed attempt is kept (the episode is deterministic, so they agree).
    const TrialResult res =
        ctx.factory.evaluate(state.sets.at(name), episode_seed(ctx.spec), &traces[i]);
    TrialRecord& r = records[i];
    r.stage_index = static_cast<std::int64_t>(ctx.index);
    r.stage = "compare";
    r.trial = 0;
    r.controller_set = name;
    r.parameters = describe_set(state.sets.at(name), ctx.factory.plant_info());
    fill_result(r, res);
  });
  nlohmann::json out;
  out["controllers"] = stage.sets;
  nlohmann::json results = nlohmann::json::object();
  for (std::size_t i = 0; i < stage.sets.size(); ++i) {
    const auto& r = records[i];
    ctx.journal.record(r);
    if (ctx.options.write_traces)
      write_trace_csv(traces[i],
                      ctx.options.out_dir / "traces" / ("compare_" + r.controller_set + ".csv"));
    nlohmann::json entry = {{"ok", r.ok},
                            {"cost", r.ok ? nlohmann::json(r.cost) : nlohmann::json(nullptr)},
                            {"reason", r.reason},
                            {"message", r.message},
                            {"metrics", r.metrics}};
    if (!r.ok) state.had_failures = true;
    results[r.controller_set] = entry;
    state.compare[r.controller_set] = entry;
    ctx.progress(
        ctx.tag() + " " + r.controller_set + ": " +
            (r.ok ? "J = " + short_number(r.cost) : "failed (" + r.reason + "): " + r.message),
        true);
  }
  out["results"] = results;
  out["wall_seconds"] = seconds_since(t0);
  return out;
}

}  // namespace simtune
