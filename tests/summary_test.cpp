// summary.json through its types (store/summary.hpp): what real runs and benches write is read
// back by from_json and written again by to_json to the same text, key for key and number for
// number; the typed view holds what the stages did. docs/schemas validate the same files
// (core/report/tests/test_report_real_run.py).
#include "store/summary.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <variant>

#include "test_support.hpp"

namespace simtune {
namespace {

namespace fs = std::filesystem;

fs::path source_file(const std::string& relative) {
  return fs::path(SIMTUNE_SOURCE_ROOT) / relative;
}

// `simtune ARGS`; expects exit code 0 and returns DIR/summary.json as parsed.
nlohmann::json simtune_summary(const std::string& args, const fs::path& dir) {
  std::string output;
  const int code = testing::run_command(std::string(SIMTUNE_BINARY) + " " + args, &output);
  EXPECT_EQ(code, 0) << output;
  std::ifstream in(dir / "summary.json");
  EXPECT_TRUE(in) << "no summary.json in " << dir;
  return in ? nlohmann::json::parse(in) : nlohmann::json();
}

// from_json then to_json gives back the file's text (dump compares every key and number).
template <class Summary>
Summary expect_round_trip(const nlohmann::json& written) {
  const auto typed = written.get<Summary>();
  EXPECT_EQ(nlohmann::json(typed).dump(2), written.dump(2));
  return typed;
}

TEST(Summary, CalibrateAndCompareRunReadsBackToTheSameText) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "run";
  const auto written =
      simtune_summary("run " + source_file("bench/specs/lti_ziegler_nichols.yaml").string() +
                          " --no-traces --out " + dir.string(),
                      dir);
  const auto summary = expect_round_trip<RunSummary>(written);
  ASSERT_EQ(summary.stages.size(), 2u);
  const auto* cal = std::any_cast<CalibrateStageSummary>(&summary.stages[0].body);
  ASSERT_NE(cal, nullptr) << written["stages"][0].dump();
  ASSERT_EQ(cal->results.size(), 2u);
  ASSERT_EQ(cal->results.at("relay").size(), 1u);
  EXPECT_GT(cal->results.at("relay")[0].episodes, 0);
  const auto* compare = std::any_cast<CompareStageSummary>(&summary.stages[1].body);
  ASSERT_NE(compare, nullptr);
  EXPECT_EQ(compare->controllers, (std::vector<std::string>{"ultimate_gain", "relay"}));
  ASSERT_TRUE(summary.compare.at("relay").cost.has_value());
  EXPECT_EQ(summary.compare.at("relay").cost, compare->results.at("relay").cost);
  // The calibrated gains are in the set that a bench would read back.
  EXPECT_FALSE(summary.sets.at("relay").front().calibration.is_null());
  EXPECT_EQ(summary.calibration_episodes.value_or(0),
            cal->results.at("relay")[0].episodes + cal->results.at("ultimate_gain")[0].episodes);
  EXPECT_EQ(summary.failed, false);
  // Issue 23, item 11: a resumed run takes the calibrations from the journal and its summary
  // still counts their episodes (it said 0).
  const auto resumed =
      simtune_summary("run " + source_file("bench/specs/lti_ziegler_nichols.yaml").string() +
                          " --no-traces --resume --out " + dir.string(),
                      dir);
  EXPECT_EQ(resumed.value("calibration_episodes", std::int64_t{-1}),
            summary.calibration_episodes.value_or(0));
}

TEST(Summary, TuneRunAndItsBenchReadBackToTheSameText) {
  testing::TempDir tmp;
  const fs::path run = tmp.path() / "run", bench = tmp.path() / "bench";
  const auto run_written =
      simtune_summary("run " + source_file("tests/specs/two_loops_gp_ei.yaml").string() +
                          " --no-traces --out " + run.string(),
                      run);
  const auto summary = expect_round_trip<RunSummary>(run_written);
  ASSERT_EQ(summary.stages.size(), 2u);
  const auto* tune = std::any_cast<TuneStageSummary>(&summary.stages[0].body);
  ASSERT_NE(tune, nullptr) << run_written["stages"][0].dump();
  ASSERT_EQ(tune->joints.size(), 1u);
  const TunedGroupSummary& group = tune->joints[0];
  EXPECT_EQ(group.history.size(), static_cast<std::size_t>(tune->evaluations));
  ASSERT_TRUE(group.best_trial && group.best_cost);
  EXPECT_EQ(group.history.at(static_cast<std::size_t>(*group.best_trial)), group.best_cost);
  for (const auto& h : group.history) {
    if (h) {
      EXPECT_GE(*h, *group.best_cost);
    }
  }

  const fs::path suite = source_file("tests/specs/two_loops_suite.yaml");
  const auto bench_written = simtune_summary(
      "bench " + suite.string() + " --controllers " + run.string() + " --out " + bench.string(),
      bench);
  const auto b = expect_round_trip<BenchSummary>(bench_written);
  EXPECT_EQ(b.cases.size(), 2u);
  ASSERT_EQ(b.table.size(), summary.sets.size());
  EXPECT_EQ(b.results.size(), b.cases.size() * summary.sets.size());
  for (const BenchTableRow& row : b.table) {
    EXPECT_EQ(row.trials, 2);
    ASSERT_TRUE(row.cost_mean && row.cost_change_vs_baseline) << row.controller_set;
    if (row.controller_set == b.baseline) {
      EXPECT_EQ(*row.cost_change_vs_baseline, 0.0);
    }
  }
  // The sets the bench compared are the run's, read through the same type.
  for (const auto& [name, members] : summary.sets)
    EXPECT_EQ(nlohmann::json(b.sets.at(name)), nlohmann::json(members)) << name;
}

TEST(Summary, MultiCaseStagesReadBackToTheSameText) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "run";
  const fs::path spec = source_file("tests/specs/oscillator_cases.yaml");
  const auto written =
      simtune_summary("--plugin-path " + testing::plugin_dir("good").string() + " run " +
                          spec.string() + " --no-traces --out " + dir.string(),
                      dir);
  const auto summary = expect_round_trip<RunSummary>(written);
  ASSERT_EQ(summary.stages.size(), 2u);
  const auto* tune = std::any_cast<TuneStageSummary>(&summary.stages[0].body);
  ASSERT_NE(tune, nullptr);
  ASSERT_TRUE(tune->cases.has_value());
  EXPECT_EQ(tune->cases->episodes_per_candidate, 4u);
  EXPECT_EQ(tune->cases->aggregate, "cvar");
  EXPECT_EQ(tune->cases->alpha, 0.5);
  EXPECT_EQ(tune->cases->failed_case, 100.0);
  const auto* compare = std::any_cast<CompareStageSummary>(&summary.stages[1].body);
  ASSERT_NE(compare, nullptr);
  ASSERT_TRUE(compare->cases.has_value());
  EXPECT_EQ(compare->cases->baseline, "baseline");
  EXPECT_EQ(compare->cases->names.at("held_out"), std::vector<std::string>{"heavy"});
  // Two sets on one training case and on two seeds of one held-out case.
  EXPECT_EQ(compare->cases->results.size(), 2u * (1 + 2));
  const std::vector<CaseTableRow>& held_out = compare->cases->tables.at("held_out");
  ASSERT_EQ(held_out.size(), 2u);
  EXPECT_EQ(held_out[0].episodes, 2);
  EXPECT_FALSE(held_out[0].wins.has_value());  // the baseline has no wins against itself
  ASSERT_TRUE(held_out[1].wins.has_value());
  EXPECT_EQ(*held_out[1].wins + *held_out[1].losses + *held_out[1].ties, 2);
}

// What no real run here writes: a stage that stopped the run, a group with no feasible point, a
// coupled group (a candidate per joint), a limit JSON cannot hold (infinity, written as null).
TEST(Summary, FailedStageAndInfeasibleGroupSurviveTheRoundTrip) {
  RunSummary s;
  s.name = "hand-made";
  s.plant.plugin = "p";
  s.plant.channels.push_back({"x", INFINITY, -INFINITY, 1.0});
  s.objective.plugin = "o";
  StageResult& tune = s.stages.emplace_back();
  tune.stage = "tune";
  TuneStageSummary body;
  TunedGroupSummary& group = body.joints.emplace_back();
  group.joint = "x";
  group.trials = 2;
  group.failures = 2;
  group.history = {std::nullopt, std::nullopt};
  group.note = "no feasible candidate";
  TunedGroupSummary& coupled = body.joints.emplace_back();
  coupled.joint = "x+y";
  coupled.trials = 1;
  coupled.history = {2.5};
  coupled.best_cost = 2.5;
  coupled.best_trial = 0;
  coupled.best_parameters = {{"x.kp", 1.0}, {"y.kp", 2.0}};
  coupled.parameters = {{"x", {{"kp", 1.0}}}, {"y", {{"kp", 2.0}}}};
  coupled.coupled_joints = std::vector<std::string>{"x", "y"};
  tune.body = body;
  StageResult& failed = s.stages.emplace_back();
  failed.index = 1;
  failed.stage = "calibrate";
  failed.error = "calibration of baseline[0] (pid) failed";
  s.failed = true;
  const nlohmann::json once = nlohmann::json::parse(nlohmann::json(s).dump());
  EXPECT_TRUE(once["plant"]["channels"][0]["effort_limit"].is_null());
  EXPECT_EQ(once["stages"][1]["failed"], true);
  EXPECT_FALSE(once["stages"][0]["joints"][0].contains("best_trial"));
  const auto back = once.get<RunSummary>();
  EXPECT_FALSE(back.stages[1].body.has_value());
  const auto& groups = std::any_cast<const TuneStageSummary&>(back.stages[0].body).joints;
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[1].coupled_joints, coupled.coupled_joints);
  EXPECT_EQ(groups[1].parameters["y"]["kp"], 2.0);
  EXPECT_EQ(back.stages[1].error, failed.error);
  EXPECT_TRUE(std::isnan(back.plant.channels[0].effort_limit));
  EXPECT_EQ(nlohmann::json(back).dump(), once.dump());
}

TEST(Summary, ASummaryOfAnotherKindIsRefused) {
  nlohmann::json bench = BenchSummary{};
  EXPECT_THROW((void)bench.get<RunSummary>(), RuntimeFailure);
  bench["summary_version"] = kSummaryVersion + 1;
  EXPECT_THROW((void)bench.get<BenchSummary>(), RuntimeFailure);
}

}  // namespace
}  // namespace simtune
