// The MPI executor end to end, through `mpirun -np 2 simtune ...` on loopback: a study and a
// bench give the same summary as a single process (the known answer: the same trials with the
// same seeds), every trial is accounted to a rank, and a worker that dies or hangs mid-trial
// fails that trial (plant_error / timeout) while the run finishes on rank 0.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "comparable_summary.hpp"

namespace {

namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ =
        fs::temp_directory_path() / ("simtune-mpi-" + std::to_string(rd()) + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  [[nodiscard]] const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name) << text;
    return path_ / name;
  }

 private:
  fs::path path_;
};

struct Outcome {
  int code = -1;
  std::string output;  // stdout and stderr
};

Outcome run(const std::string& command) {
  Outcome o;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return o;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe)) o.output += buf;
  const int status = ::pclose(pipe);
  o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

std::string simtune() {
  return std::string(SIMTUNE_BINARY) + " --plugin-path " + TEST_PLUGIN_DIR + " --plugin-path " +
         MPI_TEST_PLUGIN_DIR;
}

// `env` is a list of VAR=value for rank 0 and the workers (mpirun -x).
std::string mpirun(int ranks, const std::vector<std::string>& env, bool recovery = false) {
  std::string cmd = std::string(SIMTUNE_MPIEXEC) + " --oversubscribe --allow-run-as-root";
  if (recovery) cmd += " --enable-recovery";
  for (const auto& e : env) cmd += " -x " + e;
  return cmd + " -np " + std::to_string(ranks) + " ";
}

nlohmann::json summary(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  if (!in) return nullptr;
  return nlohmann::json::parse(in);
}

nlohmann::json comparable(const nlohmann::json& s) {
  return simtune::testing::comparable_summary(s);
}

// Trials per rank from rank 0's closing line "trials evaluated by rank 0: N, rank 1: M ...".
std::vector<int> trials_per_rank(const std::string& output) {
  std::vector<int> counts;
  const std::string marker = "trials evaluated by ";
  const auto begin = output.find(marker);
  if (begin == std::string::npos) return counts;
  const std::string line = output.substr(begin, output.find('\n', begin) - begin);
  for (std::size_t at = line.find("rank "); at != std::string::npos;
       at = line.find("rank ", at + 1)) {
    std::size_t i = at + 5;
    while (i < line.size() && std::isdigit(static_cast<unsigned char>(line[i]))) ++i;
    if (i == at + 5 || line.compare(i, 2, ": ") != 0) continue;  // "MPI rank 1 went ..." in a note
    counts.push_back(std::atoi(line.c_str() + i + 2));
  }
  return counts;
}

class MpiTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // CI runs as root, which mpirun refuses unless told.
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
#if defined(__SANITIZE_ADDRESS__)
    // Open MPI frees little of what MPI_Init allocates; LeakSanitizer would fail every rank.
    ::setenv("ASAN_OPTIONS", "detect_leaks=0", 1);
#endif
  }
  TempDir dir;
};

const char* kStudy = R"(spec_version: 1
name: mpi-study
seed: 11
plant: {plugin: test.oscillator, duration: 3.0, x0: 1.0}
controllers:
  baseline:
    - {plugin: test.pd, joints: all, kp: 2.0, kd: 0.5}
objective: {plugin: test.iae, effort_weight: 0.01}
study:
  - stage: tune_sequential
    from: baseline
    joints: [x]
    candidate:
      plugin: test.pd
      kp: 2.0
      kd: 0.5
      search: {kp: [0.5, 40.0, log], kd: [0.05, 10.0, log]}
    optimizer: {plugin: test.random, evaluations: 12, batch: 4}
  - {stage: compare, controllers: [baseline, tuned]}
)";

TEST_F(MpiTest, StudyOnTwoRanksEqualsOneProcess) {
  const auto spec = dir.write("study.yaml", kStudy);
  const Outcome one = run(simtune() + " run " + spec.string() + " --jobs 1 --no-traces --out " +
                          (dir.path() / "one").string());
  ASSERT_EQ(one.code, 0) << one.output;
  // Rank 0 only dispatches, so every tuning trial and both compare episodes must have crossed to
  // rank 1 and back.
  const Outcome two =
      run(mpirun(2, {"SIMTUNE_MPI_ROOT_TRIALS=0"}) + simtune() + " run " + spec.string() +
          " --jobs 1 --no-traces --out " + (dir.path() / "two").string());
  ASSERT_EQ(two.code, 0) << two.output;
  const auto a = summary(dir.path() / "one");
  const auto b = summary(dir.path() / "two");
  ASSERT_FALSE(a.is_null());
  ASSERT_FALSE(b.is_null());
  EXPECT_EQ(comparable(a), comparable(b));
  EXPECT_EQ(trials_per_rank(two.output), (std::vector<int>{0, 12 + 2})) << two.output;
  ASSERT_TRUE(a["stages"][0]["joints"][0]["best_cost"].is_number());
}

// A multi-case tune and a compare stage on held-out cases: the workers build the stage cases'
// trial factories in Study's order, so every case episode that crosses to rank 1 (rank 0 only
// dispatches) runs the right plant and gives the numbers of one process.
TEST_F(MpiTest, MultiCaseStudyOnTwoRanksEqualsOneProcess) {
  std::string text = kStudy;
  const std::string joints = "    joints: [x]\n";
  text.replace(text.find(joints), joints.size(),
               joints +
                   "    cases: {grid: {mass: [0.5, 2.0], x0: [1.0, -0.5]}}\n"
                   "    aggregate: cvar\n    alpha: 0.5\n");
  const std::string compare = "  - {stage: compare, controllers: [baseline, tuned]}";
  text.replace(text.find(compare), compare.size(),
               "  - {stage: compare, controllers: [baseline, tuned], cases: {held_out: {cases: "
               "[{name: heavier, plant: {mass: 3.0}}]}}}");
  const auto spec = dir.write("cases.yaml", text);
  const Outcome one = run(simtune() + " run " + spec.string() + " --jobs 1 --no-traces --out " +
                          (dir.path() / "one").string());
  ASSERT_EQ(one.code, 0) << one.output;
  const Outcome two =
      run(mpirun(2, {"SIMTUNE_MPI_ROOT_TRIALS=0"}) + simtune() + " run " + spec.string() +
          " --jobs 1 --no-traces --out " + (dir.path() / "two").string());
  ASSERT_EQ(two.code, 0) << two.output;
  const auto a = summary(dir.path() / "one");
  const auto b = summary(dir.path() / "two");
  ASSERT_FALSE(a.is_null());
  EXPECT_EQ(comparable(a), comparable(b));
  // 12 candidates x 4 cases, and the compare stage's 2 sets on the spec's plant and on 1
  // held-out case crossed to rank 1.
  EXPECT_EQ(trials_per_rank(two.output), (std::vector<int>{0, 12 * 4 + 2 + 2})) << two.output;
  ASSERT_TRUE(a["stages"][1]["cases"]["tables"]["held_out"][1]["cost_mean"].is_number());
}

// The study every executor runs (tests/executors_test.cpp: threads and --isolate): gp_ei's asks
// depend on every cost told, and only the tuned loop is scored.
TEST_F(MpiTest, GpEiTuningOnTwoRanksEqualsThreadsAndIsolatedChildren) {
  const fs::path spec = fs::path(SIMTUNE_SOURCE_ROOT) / "tests/specs/two_loops_gp_ei.yaml";
  const std::string args = " run " + spec.string() + " --no-traces --out ";
  const Outcome threads = run(simtune() + args + (dir.path() / "threads").string() + " --jobs 2");
  ASSERT_EQ(threads.code, 0) << threads.output;
  const Outcome isolated =
      run(simtune() + args + (dir.path() / "isolated").string() + " --jobs 2 --isolate");
  ASSERT_EQ(isolated.code, 0) << isolated.output;
  const Outcome ranks = run(mpirun(2, {"SIMTUNE_MPI_ROOT_TRIALS=0"}) + simtune() + args +
                            (dir.path() / "ranks").string() + " --jobs 1");
  ASSERT_EQ(ranks.code, 0) << ranks.output;
  const auto a = comparable(summary(dir.path() / "threads"));
  ASSERT_TRUE(a["stages"][0]["joints"][0]["best_cost"].is_number());
  EXPECT_EQ(a, comparable(summary(dir.path() / "isolated")));
  EXPECT_EQ(a, comparable(summary(dir.path() / "ranks")));
  // 10 tuning trials and the compare stage's 2 episodes.
  EXPECT_EQ(trials_per_rank(ranks.output), (std::vector<int>{0, 10 + 2})) << ranks.output;
}

const char* kSuite = R"(suite_version: 1
name: mpi-suite
seed: 5
seeds: 2
plant: {plugin: test.oscillator, duration: 2.0}
objective: {plugin: test.iae, effort_weight: 0.01}
grid:
  x0: [0.5, 1.5]
)";

// Issue 24: a calibrate stage's experiments (one per joint) and the compare stage's episode with
// its trace cross to the ranks like tuning trials; the summary and the trace file equal one
// process's.
TEST_F(MpiTest, CalibrationAndCompareTraceOnTwoRanksEqualOneProcess) {
  const fs::path spec = fs::path(SIMTUNE_SOURCE_ROOT) / "tests/specs/two_lags_zn.yaml";
  const std::string args = " run " + spec.string() + " --out ";
  const Outcome one = run(simtune() + args + (dir.path() / "one").string() + " --jobs 1");
  ASSERT_EQ(one.code, 0) << one.output;
  const Outcome two = run(mpirun(2, {"SIMTUNE_MPI_ROOT_TRIALS=0"}) + simtune() + args +
                          (dir.path() / "two").string() + " --jobs 1");
  ASSERT_EQ(two.code, 0) << two.output;
  const auto a = comparable(summary(dir.path() / "one"));
  ASSERT_TRUE(a["stages"][0]["results"]["zn"][0]["report"]["joints"][1]["Ku"].is_number());
  EXPECT_EQ(a, comparable(summary(dir.path() / "two")));
  // The two joints' experiments and the compare episode, all on rank 1.
  EXPECT_EQ(trials_per_rank(two.output), (std::vector<int>{0, 2 + 1})) << two.output;
  auto text = [](const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const std::string trace = text(dir.path() / "one" / "traces" / "compare_zn.csv");
  ASSERT_GT(trace.size(), 1000u);
  EXPECT_EQ(trace, text(dir.path() / "two" / "traces" / "compare_zn.csv"));
}

std::string sets_spec(const std::string& fault) {
  return R"(spec_version: 1
name: mpi-sets
seed: 3
plant: {plugin: test.oscillator, duration: 2.0}
controllers:
  good:
    - {plugin: test.pd, joints: all, kp: 3.0, kd: 0.8}
  fragile:
    - {plugin: test_mpi.fragile, joints: all, kp: 2.0, kd: 0.5, fault: )" +
         fault + R"(}
objective: {plugin: test.iae}
study:
  - {stage: compare, controllers: [good, fragile]}
)";
}

TEST_F(MpiTest, BenchOnTwoRanksEqualsOneProcess) {
  const auto suite = dir.write("suite.yaml", kSuite);
  const auto sets = dir.write("sets.yaml", sets_spec("none"));
  const std::string args = " bench " + suite.string() + " --controllers " + sets.string();
  const Outcome one = run(simtune() + args + " --jobs 1 --out " + (dir.path() / "one").string());
  ASSERT_EQ(one.code, 0) << one.output;
  const Outcome two =
      run(mpirun(2, {}) + simtune() + args + " --out " + (dir.path() / "two").string());
  ASSERT_EQ(two.code, 0) << two.output;
  const auto a = summary(dir.path() / "one");
  const auto b = summary(dir.path() / "two");
  ASSERT_FALSE(a.is_null());
  ASSERT_FALSE(b.is_null());
  EXPECT_EQ(comparable(a), comparable(b));
  ASSERT_EQ(a["results"].size(), 8u);  // 2 cases x 2 seeds x 2 sets
  const auto counts = trials_per_rank(two.output);
  ASSERT_EQ(counts.size(), 2u) << two.output;
  // The bench's 8 trials and the traced episodes of its first case (2 sets, `--traces`' default)
  // all went through the MPI executor.
  EXPECT_EQ(counts[0] + counts[1], 8 + 2) << two.output;
}

// The first trial of the fragile set goes to the only worker, which dies (SIGKILL) or hangs in
// it. That trial fails with a reason; the rest run on rank 0 and equal the single-process run.
void expect_one_lost_trial(const TempDir& dir, const std::string& fault,
                           const std::vector<std::string>& env, bool recovery,
                           const std::string& reason, const std::string& phrase) {
  const auto suite = dir.write("suite.yaml", kSuite);
  const auto sets = dir.write("sets.yaml", sets_spec(fault));
  const std::string args = " bench " + suite.string() + " --controllers " + sets.string();
  const Outcome one = run(simtune() + args + " --jobs 1 --out " + (dir.path() / "one").string());
  ASSERT_EQ(one.code, 0) << one.output;  // outside MPI the fragile set is a plain PD
  std::vector<std::string> all_env = env;
  all_env.push_back("SIMTUNE_MPI_ROOT_TRIALS=0");
  const Outcome two = run(mpirun(2, all_env, recovery) + simtune() + args + " --out " +
                          (dir.path() / "two").string());
  const auto a = summary(dir.path() / "one");
  const auto b = summary(dir.path() / "two");
  ASSERT_FALSE(b.is_null()) << two.output;
  ASSERT_EQ(a["results"].size(), b["results"].size());
  int failed = 0;
  for (std::size_t i = 0; i < a["results"].size(); ++i) {
    const auto& ra = a["results"][i];
    const auto& rb = b["results"][i];
    if (!rb["ok"].get<bool>()) {
      ++failed;
      EXPECT_EQ(rb["controller_set"], "fragile");
      EXPECT_EQ(rb["case"], a["results"][1]["case"]);
      EXPECT_EQ(rb["seed_index"], 0);
      EXPECT_EQ(rb["reason"], reason);
      EXPECT_NE(rb["message"].get<std::string>().find("MPI rank 1 " + phrase), std::string::npos)
          << rb["message"];
      continue;
    }
    EXPECT_EQ(ra, rb);
  }
  EXPECT_EQ(failed, 1) << two.output;
  EXPECT_NE(two.output.find("lost"), std::string::npos) << two.output;
  // Rank 0 ends the job with MPI_Abort(1) (the lost rank would block MPI_Finalize); mpirun
  // passes that code on unless --enable-recovery, where it always returns 0.
  if (!recovery) {
    EXPECT_EQ(two.code, 1) << two.output;
  }
}

TEST_F(MpiTest, WorkerThatDiesFailsItsTrialAndTheRunFinishes) {
  // Without --enable-recovery Open MPI ends the whole job when a rank dies (the journal keeps
  // the finished trials for --resume); with it, rank 0 notices the missing heartbeats.
  expect_one_lost_trial(dir, "die", {"SIMTUNE_MPI_HEARTBEAT_TIMEOUT=2"}, true, "plant_error",
                        "went silent");
}

TEST_F(MpiTest, WorkerThatHangsTimesOutAndTheRunFinishes) {
  expect_one_lost_trial(dir, "hang", {"SIMTUNE_MPI_TRIAL_BUDGET=2"}, false, "timeout",
                        "returned no result");
}

TEST_F(MpiTest, BadSettingIsReportedWithTheVariable) {
  const auto spec = dir.write("study.yaml", kStudy);
  const Outcome o = run(mpirun(2, {"SIMTUNE_MPI_TRIAL_BUDGET=soon"}) + simtune() + " run " +
                        spec.string() + " --no-traces --out " + (dir.path() / "x").string());
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_NE(o.output.find("SIMTUNE_MPI_TRIAL_BUDGET"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("soon"), std::string::npos) << o.output;
}

}  // namespace
