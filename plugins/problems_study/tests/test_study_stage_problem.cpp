// study_stage: the Problem evaluates exactly what `simtune run` evaluates for the same stage
// (same calibration, seeding, initial guess, episode seed and cost), and bad parameters are
// clear errors. Runs the real first-party lti.process, pid (Ziegler-Nichols), nonlinear_pid,
// iae_cost and random_search plugins, found through SIMTUNE_PLUGIN_PATH.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "expect_throws.hpp"
#include "simtune/error.hpp"
#include "simtune/study_api.hpp"
#include "study_stage_problem.hpp"

namespace simtune::problems_study {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSpec = R"(spec_version: 1
name: lti-stage
seed: 5
plant: {plugin: lti.process, preset: {name: lag, order: 3}, duration: 12.0, control_period: 0.01,
        reference.step_time: 1.0, reference.step_size: [1.0]}
controllers:
  baseline:
    - {plugin: pid, joints: all, tuning: {method: ziegler_nichols, experiment: ultimate_gain,
                                          rule: classic}}
objective: {plugin: iae_cost}
study:
  - {stage: calibrate, controllers: [baseline]}
  - stage: tune_sequential
    from: baseline
    joints: [y]
    candidate:
      plugin: nonlinear_pid
      relative: true
      search: {kp_min: [0.2, 1.0], kp_max: [1.0, 3.0], tau_p: [0.5, 50.0, log]}
    optimizer: {plugin: random_search, evaluations: 3}
  - {stage: compare, controllers: [baseline, tuned]}
)";

struct StudyStage : ::testing::Test {
  fs::path dir;
  fs::path spec_file;
  void SetUp() override {
    std::random_device rd;
    dir = fs::temp_directory_path() /
          ("simtune_study_stage_" + std::to_string(rd()) + "_" +
           std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
    fs::create_directories(dir);
    spec_file = dir / "stage.yaml";
    std::ofstream(spec_file) << kSpec;
  }
  void TearDown() override { fs::remove_all(dir); }
  [[nodiscard]] StudyStageProblem make(Parameters extra = {}) const {
    extra.set("spec", spec_file.string());
    return StudyStageProblem(complete(StudyStageProblem::schema(), extra));
  }
};

TEST_F(StudyStage, EvaluatesWhatTheStudyEvaluates) {
  auto problem = make();
  ASSERT_EQ(problem.space().size(), 3u);
  EXPECT_TRUE(problem.space().dimensions()[2].log);  // tau_p
  EXPECT_FALSE(problem.known_minimum().has_value());
  // Seeded from the calibrated ZN PID: its gains are positive.
  ASSERT_TRUE(problem.seeded_from().contains("kp"));
  EXPECT_GT(problem.seeded_from()["kp"].get<double>(), 0.0);
  ASSERT_EQ(problem.space().initial_guesses.size(), 1u);

  // The study's own run of the same stage: its random_search asks the initial guess first, and
  // the study journals the cost of every trial in the stage's history.
  const api::Plugins plugins;
  const api::StudySpec spec = api::StudySpec::load(spec_file, plugins);
  api::RunRequest request;
  request.out_dir = dir / "run";
  request.write_traces = false;
  const nlohmann::json summary = spec.run(request).summary;
  const auto& history = summary["stages"][1]["joints"][0]["history"];
  ASSERT_EQ(history.size(), 3u);
  ASSERT_TRUE(history[0].is_number());
  const auto guess = problem.space().to_physical(problem.space().initial_guesses[0]);
  const Outcome outcome = problem.evaluate(guess);
  ASSERT_TRUE(outcome.ok) << outcome.message;
  EXPECT_DOUBLE_EQ(outcome.cost, history[0].get<double>());
  // Deterministic: the same point gives the same cost again; another point another cost.
  EXPECT_DOUBLE_EQ(problem.evaluate(guess).cost, outcome.cost);
  auto other = guess;
  other[1] = 2.5;
  const Outcome moved = problem.evaluate(other);
  ASSERT_TRUE(moved.ok) << moved.message;
  EXPECT_NE(moved.cost, outcome.cost);
  // A point of the wrong size is a failed trial, not a crash.
  EXPECT_EQ(problem.evaluate(std::vector<double>{1.0}).reason, FailureReason::kInvalidParameters);
}

TEST_F(StudyStage, ReferenceIsTheKnownMinimum) {
  Parameters p;
  p.set("use_reference", true);
  p.set("reference_cost", 0.75);
  auto problem = make(p);
  ASSERT_TRUE(problem.known_minimum().has_value());
  EXPECT_DOUBLE_EQ(*problem.known_minimum(), 0.75);
}

TEST_F(StudyStage, BadParametersAreClearErrors) {
  Parameters joint;
  joint.set("joint", std::string("elbow"));
  const auto e = ::simtune::testing::thrown<ParameterError>([&] { (void)make(joint); }, "");
  ASSERT_TRUE(e) << "expected a ParameterError";
  EXPECT_EQ(e->key(), "joint");
  EXPECT_NE(std::string(e->what()).find("'elbow' is not tuned"), std::string::npos) << e->what();
  Parameters stage;
  stage.set("stage", std::int64_t{0});
  EXPECT_THROW((void)make(stage), ParameterError);  // study[0] is a calibrate stage
  Parameters missing;
  missing.set("stage", std::int64_t{7});
  EXPECT_THROW((void)make(missing), ParameterError);
  Parameters nofile;
  nofile.set("spec", (dir / "absent.yaml").string());
  EXPECT_THROW(StudyStageProblem(complete(StudyStageProblem::schema(), nofile)), ParameterError);
}

}  // namespace
}  // namespace simtune::problems_study
