// tune_coupled stages: one candidate per joint in one search space. On two decoupled integrators
// y_i' = u_i under P control, J_i = sum p e^2 + q_i u^2 is minimal at kp_i = 1/sqrt(q_i) (the
// step response e = exp(-kp t) gives J_i ~ (1 + q_i kp^2) / (2 kp)), so a search that hands each
// joint its own slice of the point finds a different known gain per joint. Also: k x d dimensions
// named per joint, seeding per joint, the same numbers whatever the thread count, resume, errors.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <map>
#include <set>
#include <vector>

#include "comparable_summary.hpp"
#include "spec/spec.hpp"
#include "study/study.hpp"
#include "study_runner.hpp"
#include "test_support.hpp"

namespace simtune {
namespace {

// Two integrators a and b; the baseline is one P controller per joint (kp 1 and 3), so each
// joint's seed comes from a different controller. `stage` is the tune stage's text.
std::string integrators_spec(const std::string& stage) {
  return R"(spec_version: 1
name: coupled-integrators
seed: 3
plant: {plugin: lti.process, A: [0, 0, 0, 0], B: [1, 0, 0, 1], C: [1, 0, 0, 1], inputs: 2,
        channels: [a, b], duration: 5.0, control_period: 0.001, reference.step_time: 0.0,
        actuator.limit: [1000]}
controllers:
  baseline:
    - {plugin: test.pd, joints: [a], kp: 1.0}
    - {plugin: test.pd, joints: [b], kp: 3.0}
objective: {plugin: quadratic_cost, p: 1.0, q: [0.25, 0.01], samples: 5000}
study:
)" + stage +
         R"(  - {stage: compare, controllers: [baseline, tuned]}
)";
}

std::string coupled_stage(const std::string& search, const std::string& optimizer) {
  return R"(  - stage: tune_coupled
    from: baseline
    joints: [a, b]
    candidate: {plugin: test.pd, search: )" +
         search + R"(}
    optimizer: )" +
         optimizer + "\n";
}

ValidatedSpec load(const std::string& text, testing::TempDir& dir, const Registry& registry) {
  return validate_spec(load_spec(dir.write("study.yaml", text)), registry);
}

nlohmann::json run_study(const std::string& text, const std::filesystem::path& out,
                         std::size_t jobs, bool resume = false) {
  return testing::run_study_text(text, out, jobs, resume);
}

// The rows of a query on a run's journal, every column as text (as any SQLite client reads it).
std::vector<std::vector<std::string>> journal_rows(const std::filesystem::path& run,
                                                   const char* sql) {
  std::vector<std::vector<std::string>> rows;
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2((run / "journal.sqlite").c_str(), &db, SQLITE_OPEN_READONLY, nullptr),
            SQLITE_OK);
  sqlite3_stmt* q = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql, -1, &q, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  while (q && sqlite3_step(q) == SQLITE_ROW) {
    auto& row = rows.emplace_back();
    for (int c = 0; c < sqlite3_column_count(q); ++c) {
      const unsigned char* t = sqlite3_column_text(q, c);
      row.emplace_back(t ? reinterpret_cast<const char*>(t) : "");
    }
  }
  sqlite3_finalize(q);
  sqlite3_close(db);
  return rows;
}

TEST(CoupledTune, EachJointGetsItsOwnSliceAndReachesItsOwnKnownOptimum) {
  testing::TempDir out;
  const auto s = run_study(
      integrators_spec(coupled_stage("{kp: [0.5, 50.0, log]}", "{plugin: nlopt, evaluations: 60}")),
      out.path() / "run", 1);
  const auto& group = s["stages"][0]["joints"];
  ASSERT_EQ(group.size(), 1u) << "one search for both joints";
  EXPECT_EQ(group[0]["joint"], "a+b");
  EXPECT_EQ(group[0]["coupled_joints"], nlohmann::json::array({"a", "b"}));
  const auto& best = group[0]["best_parameters"];
  ASSERT_EQ(best.size(), 2u) << best;
  const double kp_a = best["a.kp"], kp_b = best["b.kp"];
  EXPECT_NEAR(kp_a, 2.0, 0.05 * 2.0);    // 1/sqrt(0.25)
  EXPECT_NEAR(kp_b, 10.0, 0.05 * 10.0);  // 1/sqrt(0.01)
  // The tuned set: one candidate per joint, each with its slice; re-measured by the compare stage
  // on the same episode it costs exactly the best trial.
  const auto& tuned = s["sets"]["tuned"];
  ASSERT_EQ(tuned.size(), 2u) << tuned.dump();
  for (const auto& m : tuned) {
    ASSERT_EQ(m["joints"].size(), 1u);
    const double kp = m["parameters"]["kp"][0];
    EXPECT_DOUBLE_EQ(kp, m["joints"][0] == "a" ? kp_a : kp_b) << m.dump();
  }
  EXPECT_DOUBLE_EQ(s["compare"]["tuned"]["cost"].get<double>(),
                   group[0]["best_cost"].get<double>());
  EXPECT_DOUBLE_EQ(group[0]["parameters"]["b"]["kp"][0].get<double>(), kp_b);
}

// Three joints x two parameters: six dimensions, every one named "<joint>.<parameter>" in the
// journal and the summary, the first point each joint's own values.
TEST(CoupledTune, SearchSpaceIsJointsTimesParametersNamedPerJoint) {
  const std::string text = R"(spec_version: 1
name: coupled-three
seed: 3
plant: {plugin: lti.process, A: [-1, 0, 0, 0, -2, 0, 0, 0, -3], B: [1, 0, 0, 0, 1, 0, 0, 0, 1],
        C: [1, 0, 0, 0, 1, 0, 0, 0, 1], inputs: 3, channels: [a, b, c], duration: 1.0,
        control_period: 0.01}
controllers:
  baseline:
    - {plugin: test.pd, joints: all, kp: 1.0}
objective: {plugin: quadratic_cost}
study:
  - stage: tune_coupled
    from: baseline
    joints: [c, a, b]
    candidate: {plugin: test.pd, kp: 2.0, kd: 0.3, search: {kp: [0.5, 5.0], kd: [0.1, 1.0]}}
    optimizer: {plugin: test.random, evaluations: 4}
)";
  testing::TempDir out;
  const auto s = run_study(text, out.path() / "run", 1);
  const auto& group = s["stages"][0]["joints"][0];
  EXPECT_EQ(group["joint"], "c+a+b");
  std::set<std::string> names;
  for (const auto& [k, v] : group["best_parameters"].items()) names.insert(k);
  EXPECT_EQ(names, (std::set<std::string>{"c.kp", "c.kd", "a.kp", "a.kd", "b.kp", "b.kd"}));
  int rows = 0;
  for (const auto& row : journal_rows(out.path() / "run",
                                      "SELECT joint, parameters FROM trials WHERE stage = "
                                      "'tune_coupled' ORDER BY trial")) {
    EXPECT_EQ(row[0], "c+a+b");
    const auto params = nlohmann::json::parse(row[1]);
    EXPECT_EQ(params.size(), 6u) << params;
    if (rows == 0)  // the first point: the candidate's own values on every joint
      for (const char* j : {"a", "b", "c"}) {
        EXPECT_DOUBLE_EQ(params[std::string(j) + ".kp"].get<double>(), 2.0) << params;
        EXPECT_DOUBLE_EQ(params[std::string(j) + ".kd"].get<double>(), 0.3) << params;
      }
    ++rows;
  }
  EXPECT_EQ(rows, 4);
  EXPECT_EQ(s["sets"]["tuned"].size(), 3u) << "the baseline drives nothing and leaves the set";
}

// test.scaled_pd's base_kp/base_kd are `seeded_by` kp/kd: each joint's candidate gets the gains of
// the controller it replaces, so at scale 1 the first trial is the baseline itself.
TEST(CoupledTune, EachJointIsSeededFromTheControllerItReplaces) {
  testing::TempDir out;
  const auto s = run_study(integrators_spec(R"(  - stage: tune_coupled
    from: baseline
    joints: [a, b]
    candidate: {plugin: test.scaled_pd, search: {scale: [0.5, 2.0]}}
    optimizer: {plugin: test.random, evaluations: 3}
)"),
                           out.path() / "run", 1);
  const auto& group = s["stages"][0]["joints"][0];
  EXPECT_DOUBLE_EQ(group["seeded_from"]["a"]["kp"].get<double>(), 1.0) << group.dump();
  EXPECT_DOUBLE_EQ(group["seeded_from"]["b"]["kp"].get<double>(), 3.0) << group.dump();
  EXPECT_DOUBLE_EQ(group["history"][0].get<double>(),
                   s["compare"]["baseline"]["cost"].get<double>());
  for (const auto& m : s["sets"]["tuned"])
    EXPECT_DOUBLE_EQ(m["parameters"]["base_kp"].get<double>(), m["joints"][0] == "a" ? 1.0 : 3.0)
        << m.dump();
}

// gp_ei's asks depend on every cost told, in order: a slice handed to the wrong joint, a result
// told to the wrong trial or a replay that differs changes every later point.
TEST(CoupledTune, SameResultsWhateverTheThreadCountAndAfterResume) {
  const std::string text = integrators_spec(
      coupled_stage("{kp: [0.5, 50.0, log], kd: [0.0, 0.2]}",
                    "{plugin: gp_ei, initial_design: 4, evaluations: 10, batch: 2}"));
  testing::TempDir out;
  const auto one = testing::comparable_summary(run_study(text, out.path() / "one", 1));
  const auto two = testing::comparable_summary(run_study(text, out.path() / "two", 2));
  EXPECT_EQ(one, two);
  const auto& history = one["stages"][0]["joints"][0]["history"];
  ASSERT_EQ(history.size(), 10u);
  for (const auto& cost : history) EXPECT_TRUE(cost.is_number()) << history;

  // A run killed after trial 5: the resumed run replays 0..5 from the journal and goes on.
  const auto dir = out.path() / "cut";
  (void)run_study(text, dir, 2);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "journal.sqlite").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "DELETE FROM trials WHERE trial >= 6 OR stage = 'compare'", nullptr,
                         nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  std::filesystem::remove(dir / "summary.json");
  const auto resumed = testing::comparable_summary(run_study(text, dir, 1, /*resume=*/true));
  EXPECT_EQ(one, resumed);
}

// With cases: every coupled candidate on each case, the mean to the optimiser, each case journaled;
// the per-joint optimum is the same on both cases (the tail after 3 s is below 1e-5 of J), so the
// search still finds kp = 1/sqrt(q) per joint; the same numbers on one thread and on two.
TEST(CoupledTune, OnEveryCaseTheMeanToTheOptimiserSameForAnyJobs) {
  const std::string text = integrators_spec(R"(  - stage: tune_coupled
    from: baseline
    joints: [a, b]
    cases: {grid: {duration: [3.0, 5.0]}}
    aggregate: mean
    candidate: {plugin: test.pd, search: {kp: [0.5, 50.0, log]}}
    optimizer: {plugin: nlopt, evaluations: 40}
)");
  testing::TempDir out;
  const auto one = run_study(text, out.path() / "one", 1);
  const auto two = run_study(text, out.path() / "two", 2);
  EXPECT_EQ(testing::comparable_summary(one), testing::comparable_summary(two));
  const auto& best = one["stages"][0]["joints"][0]["best_parameters"];
  EXPECT_NEAR(best["a.kp"].get<double>(), 2.0, 0.05 * 2.0) << best;
  EXPECT_NEAR(best["b.kp"].get<double>(), 10.0, 0.05 * 10.0) << best;

  std::map<std::int64_t, std::vector<double>> case_costs;
  std::map<std::int64_t, double> aggregate;
  for (const auto& row : journal_rows(out.path() / "one",
                                      "SELECT trial, case_name, cost FROM trials WHERE stage = "
                                      "'tune_coupled' AND ok = 1 ORDER BY id")) {
    const std::int64_t trial = std::stoll(row[0]);
    if (row[1].empty())
      aggregate[trial] = std::stod(row[2]);
    else
      case_costs[trial].push_back(std::stod(row[2]));
  }
  ASSERT_EQ(aggregate.size(), 40u);
  for (const auto& [trial, cost] : aggregate) {
    ASSERT_EQ(case_costs[trial].size(), 2u) << "trial " << trial;
    // (SQLite's text of a real has 15 significant digits.)
    EXPECT_NEAR(cost, (case_costs[trial][0] + case_costs[trial][1]) / 2, 1e-12 * cost)
        << "trial " << trial;
  }
}

// The first error that loading, validating and the Study's checks find in `text`.
Diagnostic first_error(const std::string& text) {
  testing::TempDir dir;
  auto registry = testing::test_and_first_party_registry();
  try {
    const ValidatedSpec spec = load(text, dir, *registry);
    Study study(spec, *registry, RunOptions{});
  } catch (const InputError& e) {
    return e.diagnostics().front();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return {};
}

TEST(CoupledTune, OneJointOrAJointTwiceIsAnErrorAtItsLine) {
  const auto one = first_error(integrators_spec(R"(  - stage: tune_coupled
    from: baseline
    joints: [a]
    candidate: {plugin: test.pd, search: {kp: [0.5, 5.0]}}
    optimizer: {plugin: test.random, evaluations: 3}
)"));
  EXPECT_EQ(one.key_path, "study[0].joints");
  EXPECT_EQ(one.mark.line, 15);
  EXPECT_NE(one.message.find("needs at least two joints, found 1"), std::string::npos)
      << one.message;
  EXPECT_NE(one.message.find("stage: tune"), std::string::npos) << one.message;

  const auto twice = first_error(integrators_spec(R"(  - stage: tune_coupled
    from: baseline
    joints: [a, b, a]
    candidate: {plugin: test.pd, search: {kp: [0.5, 5.0]}}
    optimizer: {plugin: test.random, evaluations: 3}
)"));
  EXPECT_EQ(twice.key_path, "study[0].joints");
  EXPECT_NE(twice.message.find("joint 'a' is named twice"), std::string::npos) << twice.message;
}

// An optimizer that cannot search k x d dimensions with its budget is refused before anything
// runs, at the optimizer's line, saying how the dimension came about.
TEST(CoupledTune, OptimizerThatDoesNotFitTheCoupledSpaceIsAnErrorAtCheckTime) {
  const auto design = first_error(integrators_spec(coupled_stage(
      "{kp: [0.5, 5.0], kd: [0.0, 1.0]}", "{plugin: gp_ei, evaluations: 8, initial_design: 8}")));
  EXPECT_EQ(design.key_path, "study[0].optimizer.initial_design");
  EXPECT_EQ(design.mark.line, 17);
  EXPECT_NE(design.message.find("2 parameters x 2 joints = 4 dimensions"), std::string::npos)
      << design.message;

  // Sobol' direction numbers go to 21 dimensions: 11 joints x 2 parameters do not fit.
  std::string a, b, channels, joints;
  for (int i = 0; i < 11; ++i) {
    for (int k = 0; k < 11; ++k) {
      a += std::string(a.empty() ? "" : ", ") + "0";
      b += std::string(b.empty() ? "" : ", ") + (i == k ? "1" : "0");
    }
    channels += std::string(channels.empty() ? "" : ", ") + "j" + std::to_string(i);
  }
  const auto sobol = first_error(R"(spec_version: 1
plant: {plugin: lti.process, A: [)" +
                                 a + "], B: [" + b + "], C: [" + b + "], inputs: 11, channels: [" +
                                 channels + R"(]}
controllers:
  baseline:
    - {plugin: test.pd, joints: all, kp: 1.0}
objective: {plugin: quadratic_cost}
study:
  - stage: tune_coupled
    from: baseline
    joints: [)" + channels + R"(]
    candidate: {plugin: test.pd, search: {kp: [0.5, 5.0], kd: [0.0, 1.0]}}
    optimizer: {plugin: sobol, evaluations: 30}
)");
  EXPECT_EQ(sobol.key_path, "study[0].optimizer(sobol)");
  EXPECT_EQ(sobol.mark.line, 12);
  EXPECT_NE(sobol.message.find("22 dimensions"), std::string::npos) << sobol.message;
  EXPECT_NE(sobol.message.find("2 parameters x 11 joints"), std::string::npos) << sobol.message;
}

}  // namespace
}  // namespace simtune

namespace simtune {
namespace {

// A `tune` stage over several joints puts one candidate over all of them; a seeded list
// parameter gets each joint's gain from the controller it replaces, in the order of `joints`.
// nonlinear_pid with relative gains at 1 and its nonlinearity off is then P control with the
// baseline's gains (1 on a, 3 on b), so the first trial costs what the baseline does.
TEST(MultiJointTune, OneCandidateOverSeveralJointsIsSeededPerJoint) {
  testing::TempDir out;
  const auto s = run_study(integrators_spec(R"(  - stage: tune
    from: baseline
    joints: [a, b]
    candidate: {plugin: nonlinear_pid, relative: true, kp_min: 1.0, kp_max: 2.0, kd_max: 0.0,
                tau_p: 0.0, tau_d: 0.0, search: {kp_min: [0.5, 2.0]}}
    optimizer: {plugin: test.random, evaluations: 3}
)"),
                           out.path() / "run", 1);
  const auto& group = s["stages"][0]["joints"][0];
  EXPECT_EQ(group["joint"], "a+b");
  EXPECT_DOUBLE_EQ(group["seeded_from"]["a"]["kp"].get<double>(), 1.0) << group.dump();
  EXPECT_DOUBLE_EQ(group["seeded_from"]["b"]["kp"].get<double>(), 3.0) << group.dump();
  EXPECT_NEAR(group["history"][0].get<double>(), s["compare"]["baseline"]["cost"].get<double>(),
              1e-9 * s["compare"]["baseline"]["cost"].get<double>());
  ASSERT_EQ(s["sets"]["tuned"].size(), 1u) << s["sets"]["tuned"].dump();
  const auto& member = s["sets"]["tuned"][0];
  EXPECT_EQ(member["joints"], nlohmann::json::array({"a", "b"}));
  EXPECT_EQ(member["parameters"]["init.kp"], nlohmann::json::array({1.0, 3.0}));
}

}  // namespace
}  // namespace simtune
