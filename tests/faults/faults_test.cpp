// Faulty plugins are contained: a plugin that throws from any lifecycle call, returns NaN or takes
// too long ends its trial as a failure that names the plugin and carries its message; the study
// goes on; the journal stays intact. Faults that cannot leave a study meaningful (an optimizer that
// cannot propose, a calibration that fails) end it with a clear error, exit code 1, and the
// journal keeps every trial recorded before.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "journal_check.hpp"
#include "plugin/registry.hpp"
#include "spec/spec.hpp"
#include "study/study.hpp"
#include "test_support.hpp"

namespace simtune {
namespace {

// One fault, as the YAML of the component that carries it.
struct Faults {
  std::string plant;      // extra keys of the plant, e.g. ", fault: step, at: 3"
  std::string candidate;  // of the tuned candidate (built per trial)
  std::string bad_set;    // of the controller in set `bad` (built when the study starts)
  std::string objective;
  std::string optimizer;
  std::string stages;  // replaces the default stages when not empty
};

constexpr int kEvaluations = 4;

std::string spec_text(const Faults& f) {
  const std::string stages =
      !f.stages.empty() ? f.stages
                        : "  - stage: tune\n"
                          "    from: good\n"
                          "    joints: [x]\n"
                          "    candidate: {plugin: fault.controller" +
                              f.candidate +
                              ", search: {kp: [0.5, 5.0]}}\n"
                              "    optimizer: {plugin: fault.optimizer" +
                              f.optimizer + ", evaluations: " + std::to_string(kEvaluations) +
                              "}\n"
                              "  - {stage: compare, controllers: [good, bad, tuned]}\n";
  return "spec_version: 1\n"
         "name: faults\n"
         "seed: 3\n"
         "plant: {plugin: fault.plant, duration: 0.5" +
         f.plant +
         "}\n"
         "controllers:\n"
         "  good: [{plugin: fault.controller, joints: all, kp: 3.0}]\n"
         "  bad: [{plugin: fault.controller, joints: all" +
         f.bad_set +
         "}]\n"
         "objective: {plugin: fault.objective" +
         f.objective +
         "}\n"
         "episode: {trial_timeout: 0.25}\n"
         "study:\n" +
         stages;
}

struct StudyRun {
  nlohmann::json summary;
  std::optional<std::string> input_error;    // the study could not start (exit 2)
  std::optional<std::string> runtime_error;  // the study stopped (exit 1)
  bool had_failures = false;
  testing::JournalCheck journal;
  std::filesystem::path out;  // the run folder
};

class FaultyStudy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    registry_ = std::make_unique<Registry>(
        testing::isolated_options({testing::plugin_dir("faulty").string()}));
    registry_->discover();
  }
  static void TearDownTestSuite() { registry_.reset(); }

  // Runs into a new folder, or into `into` when given.
  StudyRun run(const Faults& faults, const std::filesystem::path& into = {}) {
    StudyRun r;
    const auto file = tmp_.write("spec.yaml", spec_text(faults));
    const auto out = into.empty() ? tmp_.path() / ("run" + std::to_string(runs_++)) : into;
    r.out = out;
    try {
      const ValidatedSpec spec = validate_spec(load_spec(file), *registry_);
      RunOptions options;
      options.out_dir = out;
      options.jobs = 1;
      options.progress = false;
      options.write_traces = false;
      Study study(spec, *registry_, options);
      r.summary = study.run();
      r.had_failures = study.had_failures();
    } catch (const InputError& e) {
      std::string text;
      for (const auto& d : e.diagnostics()) text += d.str() + "\n";
      r.input_error = text;
    } catch (const std::exception& e) {
      r.runtime_error = e.what();
    }
    r.journal = testing::check_journal(out / "journal.sqlite");
    if (std::ifstream in(out / "summary.json"); in && r.summary.is_null())
      r.summary = nlohmann::json::parse(in, nullptr, false);
    return r;
  }

  // The journal holds exactly `count` intact trials.
  static void expect_intact(const StudyRun& r, std::size_t count) {
    ASSERT_TRUE(r.journal.opened);
    EXPECT_EQ(r.journal.integrity, "ok");
    EXPECT_TRUE(r.journal.problems.empty()) << r.journal.problems.front();
    EXPECT_EQ(r.journal.rows.size(), count);
  }

  // Every trial of the tune stage failed with `reason`, naming `plugin` and `message`; the
  // study went on to the compare stage.
  static void expect_trials_failed(const StudyRun& r, const std::string& reason,
                                   const std::string& plugin, const std::string& message) {
    ASSERT_FALSE(r.input_error) << *r.input_error;
    ASSERT_FALSE(r.runtime_error) << *r.runtime_error;
    std::size_t tune_rows = 0;
    for (const auto& row : r.journal.rows) {
      if (row.stage != "tune") continue;
      ++tune_rows;
      EXPECT_FALSE(row.ok);
      EXPECT_EQ(row.reason, reason) << row.message;
      EXPECT_NE(row.message.find(plugin), std::string::npos) << row.message;
      EXPECT_NE(row.message.find(message), std::string::npos) << row.message;
    }
    EXPECT_EQ(tune_rows, static_cast<std::size_t>(kEvaluations));
    ASSERT_EQ(r.summary["stages"].size(), 2u);  // the compare stage ran
    EXPECT_TRUE(r.summary["compare"]["good"]["ok"].get<bool>())
        << r.summary["compare"]["good"].dump();
  }

  testing::TempDir tmp_;
  int runs_ = 0;
  static std::unique_ptr<Registry> registry_;
};
std::unique_ptr<Registry> FaultyStudy::registry_;

TEST_F(FaultyStudy, WithoutFaultsTheStudySucceeds) {
  const StudyRun r = run({});
  ASSERT_FALSE(r.input_error) << *r.input_error;
  ASSERT_FALSE(r.runtime_error) << *r.runtime_error;
  EXPECT_FALSE(r.had_failures);
  expect_intact(r, kEvaluations + 3);
  for (const char* set : {"good", "bad", "tuned"})
    EXPECT_TRUE(r.summary["compare"][set]["ok"].get<bool>()) << set;
}

// ---- controller faults: trial-level -------------------------------------------------------
struct ControllerFault {
  const char* call;
  const char* reason;
};
class ControllerFaults : public FaultyStudy,
                         public ::testing::WithParamInterface<ControllerFault> {};

TEST_P(ControllerFaults, EndTheTrialNamingThePluginAndTheStudyGoesOn) {
  const std::string message = std::string("boom from ") + GetParam().call;
  const std::string fault =
      std::string(", fault: ") + GetParam().call + ", at: 2, message: '" + message + "'";
  Faults f;
  f.candidate = fault;
  // Construction and binding are checked when the study starts (see ControllerBuiltAtStart);
  // the set `bad` carries the faults that only show during an episode.
  const bool at_start =
      std::string(GetParam().call) == "constructor" || std::string(GetParam().call) == "bind";
  if (!at_start) f.bad_set = fault;
  const StudyRun r = run(f);
  expect_trials_failed(r, GetParam().reason, "fault.controller", message);
  EXPECT_TRUE(r.had_failures);  // the tune stage found no feasible candidate
  if (!at_start) {
    EXPECT_FALSE(r.summary["compare"]["bad"]["ok"].get<bool>());
    EXPECT_EQ(r.summary["compare"]["bad"]["reason"], GetParam().reason);
  }
  expect_intact(r, kEvaluations + 3);
}

INSTANTIATE_TEST_SUITE_P(EveryCall, ControllerFaults,
                         ::testing::Values(ControllerFault{"constructor", "controller_error"},
                                           ControllerFault{"bind", "controller_error"},
                                           ControllerFault{"reset", "controller_error"},
                                           ControllerFault{"update", "controller_error"},
                                           ControllerFault{"telemetry", "controller_error"}),
                         [](const auto& info) { return std::string(info.param.call); });

TEST_F(FaultyStudy, NanEffortEndsTheTrialNamingTheController) {
  Faults f;
  f.candidate = ", fault: nan_effort, at: 3";
  f.bad_set = f.candidate;
  const StudyRun r = run(f);
  expect_trials_failed(r, "controller_error", "fault.controller", "non-finite effort");
  expect_intact(r, kEvaluations + 3);
}

TEST_F(FaultyStudy, SlowControllerIsStoppedByTheTrialTimeout) {
  Faults f;
  f.candidate = ", fault: slow_update, at: 1, sleep: 0.01";  // 50 ticks: 0.5 s > 0.25 s
  const StudyRun r = run(f);
  expect_trials_failed(r, "timeout", "", "wall-time budget");
  expect_intact(r, kEvaluations + 3);
}

TEST_F(FaultyStudy, NonStandardExceptionFromUpdateIsContained) {
  Faults f;
  f.candidate = ", fault: update, non_std: true";
  f.bad_set = f.candidate;
  const StudyRun r = run(f);
  expect_trials_failed(r, "controller_error", "fault.controller", "update");
  expect_intact(r, kEvaluations + 3);
}

TEST_F(FaultyStudy, ControllerBuiltAtStartIsAnInputErrorNamingPluginAndMessage) {
  for (const char* call : {"constructor", "bind"}) {
    Faults f;
    f.bad_set = std::string(", fault: ") + call + ", message: 'bad from " + call + "'";
    const StudyRun r = run(f);
    ASSERT_TRUE(r.input_error) << call;
    EXPECT_NE(r.input_error->find("controllers.bad[0]"), std::string::npos) << *r.input_error;
    EXPECT_NE(r.input_error->find("fault.controller"), std::string::npos) << *r.input_error;
    EXPECT_NE(r.input_error->find(std::string("bad from ") + call), std::string::npos)
        << *r.input_error;
    EXPECT_FALSE(r.journal.opened);  // nothing was started, nothing written
  }
}

// ---- plant faults ----------------------------------------------------------------------------
struct PlantFault {
  const char* call;
  const char* reason;
  const char* text;  // expected in the message
};
class PlantFaults : public FaultyStudy, public ::testing::WithParamInterface<PlantFault> {};

TEST_P(PlantFaults, EndEveryTrialNamingThePlantAndTheStudyGoesOn) {
  Faults f;
  f.plant = std::string(", fault: ") + GetParam().call + ", at: 2, sleep: 0.01, message: 'boom'";
  const StudyRun r = run(f);
  ASSERT_FALSE(r.input_error) << *r.input_error;
  ASSERT_FALSE(r.runtime_error) << *r.runtime_error;
  EXPECT_TRUE(r.had_failures);
  ASSERT_EQ(r.summary["stages"].size(), 2u);
  expect_intact(r, kEvaluations + 3);
  for (const auto& row : r.journal.rows) {
    EXPECT_FALSE(row.ok);
    EXPECT_EQ(row.reason, GetParam().reason) << row.message;
    EXPECT_NE(row.message.find(GetParam().text), std::string::npos) << row.message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    EveryCall, PlantFaults,
    ::testing::Values(PlantFault{"reset", "plant_error", "plant 'fault.plant'"},
                      PlantFault{"observe", "plant_error", "plant 'fault.plant'"},
                      PlantFault{"step", "plant_error", "plant 'fault.plant'"},
                      PlantFault{"nan_state", "non_finite", "non-finite"},
                      PlantFault{"slow_step", "timeout", "wall-time budget"}),
    [](const auto& info) { return std::string(info.param.call); });

TEST_F(FaultyStudy, PlantStatsFaultLosesOnlyTheStats) {
  Faults f;
  f.plant = ", fault: episode_stats";
  const StudyRun r = run(f);
  ASSERT_FALSE(r.runtime_error) << *r.runtime_error;
  expect_intact(r, kEvaluations + 3);
  for (const auto& row : r.journal.rows) EXPECT_TRUE(row.ok) << row.message;
}

TEST_F(FaultyStudy, PlantConstructorFaultStopsTheStudyBeforeItStarts) {
  Faults f;
  f.plant = ", fault: constructor, message: 'no robot today'";
  const StudyRun r = run(f);
  ASSERT_TRUE(r.input_error);
  EXPECT_NE(r.input_error->find("fault.plant"), std::string::npos) << *r.input_error;
  EXPECT_NE(r.input_error->find("no robot today"), std::string::npos) << *r.input_error;
}

// ---- objective faults ------------------------------------------------------------------------
TEST_F(FaultyStudy, ObjectiveFaultsEndTheTrialNamingTheObjective) {
  for (const char* fault : {"constructor", "evaluate", "nan_cost", "inf_cost"}) {
    SCOPED_TRACE(fault);
    Faults f;
    f.objective = std::string(", fault: ") + fault + ", message: 'cannot score'";
    const StudyRun r = run(f);
    ASSERT_FALSE(r.input_error) << *r.input_error;
    ASSERT_FALSE(r.runtime_error) << *r.runtime_error;
    ASSERT_EQ(r.summary["stages"].size(), 2u);
    expect_intact(r, kEvaluations + 3);
    const bool throws = std::string(fault) == "constructor" || std::string(fault) == "evaluate";
    for (const auto& row : r.journal.rows) {
      EXPECT_EQ(row.reason, "objective_error");
      EXPECT_NE(row.message.find("fault.objective"), std::string::npos) << row.message;
      EXPECT_NE(row.message.find(throws ? "cannot score" : "non-finite"), std::string::npos)
          << row.message;
    }
  }
}

// ---- optimizer faults: they end the study ----------------------------------------------------
TEST_F(FaultyStudy, OptimizerFaultsEndTheStudyClearlyAndKeepTheJournal) {
  struct Case {
    const char* fault;
    std::size_t recorded;  // trials in the journal when the study stops
  };
  for (const Case c : {Case{"constructor", 0}, Case{"begin", 0}, Case{"ask", 2}, Case{"tell", 3}}) {
    SCOPED_TRACE(c.fault);
    Faults f;
    f.optimizer = std::string(", fault: ") + c.fault + ", at: 2, message: 'no more ideas'";
    const StudyRun r = run(f);
    ASSERT_FALSE(r.input_error) << *r.input_error;
    ASSERT_TRUE(r.runtime_error);
    EXPECT_NE(r.runtime_error->find("fault.optimizer"), std::string::npos) << *r.runtime_error;
    EXPECT_NE(r.runtime_error->find("no more ideas"), std::string::npos) << *r.runtime_error;
    if (c.recorded > 0) {
      expect_intact(r, c.recorded);
    } else {
      // Nothing recorded, so nothing is left that would refuse a retry (see the next test).
      EXPECT_FALSE(std::filesystem::exists(r.out)) << r.out;
    }
  }
}

TEST_F(FaultyStudy, RunThatRecordedNothingCanBeRetriedIntoTheSameFolder) {
  const auto folder = tmp_.path() / "retry";
  Faults f;
  f.optimizer = ", fault: begin, at: 0, message: 'not today'";
  const StudyRun failed = run(f, folder);
  ASSERT_TRUE(failed.runtime_error);
  const StudyRun retry = run(Faults{}, folder);
  ASSERT_FALSE(retry.input_error) << *retry.input_error;
  ASSERT_FALSE(retry.runtime_error) << *retry.runtime_error;
  expect_intact(retry, kEvaluations + 3);
  // A run that recorded something keeps its folder: the same retry is refused.
  Faults late;
  late.optimizer = ", fault: ask, at: 2, message: 'no more ideas'";
  const auto kept = tmp_.path() / "kept";
  ASSERT_TRUE(run(late, kept).runtime_error);
  const StudyRun refused = run(Faults{}, kept);
  ASSERT_TRUE(refused.runtime_error);
  EXPECT_NE(refused.runtime_error->find("already exists"), std::string::npos)
      << *refused.runtime_error;
  EXPECT_EQ(refused.journal.rows.size(), 2u);
}

TEST_F(FaultyStudy, OptimizerAskFaultExitsOneThroughTheCli) {
  Faults f;
  f.optimizer = ", fault: ask, at: 2, message: 'no more ideas'";
  const auto file = tmp_.write("cli.yaml", spec_text(f));
  const auto out = tmp_.path() / "cli-run";
  std::string text;
  const int code = testing::run_command(std::string(SIMTUNE_BINARY) + " --plugin-path " +
                                            testing::plugin_dir("faulty").string() + " run " +
                                            file.string() + " --jobs 1 --out " + out.string(),
                                        &text);
  EXPECT_EQ(code, 1) << text;
  EXPECT_NE(text.find("error: "), std::string::npos) << text;
  EXPECT_NE(text.find("fault.optimizer"), std::string::npos) << text;
  EXPECT_NE(text.find("no more ideas"), std::string::npos) << text;
  const auto journal = testing::check_journal(out / "journal.sqlite");
  EXPECT_EQ(journal.integrity, "ok");
  EXPECT_EQ(journal.rows.size(), 2u);
}

// ---- calibration faults ----------------------------------------------------------------------
TEST_F(FaultyStudy, CalibrationFaultEndsTheStudyAndKeepsEarlierTrials) {
  Faults f;
  f.bad_set = ", fault: calibrate, message: 'no oscillation'";
  f.stages =
      "  - {stage: compare, controllers: [good]}\n"
      "  - {stage: calibrate, controllers: [bad]}\n";
  const StudyRun r = run(f);
  ASSERT_TRUE(r.runtime_error);
  EXPECT_NE(r.runtime_error->find("fault.controller"), std::string::npos) << *r.runtime_error;
  EXPECT_NE(r.runtime_error->find("no oscillation"), std::string::npos) << *r.runtime_error;
  expect_intact(r, 1);
  // Issue 16, item 16: a failed calibration wrote no summary.json. It now holds the finished
  // compare stage and the failed calibration with its error and episode count.
  ASSERT_TRUE(r.summary.is_object()) << "no summary.json after a failed calibration";
  EXPECT_TRUE(r.summary.value("failed", false));
  ASSERT_EQ(r.summary["stages"].size(), 2u);
  EXPECT_EQ(r.summary["stages"][0]["stage"], "compare");
  EXPECT_TRUE(r.summary["stages"][1].value("failed", false));
  EXPECT_NE(r.summary["stages"][1]["error"].get<std::string>().find("no oscillation"),
            std::string::npos);
  EXPECT_EQ(r.summary["calibration_episodes"], 2);  // fault.controller runs two, then throws
  EXPECT_NE(r.runtime_error->find("after 2 calibration episodes"), std::string::npos)
      << *r.runtime_error;
}

// ---- what only --isolate contains ----------------------------------------------------------
class Isolation : public FaultyStudy {
 protected:
  // Runs the CLI on a study whose candidate carries `fault`; returns the exit code (-1 when the
  // process died from a signal) and the journal.
  int run_cli(const std::string& fault, bool isolate, testing::JournalCheck* journal,
              std::string* output, int evaluations = kEvaluations) {
    Faults f;
    f.stages =
        "  - stage: tune\n"
        "    from: good\n"
        "    joints: [x]\n"
        "    candidate: {plugin: fault.controller" +
        fault +
        ", search: {kp: [0.5, 5.0]}}\n"
        "    optimizer: {plugin: fault.optimizer, evaluations: " +
        std::to_string(evaluations) +
        "}\n"
        "  - {stage: compare, controllers: [good, tuned]}\n";
    const auto file = tmp_.write("isolate.yaml", spec_text(f));
    const auto out = tmp_.path() / ("isolate" + std::to_string(runs_++));
    // Under AddressSanitizer its SEGV handler would symbolise a report for seconds before the
    // child dies (past the kill budget): let the signal end the child at once, as in Release.
    const int code = testing::run_command(
        std::string("ASAN_OPTIONS=\"$ASAN_OPTIONS:handle_segv=0\" ") + SIMTUNE_BINARY +
            " --plugin-path " + testing::plugin_dir("faulty").string() + " run " + file.string() +
            " --jobs 2 --no-traces --out " + out.string() + (isolate ? " --isolate" : ""),
        output);
    *journal = testing::check_journal(out / "journal.sqlite");
    return code;
  }
};

TEST_F(Isolation, ACrashingPluginFailsOnlyItsTrial) {
  testing::JournalCheck journal;
  std::string out;
  EXPECT_EQ(run_cli(", fault: crash, at: 3", true, &journal, &out), 1) << out;  // no feasible point
  expect_intact({{}, {}, {}, false, journal, {}}, kEvaluations + 2);
  for (const auto& row : journal.rows) {
    if (row.stage != "tune") {
      EXPECT_TRUE(row.ok) << row.message;  // the study went on to compare
      continue;
    }
    EXPECT_EQ(row.reason, "plant_error");
    EXPECT_NE(row.message.find("--isolate"), std::string::npos) << row.message;
  }
}

TEST_F(Isolation, WithoutItACrashEndsTheRunButTheJournalSurvives) {
  testing::JournalCheck journal;
  std::string out;
  EXPECT_NE(run_cli(", fault: crash, at: 3", false, &journal, &out), 0) << out;
  ASSERT_TRUE(journal.opened);
  EXPECT_EQ(journal.integrity, "ok");
  EXPECT_TRUE(journal.problems.empty());
  EXPECT_TRUE(journal.rows.empty());  // the first trial crashed the process
}

TEST_F(Isolation, ACallThatNeverReturnsIsKilledAtTheBudget) {
  testing::JournalCheck journal;
  std::string out;
  EXPECT_EQ(run_cli(", fault: hang, at: 2", true, &journal, &out, 2), 1) << out;
  expect_intact({{}, {}, {}, false, journal, {}}, 2 + 2);
  for (const auto& row : journal.rows)
    if (row.stage == "tune") {
      EXPECT_EQ(row.reason, "timeout");
      EXPECT_NE(row.message.find("never returns"), std::string::npos) << row.message;
    }
}

}  // namespace
}  // namespace simtune
