// No data lost: a study killed with SIGKILL at random points twenty times in a row, resumed after
// each kill, ends with every completed trial in the journal exactly once, every trial equal to the
// uninterrupted run's, and the same summary. A corrupted or foreign journal is refused with a
// clear message and never modified.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <thread>
#include <tuple>

#include "journal_check.hpp"
#include "test_support.hpp"

namespace simtune {
namespace {

namespace fs = std::filesystem;

constexpr int kKills = 20;
constexpr int kEvaluations = 100;  // kills advance it by ~2 trials each: room to spare

// Every trial sleeps 1 ms per control tick (fault.plant's slow_step with a 0.02 s episode at
// 1 kHz): about 20 ms of wall time whatever the machine or sanitizer, so kills land inside the
// study rather than after it, while the numbers stay deterministic.
std::string study_text() {
  return "spec_version: 1\n"
         "name: twenty-kills\n"
         "seed: 17\n"
         "plant: {plugin: fault.plant, duration: 0.02, control_rate: 1000, fault: slow_step, "
         "sleep: 0.001}\n"
         "controllers:\n"
         "  baseline: [{plugin: fault.controller, joints: all, kp: 1.0}]\n"
         "objective: {plugin: fault.objective}\n"
         "study:\n"
         "  - stage: tune\n"
         "    from: baseline\n"
         "    joints: [x]\n"
         "    candidate: {plugin: fault.controller, search: {kp: [0.1, 50.0, log]}}\n"
         "    optimizer: {plugin: fault.optimizer, evaluations: " +
         std::to_string(kEvaluations) +
         "}\n"
         "  - {stage: compare, controllers: [baseline, tuned]}\n";
}

std::vector<std::string> run_args(const fs::path& spec, const fs::path& out, bool resume) {
  std::vector<std::string> a = {SIMTUNE_BINARY,
                                "--plugin-path",
                                testing::plugin_dir("faulty").string(),
                                "run",
                                spec.string(),
                                "--jobs",
                                "1",
                                "--no-traces",
                                "--out",
                                out.string()};
  if (resume) a.push_back("--resume");
  return a;
}

pid_t spawn(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::dup2(devnull, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

int wait_exit_code(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::size_t rows_in(const fs::path& journal) {
  return static_cast<std::size_t>(std::max<std::int64_t>(0, testing::count_trials(journal)));
}

// What must not depend on the kills: the tuning results, the compare costs, the sets, the count.
nlohmann::json comparable_summary(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  const auto s = nlohmann::json::parse(in);
  nlohmann::json out;
  out["compare"] = s["compare"];
  for (auto& [set, entry] : out["compare"].items()) entry["metrics"].erase("episode.wall_seconds");
  for (const auto& st : s["stages"])
    if (st.contains("joints"))
      for (const auto& j : st["joints"])
        out["tuned"].push_back({j["best_cost"], j["best_parameters"], j["history"]});
  out["sets"] = s["sets"];
  out["trials"] = s["trials"];
  out["failed"] = s["failed"];
  return out;
}

using TrialKey = std::tuple<std::int64_t, std::string, std::int64_t, std::string, std::string>;
std::map<TrialKey, testing::JournalRow> by_key(const testing::JournalCheck& j) {
  std::map<TrialKey, testing::JournalRow> out;
  for (const auto& r : j.rows)
    out[{r.stage_index, r.joint, r.trial, r.case_name, r.controller_set}] = r;
  return out;
}

TEST(NoDataLost, TwentyKillsInARowThenResumeEqualsTheUninterruptedRun) {
  testing::TempDir tmp;
  const auto spec = tmp.write("study.yaml", study_text());
  ASSERT_EQ(wait_exit_code(spawn(run_args(spec, tmp.path() / "ref", false))), 0);
  const auto reference = testing::check_journal(tmp.path() / "ref" / "journal.sqlite");
  ASSERT_EQ(reference.rows.size(), static_cast<std::size_t>(kEvaluations + 2));

  const fs::path dir = tmp.path() / "killed";
  const fs::path journal = dir / "journal.sqlite";
  std::mt19937_64 rng(20261213);
  std::uniform_int_distribution<int> mode(0, 2), more_trials(0, 2), extra_ms(0, 25),
      early_ms(0, 100);
  int kills = 0;
  std::vector<std::string> log;  // where each kill landed, for the failure message
  while (kills < kKills) {
    // A user resumes a run whose journal exists and starts afresh otherwise.
    const bool resume = fs::exists(journal);
    const std::size_t before = resume ? rows_in(journal) : 0;
    const auto started = std::chrono::steady_clock::now();
    const pid_t pid = spawn(run_args(spec, dir, resume));
    // Three kinds of random point: early (start-up, journal creation, first trials), after a
    // given number of new trials, and that plus a few ms (inside a trial or a transaction).
    const int m = mode(rng);
    const auto deadline = started + std::chrono::milliseconds(early_ms(rng));
    const std::size_t target = before + static_cast<std::size_t>(more_trials(rng));
    const int extra = extra_ms(rng);
    bool exited = false;
    int status = 0;
    for (int i = 0; i < 20000; ++i) {  // at most ~40 s
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        break;
      }
      if (m == 0 && std::chrono::steady_clock::now() >= deadline) break;
      if (m > 0 && fs::exists(journal) && rows_in(journal) >= target) {
        if (m == 2) std::this_thread::sleep_for(std::chrono::milliseconds(extra));
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ASSERT_FALSE(exited) << "the study ended before kill " << kills + 1 << " (exit status "
                         << status << "); make it longer";
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    ++kills;
    log.push_back("kill " + std::to_string(kills) + ": mode " + std::to_string(m) + ", " +
                  std::to_string(fs::exists(journal) ? rows_in(journal) : 0) + " trials");
    // Every kill leaves a journal that is intact and holds no trial twice.
    if (fs::exists(journal)) {
      const auto check = testing::check_journal(journal);
      ASSERT_EQ(check.integrity, "ok") << log.back();
      ASSERT_TRUE(check.problems.empty()) << log.back() << ": " << check.problems.front();
    }
  }
  const bool resume = fs::exists(journal);
  ASSERT_EQ(wait_exit_code(spawn(run_args(spec, dir, resume))), 0);

  std::string where;
  for (const auto& l : log) where += l + "\n";
  const auto final_journal = testing::check_journal(journal);
  EXPECT_EQ(final_journal.integrity, "ok");
  EXPECT_TRUE(final_journal.problems.empty()) << where;
  ASSERT_EQ(final_journal.rows.size(), reference.rows.size()) << where;
  const auto got = by_key(final_journal);
  for (const auto& [key, ref] : by_key(reference)) {
    const auto it = got.find(key);
    ASSERT_NE(it, got.end()) << "trial missing: " << std::get<3>(key) << " " << std::get<2>(key);
    EXPECT_EQ(it->second.parameters, ref.parameters);
    EXPECT_EQ(it->second.ok, ref.ok);
    EXPECT_EQ(it->second.cost, ref.cost);  // deterministic: bit-identical
  }
  EXPECT_EQ(comparable_summary(dir), comparable_summary(tmp.path() / "ref")) << where;
}

using testing::bytes_of;

TEST(NoDataLost, ForeignOrCorruptedJournalIsRefusedAndNeverModified) {
  testing::TempDir tmp;
  const auto spec = tmp.write("study.yaml", study_text());
  struct Case {
    const char* name;
    std::string bytes;
    const char* message;
  };
  // A valid SQLite file of someone else: a one-table database, written by the sqlite3 API.
  const fs::path other_db = tmp.path() / "other.sqlite";
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(other_db.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE notes(text TEXT); INSERT INTO notes VALUES('mine');",
                           nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(db);
  }
  const std::vector<Case> cases = {
      {"garbage", std::string(4096, '\x5a'), "not a simtune journal"},
      {"empty", std::string(), "not a simtune journal"},
      {"foreign_sqlite", bytes_of(other_db), "not a simtune journal"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path dir = tmp.path() / c.name;
    fs::create_directories(dir);
    const fs::path journal = dir / "journal.sqlite";
    std::ofstream(journal, std::ios::binary) << c.bytes;
    for (bool resume : {true, false}) {
      std::string out;
      std::string cmd;
      for (const auto& a : run_args(spec, dir, resume)) cmd += a + " ";
      EXPECT_EQ(testing::run_command(cmd, &out), 1) << out;
      EXPECT_NE(out.find(journal.string()), std::string::npos) << out;
      EXPECT_NE(out.find(resume ? c.message : "never overwritten"), std::string::npos) << out;
      EXPECT_EQ(bytes_of(journal), c.bytes) << "the journal was modified";
    }
  }
  // A journal of another spec: same format, other hash.
  ASSERT_EQ(wait_exit_code(spawn(run_args(spec, tmp.path() / "first", false))), 0);
  const auto other_spec = tmp.write("other.yaml", study_text() + "# another spec\n");
  const fs::path journal = tmp.path() / "first" / "journal.sqlite";
  const std::string before = bytes_of(journal);
  std::string out, cmd;
  for (const auto& a : run_args(other_spec, tmp.path() / "first", true)) cmd += a + " ";
  EXPECT_EQ(testing::run_command(cmd, &out), 1) << out;
  EXPECT_NE(out.find("another spec"), std::string::npos) << out;
  EXPECT_EQ(bytes_of(journal), before);
}

}  // namespace
}  // namespace simtune
