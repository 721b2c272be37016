// The simtune binary: exit codes, JSON listings, located errors, and a study killed with SIGKILL
// at several points and resumed each time, ending with the same summary as an uninterrupted run.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "comparable_summary.hpp"
#include "test_support.hpp"

namespace simtune {
namespace {

std::string simtune_cmd() {
  return std::string(SIMTUNE_BINARY) + " --plugin-path " + testing::plugin_dir("good").string();
}

TEST(Cli, PluginsJsonListsTheTestPlugins) {
  std::string out;
  ASSERT_EQ(testing::run_command(simtune_cmd() + " plugins --json 2>/dev/null", &out), 0) << out;
  const auto list = nlohmann::json::parse(out.substr(out.find('[')));
  bool found = false;
  for (const auto& p : list) {
    for (const char* key : {"name", "kind", "version", "summary", "library"})
      EXPECT_TRUE(p.contains(key)) << key;
    if (p["name"] == "test.oscillator") {
      found = true;
      EXPECT_EQ(p["kind"], "plant");
    }
  }
  EXPECT_TRUE(found);
}

// Issue 16: the report script read a run folder named "-q" as its --quiet option.
TEST(Cli, ReportOnAFolderNamedLikeAnOptionWritesItsReport) {
  testing::TempDir tmp;
  std::filesystem::create_directory(tmp.path() / "-q");
  tmp.write("-q/summary.json", R"({"kind": "run", "name": "dash", "stages": []})");
  std::string out;
  EXPECT_EQ(testing::run_command(
                "cd " + tmp.path().string() + " && " + simtune_cmd() + " report -- -q 2>&1", &out),
            0)
      << out;
  EXPECT_TRUE(std::filesystem::is_regular_file(tmp.path() / "-q" / "report.md")) << out;
}

// Issue 16, item 9: text from a spec reached the terminal raw (escape sequences, newlines).
TEST(Cli, EscapesAndNewlinesFromASpecAreEscapedInTheTerminal) {
  testing::TempDir tmp;
  const auto spec = tmp.write("escapes.yaml", R"(spec_version: 1
plant: {plugin: test.oscillator}
controllers:
  c: [{plugin: "evil\e[2J\nerror: forged", joints: all}]
study:
  - {stage: compare, controllers: [c]}
objective: {plugin: test.iae}
)");
  std::string out;
  EXPECT_EQ(testing::run_command(simtune_cmd() + " check " + spec.string(), &out), 2) << out;
  EXPECT_EQ(out.find('\x1b'), std::string::npos) << out;
  EXPECT_NE(out.find("evil\\x1b[2J\\x0aerror: forged"), std::string::npos) << out;
  EXPECT_EQ(out.find("\nerror: forged"), std::string::npos) << out;
}

TEST(Cli, CheckBadSpecExitsTwoNamingLineAndKey) {
  testing::TempDir tmp;
  const auto spec = tmp.write("bad.yaml", R"(spec_version: 1
plant: {plugin: test.oscillator, stiffness: soft}
controllers:
  c: [{plugin: test.pd, joints: all}]
study:
  - {stage: compare, controllers: [c]}
objective: {plugin: test.iae}
)");
  std::string out;
  EXPECT_EQ(testing::run_command(simtune_cmd() + " check " + spec.string(), &out), 2);
  EXPECT_NE(out.find(spec.string() + ":2:"), std::string::npos) << out;
  EXPECT_NE(out.find("plant.stiffness"), std::string::npos) << out;
  EXPECT_NE(out.find("'soft'"), std::string::npos) << out;
}

// Every spec and suite the project ships validates against the first-party plugins (found by the
// binary's own discovery, no flag): a renamed parameter or a moved model file breaks this test.
TEST(Cli, EveryShippedSpecAndSuiteChecksOk) {
  const std::filesystem::path root(SIMTUNE_SOURCE_ROOT);
  std::vector<std::filesystem::path> files;
  for (const char* dir : {"bench/specs", "models/suites"})
    for (const auto& entry : std::filesystem::directory_iterator(root / dir))
      if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  ASSERT_GE(files.size(), 5u);
  for (const auto& file : files) {
    std::string out;
    EXPECT_EQ(testing::run_command(std::string(SIMTUNE_BINARY) + " check " + file.string(), &out),
              0)
        << out;
    EXPECT_NE(out.find(": ok ("), std::string::npos) << out;
    if (file.parent_path().filename() == "suites") {
      EXPECT_NE(out.find("suite, "), std::string::npos) << out;
    }
  }
}

TEST(Cli, CheckSuiteWithABadCaseExitsTwoNamingTheCase) {
  testing::TempDir tmp;
  const std::string lti = "{plugin: lti.process, duration: 5.0, control_period: 0.01}";
  const auto suite =
      tmp.write("suite.yaml", "suite_version: 1\nname: s\nseed: 1\nplant: " + lti +
                                  "\nobjective: {plugin: iae_cost}\ncases:\n"
                                  "  - {name: fine}\n"
                                  "  - {name: broken, plant: {preset: {order: 0}}}\n");
  std::string out;
  EXPECT_EQ(testing::run_command(std::string(SIMTUNE_BINARY) + " check " + suite.string(), &out),
            2);
  EXPECT_NE(out.find("preset.order"), std::string::npos) << out;
  EXPECT_NE(out.find("broken"), std::string::npos) << out;
}

// `simtune bench` on a case with a `controller:` block: the belief reaches the sets' controllers
// (a soft PD believing the stiff gain scores the stiff PD's nominal cost), is listed in the
// summary's cases, and a parameter no set's controller has is refused before anything is written.
TEST(Cli, BenchCasesSetTheControllersBeliefsAndRefuseOnesNoControllerHas) {
  testing::TempDir tmp;
  const std::string head = R"(suite_version: 1
name: beliefs
seed: 5
plant: {plugin: test.oscillator, duration: 2.0}
objective: {plugin: test.iae, effort_weight: 0.01}
cases:
  - {name: nominal}
)";
  const auto suite = tmp.write("suite.yaml", head + "  - {name: stiff, controller: {kp: 3.0}}\n");
  const auto bad = tmp.write("bad.yaml", head + "  - {name: typo, controller: {kq: 3.0}}\n");
  const auto sets = tmp.write("sets.yaml", R"(spec_version: 1
plant: {plugin: test.oscillator, duration: 2.0}
controllers:
  stiff: [{plugin: test.pd, joints: all, kp: 3.0, kd: 0.8}]
  soft: [{plugin: test.pd, joints: all, kp: 1.0, kd: 0.8}]
objective: {plugin: test.iae}
study:
  - {stage: compare, controllers: [stiff, soft]}
)");
  const auto bench = [&](const std::filesystem::path& file) {
    return simtune_cmd() + " bench " + file.string() + " --controllers " + sets.string() +
           " --traces none --out ";
  };
  std::string out;
  EXPECT_EQ(testing::run_command(bench(bad) + (tmp.path() / "bad").string(), &out), 2);
  EXPECT_NE(out.find("bad.yaml:8:"), std::string::npos) << out;
  EXPECT_NE(out.find("cases[1].controller.kq: no controller of this run has a parameter 'kq'"),
            std::string::npos)
      << out;
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "bad"));

  const auto dir = tmp.path() / "good";
  ASSERT_EQ(testing::run_command(bench(suite) + dir.string(), &out), 0) << out;
  std::ifstream summary_file(dir / "summary.json");
  const auto summary = nlohmann::json::parse(summary_file);
  EXPECT_EQ(summary["cases"][1]["overrides"]["controller.kp"], "3.0");
  std::map<std::string, double> cost;
  for (const auto& r : summary["results"])
    cost[r["controller_set"].get<std::string>() + "@" + r["case"].get<std::string>()] =
        r["cost"].get<double>();
  EXPECT_NE(cost.at("soft@nominal"), cost.at("stiff@nominal"));
  EXPECT_EQ(cost.at("soft@stiff"), cost.at("stiff@nominal"));
  EXPECT_EQ(cost.at("stiff@stiff"), cost.at("stiff@nominal"));
}

// `simtune bench --traces`: the named case's episodes are re-run with the bench's seed, so the
// traced result equals the bench's own; a value that names no case is bad input.
TEST(Cli, BenchTracesRecordTheNamedCaseWithTheBenchResult) {
  testing::TempDir tmp;
  const auto suite = tmp.write("suite.yaml", R"(suite_version: 1
name: traced
seed: 5
plant: {plugin: test.oscillator, duration: 2.0}
objective: {plugin: test.iae, effort_weight: 0.01}
grid:
  x0: [0.5, 1.5]
)");
  const auto sets = tmp.write("sets.yaml", R"(spec_version: 1
plant: {plugin: test.oscillator, duration: 2.0}
controllers:
  stiff: [{plugin: test.pd, joints: all, kp: 3.0, kd: 0.8}]
  soft: [{plugin: test.pd, joints: all, kp: 1.0, kd: 0.3}]
objective: {plugin: test.iae}
study:
  - {stage: compare, controllers: [stiff, soft]}
)");
  const std::string bench =
      simtune_cmd() + " bench " + suite.string() + " --controllers " + sets.string();
  std::string out;
  EXPECT_EQ(
      testing::run_command(bench + " --traces 2 --out " + (tmp.path() / "bad").string(), &out), 2);
  EXPECT_NE(out.find("--traces: '2' is not a case of suite 'traced'"), std::string::npos) << out;
  EXPECT_NE(out.find("a case index 0..1"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "bad" / "journal.sqlite"));

  const auto dir = tmp.path() / "b";
  ASSERT_EQ(testing::run_command(bench + " --traces 1 --out " + dir.string(), &out), 0) << out;
  std::ifstream index_file(dir / "traces" / "index.json");
  const auto index = nlohmann::json::parse(index_file);
  std::ifstream summary_file(dir / "summary.json");
  const auto summary = nlohmann::json::parse(summary_file);
  ASSERT_EQ(index["episodes"].size(), 1u);
  const auto& episode = index["episodes"][0];
  EXPECT_EQ(episode["case_index"], 1);
  EXPECT_EQ(episode["case"], summary["cases"][1]["name"]);
  int compared = 0;
  for (const char* set : {"stiff", "soft"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "traces" / episode["traces"][set].get<std::string>()))
        << set;
    for (const auto& r : summary["results"])
      if (r["case"] == episode["case"] && r["controller_set"] == set && r["seed_index"] == 0) {
        EXPECT_EQ(r["cost"].get<double>(), episode["results"][set]["cost"].get<double>()) << set;
        ++compared;
      }
  }
  EXPECT_EQ(compared, 2);
  EXPECT_EQ(out.find("warning"), std::string::npos) << out;
}

// Issue 16, item 7: a suite's name becomes out/bench-<name>; it is one safe path component.
TEST(Cli, CheckSuiteWhoseNameLeavesTheOutFolderExitsTwo) {
  testing::TempDir tmp;
  const auto suite = tmp.write("suite.yaml",
                               "suite_version: 1\nname: ../../escaped\nseed: 1\n"
                               "plant: {plugin: lti.process, duration: 5.0}\n"
                               "objective: {plugin: iae_cost}\ncases:\n  - {name: fine}\n");
  std::string out;
  EXPECT_EQ(testing::run_command(std::string(SIMTUNE_BINARY) + " check " + suite.string(), &out),
            2);
  EXPECT_NE(out.find(suite.string() + ":2:"), std::string::npos) << out;
  EXPECT_NE(out.find("the name contains '/'"), std::string::npos) << out;
}

// Issue 16, item 15: a model path that is a symlink loop was "file not found" plus a false
// "required parameter is missing".
TEST(Cli, ModelPathThatIsASymlinkLoopSaysSo) {
  testing::TempDir tmp;
  std::filesystem::create_symlink("loop.urdf", tmp.path() / "loop.urdf");
  const auto spec = tmp.write("loop.yaml", std::string(R"(spec_version: 1
plant: {plugin: simbody.mobile_manipulator, model: loop.urdf, scenario: )") +
                                               SIMTUNE_SOURCE_ROOT +
                                               R"(/models/scenarios/static_hold.yaml}
controllers:
  c: [{plugin: pid, joints: all}]
study:
  - {stage: compare, controllers: [c]}
objective: {plugin: iae_cost}
)");
  std::string out;
  EXPECT_EQ(testing::run_command(std::string(SIMTUNE_BINARY) + " check " + spec.string(), &out), 2)
      << out;
  EXPECT_NE(out.find("Too many levels of symbolic links"), std::string::npos) << out;
  EXPECT_EQ(out.find("required parameter is missing"), std::string::npos) << out;
  EXPECT_NE(out.find("\n1 error(s)"), std::string::npos) << out;
}

TEST(Cli, CheckAndRunOnAFifoExitTwoWithoutWaitingForAWriter) {
  // `check` first tells a suite from a spec; that probe must not open the FIFO and wait either.
  testing::TempDir tmp;
  const auto fifo = tmp.path() / "spec.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string command : {"check", "run"}) {
    SCOPED_TRACE(command);
    std::string out;
    const std::string out_option =
        command == "run" ? " --out " + (tmp.path() / "out").string() : "";
    EXPECT_EQ(testing::run_command(simtune_cmd() + " " + command + " " + fifo.string() + out_option,
                                   &out),
              2)
        << out;
    EXPECT_NE(out.find("spec.yaml: the spec file is a FIFO"), std::string::npos) << out;
  }
}

TEST(Cli, DescribeShowsUnitsAndBounds) {
  std::string out;
  ASSERT_EQ(testing::run_command(simtune_cmd() + " describe test.oscillator --json", &out), 0);
  const auto j = nlohmann::json::parse(out.substr(out.find('{')));
  bool found = false;
  for (const auto& p : j["parameters"])
    if (p["name"] == "stiffness") {
      found = true;
      EXPECT_EQ(p["unit"], "N/m");
      EXPECT_EQ(p["min"], 0.0);
    }
  EXPECT_TRUE(found);
  EXPECT_EQ(testing::run_command(simtune_cmd() + " describe no.such.plugin", &out), 2);
}

TEST(Cli, HelpOnEveryCommand) {
  for (const char* cmd : {"plugins", "describe", "check", "run", "bench", "report"}) {
    std::string out;
    EXPECT_EQ(testing::run_command(std::string(SIMTUNE_BINARY) + " " + cmd + " --help", &out), 0)
        << cmd;
    EXPECT_NE(out.find("Usage"), std::string::npos) << cmd << ": " << out;
  }
}

// A study slow enough to be killed mid-way: each trial integrates a stiff-ish oscillator finely.
const char* kSlowStudy = R"(spec_version: 1
name: kill-and-resume
seed: 5
plant: {plugin: test.oscillator, duration: 2.0, substeps: 4000}
controllers:
  baseline: [{plugin: test.pd, joints: all, kp: 2.0, kd: 0.5}]
objective: {plugin: test.iae}
study:
  - stage: tune
    from: baseline
    joints: [x]
    candidate:
      plugin: test.pd
      search: {kp: [0.5, 40.0, log], kd: [0.05, 10.0, log]}
    optimizer: {plugin: test.random, evaluations: 30}
  - {stage: compare, controllers: [baseline, tuned]}
)";

std::int64_t journal_trials(const std::filesystem::path& file) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return -1;
  }
  sqlite3_busy_timeout(db, 1000);
  sqlite3_stmt* s = nullptr;
  std::int64_t n = -1;
  if (sqlite3_prepare_v2(db, "SELECT COUNT(*) FROM trials", -1, &s, nullptr) == SQLITE_OK &&
      sqlite3_step(s) == SQLITE_ROW)
    n = sqlite3_column_int64(s, 0);
  sqlite3_finalize(s);
  sqlite3_close(db);
  return n;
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

nlohmann::json comparable_summary(const std::filesystem::path& dir) {
  std::ifstream in(dir / "summary.json");
  auto s = nlohmann::json::parse(in);
  nlohmann::json out;
  out["compare_cost"] = {s["compare"]["baseline"]["cost"], s["compare"]["tuned"]["cost"]};
  for (const auto& st : s["stages"])
    if (st.contains("joints"))
      for (const auto& j : st["joints"])
        out["tuned"].push_back({j["best_cost"], j["best_parameters"], j["history"]});
  out["sets"] = s["sets"];
  out["trials"] = s["trials"];
  return out;
}

// `--seed N` is the spec with `seed: N` written in it: the same summary, to the last digit, as
// the edited file (a different seed gives other numbers, so the flag is not ignored), recorded
// in summary.json; a resume on another seed is refused, naming both (exit 1, as for any journal
// of other inputs).
TEST(Cli, SeedFlagEqualsTheSpecWithThatSeed) {
  testing::TempDir tmp;
  std::string text = kSlowStudy;
  text.replace(text.find("substeps: 4000"), 14, "substeps: 40");
  text.replace(text.find("evaluations: 30"), 15, "evaluations: 6");
  std::string edited = text;
  edited.replace(edited.find("seed: 5"), 7, "seed: 9");
  const auto spec = tmp.write("study.yaml", text);
  const auto spec9 = tmp.write("study9.yaml", edited);
  auto run = [&](const std::filesystem::path& file, const std::string& dir,
                 const std::string& extra) {
    std::string out;
    const int rc =
        testing::run_command(simtune_cmd() + " run " + file.string() + " --jobs 2 --out " +
                                 (tmp.path() / dir).string() + extra,
                             &out);
    EXPECT_EQ(rc, 0) << out;
    std::ifstream in(tmp.path() / dir / "summary.json");
    return nlohmann::json::parse(in);
  };
  const auto by_flag = run(spec, "flag", " --seed 9");
  const auto by_file = run(spec9, "file", "");
  const auto own = run(spec, "own", "");
  EXPECT_EQ(by_flag["seed"], 9);
  EXPECT_EQ(own["seed"], 5);
  // The whole summary but wall times, the job count, the spec's path and its hash (the two files
  // differ in one digit).
  auto comparable = [](nlohmann::json j) {
    j.erase("spec_hash");
    return testing::comparable_summary(j);
  };
  EXPECT_EQ(comparable(by_flag), comparable(by_file));
  EXPECT_NE(by_flag["sets"], own["sets"]);
  std::string out;
  EXPECT_EQ(testing::run_command(simtune_cmd() + " run " + spec.string() + " --resume --seed 10 " +
                                     "--out " + (tmp.path() / "flag").string(),
                                 &out),
            1)
      << out;
  EXPECT_NE(out.find("was written with seed 9, not 10"), std::string::npos) << out;
}

TEST(Cli, KilledStudyResumesToTheUninterruptedResult) {
  testing::TempDir tmp;
  const auto spec = tmp.write("study.yaml", kSlowStudy);
  std::string out;
  ASSERT_EQ(testing::run_command(simtune_cmd() + " run " + spec.string() + " --jobs 1 --out " +
                                     (tmp.path() / "ref").string(),
                                 &out),
            0)
      << out;
  const auto reference = comparable_summary(tmp.path() / "ref");

  const auto dir = tmp.path() / "killed";
  const auto journal = dir / "journal.sqlite";
  const std::vector<std::string> base = {SIMTUNE_BINARY,
                                         "--plugin-path",
                                         testing::plugin_dir("good").string(),
                                         "run",
                                         spec.string(),
                                         "--jobs",
                                         "1",
                                         "--out",
                                         dir.string()};
  int kills = 0;
  bool finished = false;
  for (int attempt = 0; attempt < 12 && !finished; ++attempt) {
    auto args = base;
    if (attempt > 0) args.push_back("--resume");
    const std::int64_t before = std::max<std::int64_t>(0, journal_trials(journal));
    const pid_t pid = spawn(args);
    // Kill once a few more trials have landed (a different point each time).
    const std::int64_t target = before + 1 + attempt % 3;
    int status = 0;
    bool exited = false;
    for (int i = 0; i < 4000; ++i) {
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        break;
      }
      if (journal_trials(journal) >= target) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (!exited) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      ++kills;
      continue;
    }
    ASSERT_TRUE(WIFEXITED(status));
    ASSERT_EQ(WEXITSTATUS(status), 0);
    finished = true;
  }
  if (!finished) {
    ASSERT_EQ(testing::run_command(simtune_cmd() + " run " + spec.string() +
                                       " --jobs 1 --resume --out " + dir.string(),
                                   &out),
              0)
        << out;
  }
  EXPECT_GE(kills, 3);
  EXPECT_EQ(comparable_summary(dir), reference);
  EXPECT_EQ(journal_trials(journal), 32);  // every trial exactly once
}

}  // namespace
}  // namespace simtune
