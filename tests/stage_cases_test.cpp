// Multi-case tune stages on the test oscillator: every candidate on every case, the aggregate to
// the optimiser, each case journaled, the same numbers whatever the thread count; a failed case
// fails the candidate naming the case, or costs failed_case_cost; case sources and their errors.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <cmath>

#include "comparable_summary.hpp"
#include "expect_throws.hpp"
#include "spec/spec.hpp"
#include "store/journal.hpp"
#include "study/study.hpp"
#include "test_support.hpp"
#include "trial/aggregate.hpp"

namespace simtune {
namespace {

// Two masses and two initial positions; `extra` goes into the tune stage (aggregate, ...).
std::string cases_spec(const std::string& extra, const std::string& optimizer = "test.random") {
  return R"(spec_version: 1
name: oscillator-cases
seed: 5
plant: {plugin: test.oscillator, duration: 2.0, x0: 1.0}
controllers:
  baseline:
    - {plugin: test.pd, joints: all, kp: 2.0, kd: 0.5}
objective: {plugin: test.iae, effort_weight: 0.01}
study:
  - stage: tune_sequential
    from: baseline
    joints: [x]
    cases:
      grid: {mass: [0.5, 2.0], x0: [1.0, -0.5]}
)" + extra +
         R"(
    candidate:
      plugin: test.pd
      kp: 2.0
      kd: 0.5
      search: {kp: [0.5, 40.0, log], kd: [0.05, 10.0, log]}
    optimizer: {plugin: )" +
         optimizer + R"(, evaluations: 6, batch: 2}
  - {stage: compare, controllers: [baseline, tuned]}
)";
}

struct Ran {
  nlohmann::json summary;
  std::vector<TrialRecord> trials;
};

Ran run_spec(const std::string& text, const std::filesystem::path& dir, std::size_t jobs) {
  testing::TempDir spec_dir;
  const auto file = spec_dir.write("study.yaml", text);
  auto registry = testing::test_and_first_party_registry();
  const ValidatedSpec spec = validate_spec(load_spec(file), *registry);
  RunOptions o;
  o.out_dir = dir;
  o.jobs = jobs;
  o.progress = false;
  Ran ran;
  {
    Study study(spec, *registry, o);
    ran.summary = study.run();
  }
  // Read back as any SQLite client would.
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2((dir / "journal.sqlite").c_str(), &db, SQLITE_OPEN_READONLY, nullptr),
            SQLITE_OK);
  sqlite3_stmt* q = nullptr;
  sqlite3_prepare_v2(db,
                     "SELECT stage, trial, case_name, ok, cost, reason, message FROM trials "
                     "ORDER BY id",
                     -1, &q, nullptr);
  const auto text_at = [&](int col) {
    const unsigned char* t = sqlite3_column_text(q, col);
    return t ? std::string(reinterpret_cast<const char*>(t)) : std::string();
  };
  while (sqlite3_step(q) == SQLITE_ROW) {
    TrialRecord r;
    r.stage = text_at(0);
    r.trial = sqlite3_column_int64(q, 1);
    r.case_name = text_at(2);
    r.ok = sqlite3_column_int(q, 3) != 0;
    r.cost = sqlite3_column_double(q, 4);
    // The row holds the reason's name; the record, the typed reason.
    const auto reason = failure_reason_from_string(text_at(5));
    EXPECT_TRUE(reason) << "unknown reason '" << text_at(5) << "'";
    r.reason = reason.value_or(FailureReason::kPlantError);
    r.message = text_at(6);
    ran.trials.push_back(r);
  }
  sqlite3_finalize(q);
  sqlite3_close(db);
  return ran;
}

// The baseline's cost on one case, measured on its own: the spec's plant with the case's
// overrides, on the case's episode seed.
double baseline_cost_on(const std::string& mass, const std::string& x0,
                        const std::string& case_name) {
  testing::TempDir dir;
  const auto file = dir.write("one.yaml", R"(spec_version: 1
seed: 5
plant: {plugin: test.oscillator, duration: 2.0, mass: )" +
                                              mass + ", x0: " + x0 + R"(}
controllers:
  baseline:
    - {plugin: test.pd, joints: all, kp: 2.0, kd: 0.5}
objective: {plugin: test.iae, effort_weight: 0.01}
study:
  - {stage: compare, controllers: [baseline]}
)");
  auto registry = testing::test_and_first_party_registry();
  const ValidatedSpec spec = validate_spec(load_spec(file), *registry);
  TrialFactory factory(spec, *registry);
  const ResolvedSet set = factory.resolve(spec->controllers.front());
  const TrialResult r =
      factory.evaluate(set, case_episode_seed(spec, case_name, 0), nullptr, {"x"});
  EXPECT_TRUE(r.outcome.ok) << r.outcome.message;
  return r.outcome.cost;
}

TEST(Aggregate, MeanMaxAndCvarOfKnownCosts) {
  const std::vector<double> c = {4.0, 1.0, 3.0, 2.0};
  EXPECT_DOUBLE_EQ(aggregate_costs(Aggregate::kMean, 0, c), 2.5);
  EXPECT_DOUBLE_EQ(aggregate_costs(Aggregate::kMax, 0, c), 4.0);
  EXPECT_DOUBLE_EQ(aggregate_costs(Aggregate::kCvar, 0.5, c), 3.5);   // mean of {4, 3}
  EXPECT_DOUBLE_EQ(aggregate_costs(Aggregate::kCvar, 0.3, c), 3.5);   // ceil(1.2) = 2 worst
  EXPECT_DOUBLE_EQ(aggregate_costs(Aggregate::kCvar, 0.25, c), 4.0);  // the worst alone
  EXPECT_DOUBLE_EQ(aggregate_costs(Aggregate::kCvar, 1.0, c), 2.5);   // all: the mean
}

// The first candidate is the baseline's own gains, so its aggregate is known from four
// independent episodes; each case is journaled under its name; 1 and 2 threads agree.
TEST(StageCases, EveryCandidateOnEveryCaseTheMeanToTheOptimiserSameForAnyJobs) {
  testing::TempDir out;
  const std::string text = cases_spec("    aggregate: mean", "gp_ei, initial_design: 3");
  const Ran one = run_spec(text, out.path() / "one", 1);
  const Ran two = run_spec(text, out.path() / "two", 2);
  EXPECT_EQ(testing::comparable_summary(one.summary), testing::comparable_summary(two.summary));

  const auto& stage = one.summary["stages"][0];
  ASSERT_EQ(stage["cases"]["names"].size(), 4u);
  EXPECT_EQ(stage["cases"]["aggregate"], "mean");
  const auto& history = stage["joints"][0]["history"];
  ASSERT_EQ(history.size(), 6u);
  for (const auto& h : history) ASSERT_TRUE(h.is_number()) << history;

  const double expected = (baseline_cost_on("0.5", "1.0", "mass=0.5,x0=1.0") +
                           baseline_cost_on("0.5", "-0.5", "mass=0.5,x0=-0.5") +
                           baseline_cost_on("2.0", "1.0", "mass=2.0,x0=1.0") +
                           baseline_cost_on("2.0", "-0.5", "mass=2.0,x0=-0.5")) /
                          4.0;
  EXPECT_NEAR(history[0].get<double>(), expected, 1e-12 * expected);

  // 6 candidates x (4 cases + the aggregate) + 2 compare trials.
  EXPECT_EQ(one.trials.size(), 6u * 5u + 2u);
  std::size_t trial0_cases = 0;
  for (const auto& r : one.trials)
    if (r.stage == "tune_sequential" && r.trial == 0 && !r.case_name.empty()) {
      ++trial0_cases;
      EXPECT_TRUE(r.ok);
    }
  EXPECT_EQ(trial0_cases, 4u);
}

TEST(StageCases, MaxAndCvarAggregateTheSameEpisodes) {
  testing::TempDir out;
  const Ran mean = run_spec(cases_spec("    aggregate: mean"), out.path() / "mean", 2);
  const Ran max = run_spec(cases_spec("    aggregate: max"), out.path() / "max", 2);
  const Ran cvar =
      run_spec(cases_spec("    aggregate: cvar\n    alpha: 0.5"), out.path() / "cvar", 2);
  // test.random proposes the same points whatever it is told: the same episodes, aggregated
  // three ways, from the journal's per-case costs.
  for (std::int64_t t = 0; t < 6; ++t) {
    std::vector<double> costs;
    for (const auto& r : mean.trials)
      if (r.trial == t && r.stage == "tune_sequential" && !r.case_name.empty())
        costs.push_back(r.cost);
    ASSERT_EQ(costs.size(), 4u);
    const auto hist = [&](const Ran& ran) {
      return ran.summary["stages"][0]["joints"][0]["history"][t].get<double>();
    };
    EXPECT_DOUBLE_EQ(hist(mean), aggregate_costs(Aggregate::kMean, 0, costs));
    EXPECT_DOUBLE_EQ(hist(max), *std::max_element(costs.begin(), costs.end()));
    std::sort(costs.begin(), costs.end());
    EXPECT_DOUBLE_EQ(hist(cvar), 0.5 * (costs[2] + costs[3]));
  }
}

// One case saturates the actuator at once (a tiny effort limit): every candidate fails, naming
// the case; with failed_case_cost it counts at that cost and the candidate does not fail.
TEST(StageCases, FailedCaseFailsTheCandidateNamingItOrCostsThePenalty) {
  const auto spec_with = [](const std::string& extra) {
    std::string s = cases_spec("    aggregate: max" + extra);
    const std::string grid = "      grid: {mass: [0.5, 2.0], x0: [1.0, -0.5]}";
    return s
        .replace(s.find(grid), grid.size(),
                 "      cases:\n        - {name: fine, plant: {mass: 1.0}}\n"
                 "        - {name: weak, plant: {effort_limit: 0.001}}")
        .replace(s.find("objective:"), 0, "episode: {max_saturation_time: 0.05}\n");
  };
  testing::TempDir out;
  const Ran failing = run_spec(spec_with(""), out.path() / "fail", 2);
  const auto& joint = failing.summary["stages"][0]["joints"][0];
  EXPECT_EQ(joint["failures"], 6);
  EXPECT_TRUE(joint["best_cost"].is_null());
  bool named = false;
  for (const auto& r : failing.trials)
    if (r.stage == "tune_sequential" && r.case_name.empty()) {
      EXPECT_FALSE(r.ok);
      EXPECT_EQ(r.reason, FailureReason::kSaturation);
      named = named || r.message.find("case 'weak' failed") != std::string::npos;
    }
  EXPECT_TRUE(named);

  const Ran penalised = run_spec(spec_with("\n    failed_case_cost: 1000"), out.path() / "pen", 2);
  const auto& pj = penalised.summary["stages"][0]["joints"][0];
  EXPECT_EQ(pj["failures"], 0);
  for (const auto& h : pj["history"]) EXPECT_DOUBLE_EQ(h.get<double>(), 1000.0);  // max = penalty
}

// A stage's cases from a suite file, some of them by name; an unknown name is an error at its
// line listing the suite's cases.
TEST(StageCases, SuiteFileCasesByNameAndUnknownNames) {
  testing::TempDir dir;
  dir.write("train.yaml", R"(suite_version: 1
seed: 1
plant: {plugin: test.oscillator}
objective: {plugin: test.iae}
cases:
  - {name: light, plant: {mass: 0.5}}
  - {name: heavy, plant: {mass: 2.0}}
  - {name: far, plant: {x0: 3.0}}
)");
  std::string text = cases_spec("    aggregate: mean");
  const std::string grid = "    cases:\n      grid: {mass: [0.5, 2.0], x0: [1.0, -0.5]}";
  text.replace(text.find(grid), grid.size(), "    cases: {suite: train.yaml, only: [light, far]}");
  const auto file = dir.write("spec.yaml", text);
  auto registry = testing::test_registry();
  const ValidatedSpec spec = validate_spec(load_spec(file), *registry);
  ASSERT_EQ(spec->study[0].cases.size(), 2u);
  EXPECT_EQ(spec->study[0].cases[1].name, "far");
  EXPECT_EQ(spec->study[0].cases[1].plant.params.real("x0"), 3.0);

  text.replace(text.find("[light, far]"), 12, "[light, feather]");
  const auto bad = dir.write("bad.yaml", text);
  const auto e = testing::thrown<InputError>(
      [&] { (void)load_spec(bad); },
      "unknown case 'feather' in train\\.yaml; its cases: light, heavy, far");
  ASSERT_TRUE(e);
  ASSERT_EQ(e->diagnostics().size(), 1u);
  const Diagnostic& d = e->diagnostics()[0];
  EXPECT_EQ(d.key_path, "study[0].cases.only");
  EXPECT_EQ(d.mark.line, 13);
}

// A compare stage on training and held-out cases: every set on every case, a table per role
// whose numbers follow from the per-episode results, and the baseline's episode on a case equal
// to the same episode run on its own.
TEST(StageCases, CompareOnTrainAndHeldOutCasesTablesPerRole) {
  std::string text = cases_spec("    aggregate: mean");
  const std::string compare = "  - {stage: compare, controllers: [baseline, tuned]}";
  text.replace(text.find(compare), compare.size(), R"(  - stage: compare
    controllers: [baseline, tuned]
    cases:
      train: {grid: {mass: [0.5, 2.0], x0: [1.0, -0.5]}}
      held_out:
        cases:
          - {name: heavier, plant: {mass: 3.0}}
          - {name: lighter_far, plant: {mass: 0.3, x0: 2.0}})");
  testing::TempDir out;
  const Ran ran = run_spec(text, out.path() / "run", 2);
  const auto& cases = ran.summary["stages"][1]["cases"];
  EXPECT_EQ(cases["baseline"], "baseline");
  ASSERT_EQ(cases["names"]["train"].size(), 4u);
  ASSERT_EQ(cases["names"]["held_out"].size(), 2u);
  ASSERT_EQ(cases["results"].size(), 2u * 6u);
  for (const char* role : {"train", "held_out"}) {
    const auto& table = cases["tables"][role];
    ASSERT_EQ(table.size(), 2u);
    EXPECT_FALSE(table[0].contains("wins"));  // the baseline itself
    std::int64_t wins = 0, losses = 0, ties = 0;
    std::vector<double> base, tuned;
    for (const auto& r : cases["results"]) {
      if (r["role"] != role) continue;
      (r["controller_set"] == "baseline" ? base : tuned).push_back(r["cost"].get<double>());
    }
    ASSERT_EQ(base.size(), tuned.size());
    for (std::size_t i = 0; i < base.size(); ++i) {
      wins += tuned[i] < base[i];
      losses += tuned[i] > base[i];
      ties += tuned[i] == base[i];
    }
    EXPECT_EQ(table[1]["wins"], wins) << role;
    EXPECT_EQ(table[1]["losses"], losses) << role;
    EXPECT_EQ(table[1]["ties"], ties) << role;
    EXPECT_DOUBLE_EQ(table[0]["cost_mean"].get<double>(),
                     aggregate_costs(Aggregate::kMean, 0, base));
    EXPECT_DOUBLE_EQ(table[1]["cost_worst"].get<double>(),
                     *std::max_element(tuned.begin(), tuned.end()));
    EXPECT_TRUE(table[1]["iae_mean"].is_number());
  }
  // The compare stage scores all joints (here the only one), as its first episode does.
  for (const auto& r : cases["results"]) {
    if (r["controller_set"] == "baseline" && r["case"] == "heavier") {
      EXPECT_NEAR(r["cost"].get<double>(), baseline_cost_on("3.0", "1.0", "heavier"), 1e-12);
    }
  }
}

// A case's `controller:` block sets a parameter of every controller that declares it (what the
// controllers believe in that case) and leaves the others as they are: a soft PD that believes
// the stiff gain scores exactly what the stiff PD scores, and a controller without that
// parameter scores what it scores on the nominal case.
TEST(StageCases, ACaseSetsTheControllerParametersThatItsControllersDeclare) {
  const std::string text = R"(spec_version: 1
name: oscillator-beliefs
seed: 5
plant: {plugin: test.oscillator, duration: 2.0, x0: 1.0}
controllers:
  soft:
    - {plugin: test.pd, joints: all, kp: 2.0, kd: 0.5}
  stiff:
    - {plugin: test.pd, joints: all, kp: 8.0, kd: 0.5}
  scaled:
    - {plugin: test.scaled_pd, joints: all, base_kp: 2.0, base_kd: 0.5}
objective: {plugin: test.iae, effort_weight: 0.01}
study:
  - stage: compare
    controllers: [soft, stiff, scaled]
    cases:
      cases:
        - {name: nominal}
        - {name: believes_stiff, controller: {kp: 8.0}}
)";
  testing::TempDir out;
  const Ran ran = run_spec(text, out.path() / "run", 2);
  std::map<std::string, double> cost;
  for (const auto& r : ran.summary["stages"][0]["cases"]["results"])
    cost[r["controller_set"].get<std::string>() + "@" + r["case"].get<std::string>()] =
        r["cost"].get<double>();
  ASSERT_EQ(cost.size(), 6u);
  EXPECT_NE(cost["soft@nominal"], cost["stiff@nominal"]);
  EXPECT_EQ(cost["soft@believes_stiff"], cost["stiff@nominal"]);
  EXPECT_EQ(cost["stiff@believes_stiff"], cost["stiff@nominal"]);
  EXPECT_EQ(cost["scaled@believes_stiff"], cost["scaled@nominal"]);

  // A parameter no controller of the run has, and a value its controllers refuse, are errors
  // at check time with the case's line.
  auto registry = testing::test_and_first_party_registry();
  testing::TempDir spec_dir;
  std::string unknown = text;
  unknown.replace(unknown.find("controller: {kp: 8.0}"), 21, "controller: {kq: 8.0}");
  Spec bad = load_spec(spec_dir.write("unknown.yaml", unknown));
  SIMTUNE_EXPECT_THROWS_MESSAGE(
      (void)validate_spec(bad, *registry), InputError,
      "unknown.yaml:19:51: study\\[0\\]\\.cases\\.cases\\[1\\]\\.controller\\.kq: no controller of "
      "this run "
      "has a parameter 'kq' for the case to set; its controllers: test.pd, test.scaled_pd");
  std::string refused = text;
  refused.replace(refused.find("controller: {kp: 8.0}"), 21, "controller: {kp: abc}");
  Spec bad_value = load_spec(spec_dir.write("refused.yaml", refused));
  SIMTUNE_EXPECT_THROWS_MESSAGE((void)validate_spec(bad_value, *registry), InputError,
                                "^[^\\n]*refused.yaml:19:51: [^\\n]*controller\\.kp: expected real "
                                "list, found 'abc' \\(for controller 'test.pd'\\)$");

  // The same plant under another belief is another case: held out against the nominal one.
  std::string roles = text;
  roles.replace(roles.find("      cases:\n        - {name: nominal}"), 38,
                "      train: {cases: [{name: nominal}]}\n      held_out:\n        cases:");
  Spec held_out = load_spec(spec_dir.write("roles.yaml", roles));
  EXPECT_NO_THROW((void)validate_spec(held_out, *registry)) << roles;
}

}  // namespace
}  // namespace simtune
