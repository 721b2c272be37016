// Studies end to end on the test oscillator: summary contents, journal, determinism whatever the
// thread count or batch size, and resume after a lost tail of the journal.
#include "study/study.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>

#include "bench/bench.hpp"
#include "comparable_summary.hpp"
#include "expect_throws.hpp"
#include "spec/spec.hpp"
#include "store/journal.hpp"
#include "study_runner.hpp"
#include "test_support.hpp"

namespace simtune {
namespace {

// `optimizer` is the rest of the optimizer's flow map after evaluations and batch.
std::string study_spec(int evaluations, int batch,
                       const std::string& optimizer = "plugin: test.random") {
  return R"(spec_version: 1
name: oscillator-study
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
    optimizer: {)" +
         optimizer + ", evaluations: " + std::to_string(evaluations) +
         ", batch: " + std::to_string(batch) + R"(}
  - {stage: compare, controllers: [baseline, tuned]}
)";
}

nlohmann::json comparable(const nlohmann::json& s) { return testing::comparable_summary(s); }

nlohmann::json run_study(const std::string& text, const std::filesystem::path& dir,
                         std::size_t jobs, bool resume = false) {
  return testing::run_study_text(text, dir, jobs, resume);
}

TEST(Study, TuneAndCompareWritesSummaryJournalAndTraces) {
  testing::TempDir out;
  const auto s = run_study(study_spec(8, 1), out.path() / "run", 1);
  EXPECT_EQ(s["kind"], "run");
  EXPECT_EQ(s["trials"], 8 + 2);
  ASSERT_TRUE(s["compare"].contains("baseline"));
  ASSERT_TRUE(s["compare"].contains("tuned"));
  const double base = s["compare"]["baseline"]["cost"];
  const double tuned = s["compare"]["tuned"]["cost"];
  // The first candidate is the baseline's own gains (kp 2, kd 0.5), so the best can only be
  // better or equal; the compare stage re-measures it on the same episode seed.
  const double best = s["stages"][0]["joints"][0]["best_cost"];
  EXPECT_LE(tuned, base + 1e-12);
  EXPECT_DOUBLE_EQ(tuned, best);
  EXPECT_DOUBLE_EQ(s["stages"][0]["joints"][0]["history"][0].get<double>(), base);
  EXPECT_TRUE(std::filesystem::exists(out.path() / "run" / "traces" / "compare_tuned.csv"));
  // Read as a reader would (a resume also compares the input fingerprints, which this test does
  // not rebuild).
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2((out.path() / "run" / "journal.sqlite").c_str(), &db,
                            SQLITE_OPEN_READONLY, nullptr),
            SQLITE_OK);
  sqlite3_stmt* count = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT COUNT(*) FROM trials", -1, &count, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(count), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int64(count, 0), 10);
  sqlite3_finalize(count);
  sqlite3_close(db);
  // The tuned set records the candidate's winning parameters.
  const auto& members = s["sets"]["tuned"];
  ASSERT_EQ(members.size(), 1u);
  EXPECT_EQ(members[0]["plugin"], "test.pd");
}

TEST(Study, CandidateIsSeededFromTheReplacedControllersLinearGainsByItsSchemaAlone) {
  // test.scaled_pd declares base_kp/base_kd `seeded_by` kp/kd; with scale 1 it is the baseline PD
  // itself, so its first trial must cost exactly what the baseline costs.
  const std::string text = R"(spec_version: 1
name: seeded-study
seed: 5
plant: {plugin: test.oscillator, duration: 2.0, x0: 1.0}
controllers:
  baseline:
    - {plugin: test.pd, joints: all, kp: 7.0, kd: 0.5}
objective: {plugin: test.iae}
study:
  - stage: tune_sequential
    from: baseline
    joints: [x]
    candidate:
      plugin: test.scaled_pd
      search: {scale: [0.5, 2.0]}
    optimizer: {plugin: test.random, evaluations: 3}
  - {stage: compare, controllers: [baseline, tuned]}
)";
  testing::TempDir out;
  const auto s = run_study(text, out.path() / "run", 1);
  const auto& joint = s["stages"][0]["joints"][0];
  EXPECT_DOUBLE_EQ(joint["seeded_from"]["kp"].get<double>(), 7.0);
  EXPECT_DOUBLE_EQ(joint["seeded_from"]["kd"].get<double>(), 0.5);
  EXPECT_EQ(joint["seeded_from"]["from"], "test.pd");
  EXPECT_DOUBLE_EQ(joint["history"][0].get<double>(),
                   s["compare"]["baseline"]["cost"].get<double>());
  const auto& candidate = s["sets"]["tuned"].back();
  ASSERT_EQ(candidate["plugin"], "test.scaled_pd") << s["sets"]["tuned"].dump();
  EXPECT_DOUBLE_EQ(candidate["parameters"]["base_kp"].get<double>(), 7.0) << candidate.dump();
  EXPECT_DOUBLE_EQ(candidate["parameters"]["base_kd"].get<double>(), 0.5);
}

// gp_ei's asks after its initial design depend on every cost told before, in the order told: a
// result that came back to the wrong trial, or was told out of order, changes every later point.
TEST(Study, SameResultsWhateverTheThreadCount) {
  testing::TempDir out;
  const std::string spec = study_spec(10, 3, "plugin: gp_ei, initial_design: 4");
  const auto one = comparable(run_study(spec, out.path() / "one", 1));
  const auto two = comparable(run_study(spec, out.path() / "two", 2));
  const auto four = comparable(run_study(spec, out.path() / "four", 4));
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, four);
  // Equal because every trial ran and was scored, not because all of them failed alike.
  const auto& history = one["stages"][0]["joints"][0]["history"];
  ASSERT_EQ(history.size(), 10u);
  for (const auto& cost : history) EXPECT_TRUE(cost.is_number()) << history;
}

// Batching changes when the optimiser hears of a result, not which trials a search whose asks
// ignore the tells proposes: test.random gives the same trials in batches of one and of four.
TEST(Study, BatchSizeDoesNotChangeASearchThatIgnoresTells) {
  testing::TempDir out;
  auto a = comparable(run_study(study_spec(8, 1), out.path() / "a", 1));
  auto b = comparable(run_study(study_spec(8, 4), out.path() / "b", 2));
  EXPECT_EQ(a["compare"], b["compare"]);
  EXPECT_EQ(a["stages"][0]["joints"], b["stages"][0]["joints"]);
}

TEST(Study, ResumeAfterLosingTheJournalTailGivesTheSameSummary) {
  testing::TempDir out;
  const auto full = run_study(study_spec(10, 1), out.path() / "full", 1);
  const auto dir = out.path() / "cut";
  (void)run_study(study_spec(10, 1), dir, 1);
  // Simulate a kill after trial 4: drop later trials and the summary.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "journal.sqlite").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "DELETE FROM trials WHERE trial >= 4 OR stage = 'compare'", nullptr,
                         nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  std::filesystem::remove(dir / "summary.json");
  const auto resumed = run_study(study_spec(10, 1), dir, 1, /*resume=*/true);
  EXPECT_EQ(comparable(full), comparable(resumed));
  EXPECT_EQ(resumed["trials"], 12);
}

TEST(Study, ExistingRunDirectoryIsNeverOverwritten) {
  testing::TempDir out;
  (void)run_study(study_spec(3, 1), out.path() / "run", 1);
  EXPECT_THROW((void)run_study(study_spec(3, 1), out.path() / "run", 1), RuntimeFailure);
}

TEST(Study, ResumeWithAnotherSpecIsRefused) {
  testing::TempDir out;
  (void)run_study(study_spec(3, 1), out.path() / "run", 1);
  SIMTUNE_EXPECT_THROWS_MESSAGE((void)run_study(study_spec(4, 1), out.path() / "run", 1, true),
                                RuntimeFailure, "another spec");
}

// Issue 16, item 15: a wrongly typed gain in a run folder's summary gave no file or key path.
TEST(Bench, ControllersFromARunFolderWithABadGainNameFileAndKey) {
  testing::TempDir tmp;
  std::filesystem::create_directory(tmp.path() / "run");
  const auto summary = tmp.write("run/summary.json", R"({"sets": {"tuned": [
      {"plugin": "test.pd", "joints": ["x"], "parameters": {"kp": "abc"}}]}})");
  auto registry = testing::test_registry();
  PlantInfo info;
  info.channels.push_back({"x", 10.0, -1.0, 1.0, 1e300});
  const auto e = testing::thrown<InputError>(
      [&] { (void)load_bench_controllers({(tmp.path() / "run").string()}, *registry, info); },
      "\"abc\"");
  ASSERT_TRUE(e);
  ASSERT_EQ(e->diagnostics().size(), 1u);
  const auto& d = e->diagnostics()[0];
  EXPECT_EQ(d.mark.file, summary.string());
  EXPECT_EQ(d.key_path, "sets.tuned[0].parameters.kp");
  EXPECT_NE(d.message.find("\"abc\""), std::string::npos) << d.message;
}

TEST(Journal, ForeignFileIsRefusedAndLeftUntouched) {
  testing::TempDir out;
  const auto file = out.write("journal.sqlite", "this is not a database, it is a text file\n");
  const auto before = std::filesystem::file_size(file);
  SIMTUNE_EXPECT_THROWS_MESSAGE((void)Journal::resume(file, "x", 1, "run"), RuntimeFailure,
                                "not a simtune journal");
  EXPECT_EQ(std::filesystem::file_size(file), before);
  std::ifstream in(file);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "this is not a database, it is a text file");
}

// The journal knows its files: the database and SQLite's companions (open in WAL mode, the
// database has -wal and -shm next to it). Other files in the folder stay.
TEST(Journal, RemoveFilesDeletesTheDatabaseAndItsCompanionsOnly) {
  testing::TempDir out;
  const auto file = out.path() / "journal.sqlite";
  const auto neighbour = out.write("journal.sqlite.notes", "kept\n");
  Journal j = Journal::create(file, "h", 1, "run");
  ASSERT_TRUE(j.records_nothing());
  ASSERT_TRUE(std::filesystem::exists(file));
  ASSERT_TRUE(std::filesystem::exists(file.string() + "-wal"));
  out.write("journal.sqlite-journal", "a rollback journal left by another SQLite\n");
  j.remove_files();
  for (const char* suffix : {"", "-wal", "-shm", "-journal"})
    EXPECT_FALSE(std::filesystem::exists(file.string() + suffix)) << suffix;
  EXPECT_TRUE(std::filesystem::exists(neighbour));
}

// Issue 23, item 12: past a file-size limit (ulimit -f) SQLite says "disk I/O error"; the
// message now gives the system's reason. In a child, whose limit ends with it.
TEST(Journal, AFileSizeLimitIsCalledFileTooLarge) {
  testing::TempDir out;
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(pipe_fds[0]);
    std::string message = "no error";
    try {
      std::signal(SIGXFSZ, SIG_IGN);
      const rlimit limit{64 * 1024, 64 * 1024};
      ::setrlimit(RLIMIT_FSIZE, &limit);
      Journal j = Journal::create(out.path() / "j.sqlite", "h", 1, "run");
      TrialRecord r;
      r.stage = "tune";
      r.reason = FailureReason::kNone;
      r.message = std::string(8000, 'x');
      for (r.trial = 0; r.trial < 1000; ++r.trial) j.record(r);
    } catch (const std::exception& e) {
      message = e.what();
    }
    (void)!::write(pipe_fds[1], message.data(), message.size());
    ::_exit(0);
  }
  ::close(pipe_fds[1]);
  std::string message;
  char buffer[512];
  for (ssize_t n; (n = ::read(pipe_fds[0], buffer, sizeof buffer)) > 0;)
    message.append(buffer, static_cast<std::size_t>(n));
  ::close(pipe_fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_NE(message.find("File too large"), std::string::npos) << message;
}

TEST(Journal, RecordsOnceAndNeverOverwrites) {
  testing::TempDir out;
  Journal j = Journal::create(out.path() / "j.sqlite", "h", 1, "run");
  TrialRecord r;
  r.stage = "tune";
  r.trial = 0;
  r.ok = true;
  r.cost = 1.5;
  r.reason = FailureReason::kNone;
  j.record(r);
  r.cost = 99;
  j.record(r);  // same key: ignored
  EXPECT_EQ(j.count(), 1);
  EXPECT_DOUBLE_EQ(j.find(0, "", 0, "", "")->cost, 1.5);
}

}  // namespace
}  // namespace simtune
