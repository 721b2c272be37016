// One tuning study through every executor the CLI offers: threads (`--jobs`) and one forked child
// per trial (`--isolate`) must give the same summary, trial for trial (tests/mpi/mpi_test.cpp adds
// MPI ranks). The study (tests/specs/two_loops_gp_ei.yaml) tunes loop a of two with gp_ei, whose
// asks depend on every cost told, and scores only the tuned loop: an executor that scored both
// loops, or handed a result to the wrong trial, gives other numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "comparable_summary.hpp"
#include "test_support.hpp"

namespace simtune {
namespace {

namespace fs = std::filesystem;

fs::path two_loops_spec() {
  return fs::path(SIMTUNE_SOURCE_ROOT) / "tests/specs/two_loops_gp_ei.yaml";
}

// Runs `simtune run` on the spec with extra flags; returns summary.json without run details.
nlohmann::json run_summary(const fs::path& out, const std::string& flags) {
  std::string output;
  const int code =
      testing::run_command(std::string(SIMTUNE_BINARY) + " run " + two_loops_spec().string() +
                               " --no-traces --out " + out.string() + " " + flags,
                           &output);
  EXPECT_EQ(code, 0) << output;
  std::ifstream in(out / "summary.json");
  if (!in) return nullptr;
  return testing::comparable_summary(nlohmann::json::parse(in));
}

TEST(Executors, ThreadsAndIsolatedChildrenGiveTheSameTuningStudy) {
  testing::TempDir tmp;
  const auto serial = run_summary(tmp.path() / "serial", "--jobs 1");
  const auto threads = run_summary(tmp.path() / "threads", "--jobs 2");
  const auto isolated = run_summary(tmp.path() / "isolated", "--jobs 2 --isolate");
  ASSERT_FALSE(serial.is_null());
  EXPECT_EQ(serial, threads);
  EXPECT_EQ(serial, isolated);

  // The known answer that ties the tuning trials to the objective's joints: trial 1 is the
  // candidate at its own values, which are the baseline's, so its cost is the baseline's cost on
  // loop a alone (the compare stage's `cost.a`), not loop a plus loop b.
  const auto& joint = serial["stages"][0]["joints"][0];
  ASSERT_EQ(joint["history"].size(), 10u);
  const auto& baseline = serial["compare"]["baseline"];
  const double cost_a = baseline["metrics"]["cost.a"].get<double>();
  const double cost_b = baseline["metrics"]["cost.b"].get<double>();
  ASSERT_GT(cost_b, 0.1 * cost_a);  // loop b's share is large enough to notice
  for (const auto* s : {&serial, &isolated}) {
    const double first = (*s)["stages"][0]["joints"][0]["history"][0].get<double>();
    EXPECT_NEAR(first, cost_a, 1e-9 * cost_a);
  }
  EXPECT_LT(joint["best_cost"].get<double>(), cost_a);
}

std::string file_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Issue 24: a calibrate stage's experiments (one per joint) and a compare stage's episodes with
// their traces go through the executor like tuning trials, so --jobs runs them at once and
// --isolate runs each in a child; the numbers and the trace file must not change with either.
TEST(Executors, CalibrationAndCompareTracesAreTheSameOnThreadsAndInIsolatedChildren) {
  testing::TempDir tmp;
  const fs::path spec = fs::path(SIMTUNE_SOURCE_ROOT) / "tests/specs/two_lags_zn.yaml";
  auto run = [&](const std::string& name, const std::string& flags) {
    std::string output;
    const fs::path out = tmp.path() / name;
    const int code = testing::run_command(std::string(SIMTUNE_BINARY) + " run " + spec.string() +
                                              " --out " + out.string() + " " + flags,
                                          &output);
    EXPECT_EQ(code, 0) << output;
    std::ifstream in(out / "summary.json");
    nlohmann::json summary = in ? nlohmann::json::parse(in) : nlohmann::json();
    return std::make_pair(testing::comparable_summary(summary),
                          file_text(out / "traces" / "compare_zn.csv"));
  };
  const auto [serial, serial_trace] = run("serial", "--jobs 1");
  const auto [threads, threads_trace] = run("threads", "--jobs 2");
  const auto [isolated, isolated_trace] = run("isolated", "--jobs 2 --isolate");
  ASSERT_FALSE(serial.is_null());
  EXPECT_EQ(serial, threads);
  EXPECT_EQ(serial, isolated);
  ASSERT_GT(serial_trace.size(), 1000u);
  EXPECT_EQ(serial_trace, threads_trace);
  EXPECT_EQ(serial_trace, isolated_trace);

  // The known answers: both loops have Ku = 8; Tu is 2 pi / sqrt(3) for a and half that for b
  // (the 2 ms sample-and-hold moves them by a fraction of a per cent). A result handed to the
  // wrong joint swaps the two periods.
  const auto& joints = serial["stages"][0]["results"]["zn"][0]["report"]["joints"];
  ASSERT_EQ(joints.size(), 2u);
  const double tu = 2 * 3.141592653589793 / std::sqrt(3.0);
  EXPECT_EQ(joints[0]["joint"], "a");
  EXPECT_NEAR(joints[0]["Ku"].get<double>(), 8.0, 0.1);
  EXPECT_NEAR(joints[0]["Tu"].get<double>(), tu, 0.02 * tu);
  EXPECT_EQ(joints[1]["joint"], "b");
  EXPECT_NEAR(joints[1]["Ku"].get<double>(), 8.0, 0.1);
  EXPECT_NEAR(joints[1]["Tu"].get<double>(), tu / 2, 0.02 * tu / 2);
}

}  // namespace
}  // namespace simtune
