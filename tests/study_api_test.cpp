// The public study API (simtune/study_api.hpp) from the outside: only its header is used to load,
// run, stop, resume and make problems; its results are checked against known answers (every
// problem of a bad spec, a stopped run that resumes to the uninterrupted summary, a problem's
// costs against the stage's journaled trials, the CLI's plugin list).
#include "simtune/study_api.hpp"

#include <gtest/gtest.h>

#include <string>

#include "comparable_summary.hpp"
#include "expect_throws.hpp"
#include "test_support.hpp"

namespace simtune::testing {
namespace {

namespace fs = std::filesystem;

const fs::path kTwoLoops =
    fs::path(SIMTUNE_SOURCE_ROOT) / "tests" / "specs" / "two_loops_gp_ei.yaml";

TEST(StudyApi, ParseReportsEveryProblemInTheTextAsTheGivenFile) {
  const api::Plugins plugins;
  TempDir dir;
  const std::string text =
      "spec_version: 1\n"
      "plant: {plugin: lti.process, duration: -1.0, control_periodd: 0.01}\n"
      "controllers:\n"
      "  baseline:\n"
      "    - {plugin: pid, joints: all, kp: abc}\n"
      "objective: {plugin: iae_cost}\n"
      "study:\n"
      "  - {stage: compare, controllers: [baseline]}\n";
  const auto e = testing::thrown<InputError>(
      [&] { (void)api::StudySpec::parse(text, dir.path() / "inline.yaml", plugins); }, "");
  ASSERT_TRUE(e);
  ASSERT_EQ(e->diagnostics().size(), 3u) << e->what();
  for (const Diagnostic& d : e->diagnostics())
    EXPECT_EQ(d.mark.file, (dir.path() / "inline.yaml").string());
  EXPECT_EQ(e->diagnostics()[0].mark.line, 2);
  EXPECT_EQ(e->diagnostics()[2].mark.line, 5);
}

TEST(StudyApi, AStoppedRunResumesToTheUninterruptedSummary) {
  const api::Plugins plugins;
  const api::StudySpec spec = api::StudySpec::load(kTwoLoops, plugins);
  TempDir dir;
  api::RunRequest request;
  request.jobs = 2;
  request.out_dir = dir.path() / "full";
  const api::RunResult full = spec.run(request);
  EXPECT_FALSE(full.had_failures);

  int trials = 0;
  request.out_dir = dir.path() / "stopped";
  request.on_progress = [&](const std::string& line) {
    trials += line.find(" trial ") != std::string::npos;
  };
  request.stop_requested = [&] { return trials == 3; };
  EXPECT_THROW((void)spec.run(request), api::RunStopped);
  EXPECT_EQ(trials, 3);
  request.stop_requested = nullptr;
  request.resume = true;
  const api::RunResult resumed = spec.run(request);
  EXPECT_EQ(comparable_summary(resumed.summary), comparable_summary(full.summary));
}

TEST(StudyApi, AProblemEvaluatesWhatTheStageJournaled) {
  const api::Plugins plugins;
  const api::StudySpec spec = api::StudySpec::load(kTwoLoops, plugins);
  TempDir dir;
  api::RunRequest request;
  request.out_dir = dir.path() / "run";
  const nlohmann::json summary = spec.run(request).summary;
  const nlohmann::json& group = summary["stages"][0]["joints"][0];

  api::ProblemOptions options;
  options.out_dir = dir.path() / "problem";
  api::StageProblem problem = spec.problem(std::nullopt, "a", options);
  ASSERT_EQ(problem.dimensions().size(), 2u);
  EXPECT_EQ(problem.dimensions()[0].name, "kp");
  EXPECT_TRUE(problem.dimensions()[0].log);
  EXPECT_EQ(problem.joint(), "a");
  EXPECT_EQ(problem.controller_set(), "tuned");
  const std::vector<double> best = {group["best_parameters"]["kp"].get<double>(),
                                    group["best_parameters"]["ki"].get<double>()};
  const api::Evaluation e = problem.evaluate(best);
  ASSERT_TRUE(e.ok) << e.message;
  EXPECT_EQ(e.cost, group["best_cost"].get<double>());  // to the last digit
  EXPECT_EQ(e.trial, 0);
  const std::vector<api::Evaluation> batch = problem.evaluate_batch({best, best}, 2);
  ASSERT_EQ(batch.size(), 2u);
  EXPECT_EQ(batch[0].cost, e.cost);
  EXPECT_EQ(batch[1].trial, 2);
  EXPECT_EQ(problem.evaluations(), 3);
  EXPECT_THROW((void)problem.evaluate(std::vector<double>{1.0}), std::invalid_argument);
}

TEST(StudyApi, AProblemOfACompareStageNamesTheStage) {
  const api::Plugins plugins;
  const api::StudySpec spec = api::StudySpec::load(kTwoLoops, plugins);
  const auto e =
      testing::thrown<InputError>([&] { (void)spec.problem(1, "", {}); }, "is a compare stage");
  ASSERT_TRUE(e);
  ASSERT_EQ(e->diagnostics().size(), 1u);
  EXPECT_EQ(e->diagnostics()[0].key_path, "study[1]");
}

TEST(StudyApi, PluginsAreWhatTheCliLists) {
  const api::Plugins plugins;
  std::string out;
  ASSERT_EQ(run_command(std::string(SIMTUNE_BINARY) + " plugins --json", &out), 0);
  EXPECT_EQ(plugins.list(), nlohmann::json::parse(out));
  EXPECT_EQ(plugins.describe("pid")["name"], "pid");
  EXPECT_THROW((void)plugins.describe("no_such_plugin"), InputError);
}

// An optimiser and a Problem by NAME:key=value, as bench_optimizers names them: the settings
// reach the object (a shorter initial step asks a different second point), the problem
// is the one named, and a bad setting, an unknown name or a plugin of another kind is an
// InputError naming the key and what is allowed.
TEST(StudyApi, PluginsMakeOptimizersAndProblemsFromTheirArguments) {
  const api::Plugins plugins;
  const auto problem = plugins.make_problem("synthetic:function=branin");
  ASSERT_TRUE(problem->known_minimum());
  EXPECT_NEAR(*problem->known_minimum(), 0.397887, 1e-6);
  ASSERT_EQ(problem->space().size(), 2u);
  EXPECT_EQ(problem->space().dimensions()[0].lower, -5.0);
  auto second_ask = [&](const std::string& argument) {
    const auto optimizer = plugins.make_optimizer(argument);
    optimizer->begin(problem->space(), 10, 3);
    const auto first = optimizer->ask();
    optimizer->tell(first, problem->evaluate(problem->space().to_physical(first)));
    return optimizer->ask();
  };
  EXPECT_EQ(second_ask("nlopt:method=sbplx"), second_ask("nlopt:method=sbplx"));
  EXPECT_NE(second_ask("nlopt:initial_step=0.05"), second_ask("nlopt"));

  const auto bad = thrown<InputError>([&] { (void)plugins.make_optimizer("nlopt:method=sbplex"); },
                                      "sbplex", "a bad method");
  ASSERT_TRUE(bad);
  ASSERT_EQ(bad->diagnostics().size(), 1u);
  EXPECT_EQ(bad->diagnostics()[0].key_path, "optimizer.method");
  EXPECT_NE(bad->diagnostics()[0].message.find("sbplx"), std::string::npos);
  SIMTUNE_EXPECT_THROWS_MESSAGE((void)plugins.make_optimizer("no_such_optimizer", "--optimizer"),
                                InputError, "no optimizer plugin named 'no_such_optimizer'");
  SIMTUNE_EXPECT_THROWS_MESSAGE((void)plugins.make_problem("gp_ei"), InputError,
                                "'gp_ei' is a optimizer plugin");
  SIMTUNE_EXPECT_THROWS_MESSAGE((void)plugins.make_problem("synthetic:function=nope"), InputError,
                                "nope");
}

}  // namespace
}  // namespace simtune::testing
