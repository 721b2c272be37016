// One tuning study through every executor the CLI offers: threads (`--jobs`) and one forked child
// per trial (`--isolate`) must give the same summary, trial for trial (tests/mpi/mpi_test.cpp adds
// MPI ranks). The study (tests/specs/two_loops_gp_ei.yaml) tunes loop a of two with gp_ei, whose
// asks depend on every cost told, and scores only the tuned loop: an executor that scored both
// loops, or handed a result to the wrong trial, gives other numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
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

}  // namespace
}  // namespace simtune
