// What the calibrate and compare stages hand to the run's executor (issue 24): every calibration
// experiment of the stage in one batch, and the compare stage's episodes with their traces, so
// that --jobs, --isolate and MPI cover them like tuning trials. An executor that records its
// batches sees them; the calibration it computes equals the one computed without it.
#include <gtest/gtest.h>

#include <any>
#include <filesystem>
#include <string>
#include <vector>

#include "exec/executor.hpp"
#include "spec/spec.hpp"
#include "study/study.hpp"
#include "test_support.hpp"

namespace simtune {
namespace {

namespace fs = std::filesystem;

// Runs every batch on threads and notes, per batch, each task's kind: "experiment <i>",
// "episode" or "episode+trace".
class RecordingExecutor final : public TrialExecutor {
 public:
  RecordingExecutor(std::vector<const TrialFactory*> factories, std::size_t jobs,
                    std::vector<std::vector<std::string>>& batches)
      : inner_(std::move(factories), jobs), batches_(batches) {}
  void evaluate(std::span<TrialTask> tasks) override {
    std::vector<std::string>& batch = batches_.emplace_back();
    for (const TrialTask& t : tasks)
      batch.push_back(t.experiment ? "experiment " + std::to_string(*t.experiment)
                                   : (t.keep_trace ? "episode+trace" : "episode"));
    inner_.evaluate(tasks);
  }
  [[nodiscard]] std::size_t width() const override { return inner_.width(); }

 private:
  LocalExecutor inner_;
  std::vector<std::vector<std::string>>& batches_;
};

TEST(StageTasks, CalibrationExperimentsAndCompareTracesGoThroughTheExecutor) {
  testing::TempDir out;
  auto registry = testing::test_and_first_party_registry();
  const ValidatedSpec spec = validate_spec(
      load_spec(fs::path(SIMTUNE_SOURCE_ROOT) / "tests/specs/two_lags_zn.yaml"), *registry);
  std::vector<std::vector<std::string>> batches;
  RunOptions o;
  o.out_dir = out.path() / "run";
  o.jobs = 2;
  o.progress = false;
  o.make_executor = [&](std::vector<const TrialFactory*> factories, std::size_t jobs) {
    return std::make_unique<RecordingExecutor>(std::move(factories), jobs, batches);
  };
  Study study(spec, *registry, o);
  const RunSummary summary = study.run();

  // The calibrate stage: one batch with both joints' experiments; the compare stage: one episode
  // that keeps its trace. Nothing ran beside the executor.
  ASSERT_EQ(batches.size(), 2u);
  EXPECT_EQ(batches[0], (std::vector<std::string>{"experiment 0", "experiment 1"}));
  EXPECT_EQ(batches[1], (std::vector<std::string>{"episode+trace"}));
  EXPECT_GT(fs::file_size(o.out_dir / "traces" / "compare_zn.csv"), 1000u);

  // The same calibration computed one experiment after another, without an executor.
  const auto* cal = std::any_cast<CalibrateStageSummary>(&summary.stages.at(0).body);
  ASSERT_NE(cal, nullptr);
  const TrialFactory factory(spec, *registry);
  ResolvedSet set = factory.resolve(spec->controllers.at(0));
  std::int64_t episodes = -1;
  const Calibration serial = calibrate_controller(factory, set.members.at(0),
                                                  calibration_seed(spec, 0, "zn", 0), &episodes);
  EXPECT_EQ(cal->results.at("zn").at(0).report, serial.report);
  EXPECT_EQ(cal->results.at("zn").at(0).episodes, episodes);
  EXPECT_GT(episodes, 4);
}

}  // namespace
}  // namespace simtune
