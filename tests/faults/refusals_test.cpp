// Hardening, third round (issue 23): every input that decides a result is fingerprinted (the
// contents of a stage's suite of cases, the parameters of every controller set, wherever they come
// from), a refused command writes nothing, no name can make two results share a key, and the
// command line refuses what the spec refuses.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "journal_check.hpp"
#include "test_support.hpp"

namespace simtune {
namespace {

namespace fs = std::filesystem;
using testing::bytes_of;

const std::string kSimtune = SIMTUNE_BINARY;

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// A study on the fault plugins, tuned on the two cases of a suite file (cases.yaml), and a suite
// for benches of its controller sets.
struct Folder {
  testing::TempDir tmp;
  fs::path plugins = testing::plugin_dir("faulty");
  fs::path cases = tmp.write("cases.yaml",
                             "suite_version: 1\n"
                             "plant: {plugin: fault.plant}\n"
                             "cases:\n"
                             "  - {name: a, plant: {tau: 0.2}}\n"
                             "  - {name: b, plant: {tau: 0.3}}\n");
  fs::path suite = tmp.write("suite.yaml",
                             "suite_version: 1\n"
                             "name: faults\n"
                             "seed: 2\n"
                             "plant: {plugin: fault.plant, duration: 0.2}\n"
                             "objective: {plugin: fault.objective}\n"
                             "cases:\n"
                             "  - {name: a, plant: {tau: 0.2}}\n"
                             "  - {name: b, plant: {tau: 0.4}}\n");
  fs::path spec = tmp.write("study.yaml",
                            "spec_version: 1\n"
                            "name: refusals\n"
                            "seed: 5\n"
                            "plant: {plugin: fault.plant, duration: 0.2}\n"
                            "controllers:\n"
                            "  baseline: [{plugin: fault.controller, joints: all, kp: 1.0}]\n"
                            "objective: {plugin: fault.objective}\n"
                            "study:\n"
                            "  - stage: tune\n"
                            "    from: baseline\n"
                            "    joints: [x]\n"
                            "    cases: cases.yaml\n"
                            "    aggregate: mean\n"
                            "    candidate: {plugin: fault.controller, search: {kp: [0.1, 50.0]}}\n"
                            "    optimizer: {plugin: fault.optimizer, evaluations: 4}\n"
                            "  - {stage: compare, controllers: [baseline, tuned]}\n");
  fs::path out = tmp.path() / "out";

  [[nodiscard]] std::string prefix() const {
    return kSimtune + " --plugin-path " + plugins.string() + " ";
  }
  int run(const std::string& args, std::string* output) const {
    return testing::run_command(prefix() + args, output);
  }
  int study(const std::string& extra, std::string* output) const {
    return run("run " + spec.string() + " --jobs 1 --no-traces --out " + out.string() + extra,
               output);
  }
};

// Item 1b: a stage's suite of cases is an input like the scenario: editing a case's plant
// parameters refuses --resume naming the suite file, and leaves the run as it was.
TEST(Fingerprints, ResumeRefusesAnEditedSuiteOfStageCases) {
  Folder f;
  std::string out;
  ASSERT_EQ(f.study("", &out), 0) << out;
  ASSERT_EQ(f.study(" --resume", &out), 0) << "an unchanged run must resume: " << out;
  const std::string journal = bytes_of(f.out / "journal.sqlite");
  const std::string summary = bytes_of(f.out / "summary.json");
  const std::string edited = replaced(bytes_of(f.cases), "tau: 0.3", "tau: 0.6");
  std::ofstream(f.cases) << edited;
  EXPECT_EQ(f.study(" --resume", &out), 1) << out;
  EXPECT_NE(out.find("study[0].cases"), std::string::npos) << out;
  EXPECT_NE(out.find(f.cases.string()), std::string::npos) << out;
  EXPECT_EQ(bytes_of(f.out / "journal.sqlite"), journal) << "the journal was modified";
  EXPECT_EQ(bytes_of(f.out / "summary.json"), summary) << "the summary was modified";
}

// Item 1a: a bench keyed its journal by set names; a set whose gains changed in the run folder's
// summary.json mixed old and new trials in one mean. Now the bench refuses, naming the set.
TEST(Fingerprints, BenchResumeRefusesChangedControllerParameters) {
  Folder f;
  std::string out;
  ASSERT_EQ(f.study("", &out), 0) << out;
  const fs::path bench = f.tmp.path() / "bench";
  const std::string command = "bench " + f.suite.string() + " --controllers " + f.out.string() +
                              " --jobs 1 --traces none --out " + bench.string();
  ASSERT_EQ(f.run(command, &out), 0) << out;
  ASSERT_EQ(f.run(command + " --resume", &out), 0) << out;
  const std::string journal = bytes_of(bench / "journal.sqlite");
  const std::string bench_summary = bytes_of(bench / "summary.json");
  nlohmann::json run = nlohmann::json::parse(bytes_of(f.out / "summary.json"));
  run["sets"]["baseline"][0]["parameters"]["kp"] = 4.0;  // was 1.0
  std::ofstream(f.out / "summary.json") << run.dump(1);
  EXPECT_EQ(f.run(command + " --resume", &out), 1) << out;
  EXPECT_NE(out.find("sets.baseline[0] (fault.controller) has other parameters"), std::string::npos)
      << out;
  EXPECT_EQ(bytes_of(bench / "journal.sqlite"), journal);
  EXPECT_EQ(bytes_of(bench / "summary.json"), bench_summary);
}

// Item 2: two run folders of one base name (or one folder twice) gave four table rows from two
// trials. Refused before anything runs; and a set name of "" in a summary is refused too.
TEST(Keys, BenchSetsThatWouldShareANameAreRefused) {
  Folder f;
  std::string out;
  ASSERT_EQ(f.study("", &out), 0) << out;
  const fs::path other = f.tmp.path() / "elsewhere" / "out";
  fs::create_directories(other.parent_path());
  fs::copy(f.out, other, fs::copy_options::recursive);
  const fs::path bench = f.tmp.path() / "bench";
  for (const std::string& second : {f.out.string(), other.string()}) {
    EXPECT_EQ(f.run("bench " + f.suite.string() + " --controllers " + f.out.string() + " " +
                        second + " --jobs 1 --out " + bench.string(),
                    &out),
              2)
        << out;
    EXPECT_NE(out.find("would have the name of a set of " + f.out.string()), std::string::npos)
        << out;
    EXPECT_FALSE(fs::exists(bench)) << "a refused bench created its folder";
  }
  nlohmann::json run = nlohmann::json::parse(bytes_of(f.out / "summary.json"));
  run["sets"][""] = run["sets"]["baseline"];
  std::ofstream(f.out / "summary.json") << run.dump(1);
  EXPECT_EQ(f.run("bench " + f.suite.string() + " --controllers " + f.out.string() +
                      " --jobs 1 --out " + bench.string(),
                  &out),
            2)
      << out;
  EXPECT_NE(out.find("sets.: the name is empty"), std::string::npos) << out;
}

// Item 9: an unknown --baseline was found only after every trial had run.
TEST(Refusals, UnknownBaselineIsRefusedBeforeAnyTrial) {
  Folder f;
  std::string out;
  ASSERT_EQ(f.study("", &out), 0) << out;
  const fs::path bench = f.tmp.path() / "bench";
  EXPECT_EQ(f.run("bench " + f.suite.string() + " --controllers " + f.out.string() +
                      " --baseline nosuch --jobs 1 --out " + bench.string(),
                  &out),
            2)
      << out;
  EXPECT_NE(out.find("no controller set named 'nosuch'; sets: baseline, tuned"), std::string::npos)
      << out;
  EXPECT_EQ(out.find("trials, ETA"), std::string::npos) << "trials ran before the refusal: " << out;
  EXPECT_FALSE(fs::exists(bench));
}

// Item 3: a resume refused for a corrupted journal row first replaced the finished run's
// summary.json with a failure stub. Every row is now read before anything is written.
TEST(Refusals, ResumeRefusedForACorruptedRowLeavesTheSummaryAsItWas) {
  Folder f;
  std::string out;
  ASSERT_EQ(f.study("", &out), 0) << out;
  const fs::path journal = f.out / "journal.sqlite";
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(journal.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db,
                         "PRAGMA journal_mode=DELETE; UPDATE trials SET metrics = '{\"iae\": ' "
                         "WHERE stage = 'compare'",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  const std::string summary = bytes_of(f.out / "summary.json");
  const std::string journal_bytes = bytes_of(journal);
  EXPECT_EQ(f.study(" --resume", &out), 1) << out;
  EXPECT_NE(out.find("is corrupted: the metrics of a recorded trial"), std::string::npos) << out;
  EXPECT_EQ(bytes_of(f.out / "summary.json"), summary) << "the refused resume rewrote the summary";
  EXPECT_EQ(bytes_of(journal), journal_bytes);
}

// Item 3: `run --out DIR` into a folder with results but no journal overwrote them silently.
TEST(Refusals, NewRunIntoAFolderHoldingResultsWithoutAJournalIsRefusedUnlessForced) {
  Folder f;
  fs::create_directories(f.out / "traces");
  const fs::path summary = f.tmp.write("out/summary.json", "{\"kind\": \"run\"}\n");
  const fs::path trace = f.tmp.write("out/traces/compare_baseline.csv", "time\n0\n");
  std::string out;
  EXPECT_EQ(f.study("", &out), 1) << out;
  EXPECT_NE(out.find(f.out.string() + " already holds files (summary.json, traces)"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("--force"), std::string::npos) << out;
  EXPECT_EQ(bytes_of(summary), "{\"kind\": \"run\"}\n");
  EXPECT_EQ(bytes_of(trace), "time\n0\n");
  EXPECT_FALSE(fs::exists(f.out / "journal.sqlite"));
  // The same for a bench; and --force is the user saying otherwise.
  EXPECT_EQ(f.run("bench " + f.suite.string() + " --controllers " + f.spec.string() +
                      " --jobs 1 --out " + f.out.string(),
                  &out),
            1)
      << out;
  EXPECT_NE(out.find("already holds files"), std::string::npos) << out;
  EXPECT_EQ(f.study(" --force", &out), 0) << out;
  // An empty folder (made by the user for the run) is fine without --force.
  fs::create_directory(f.tmp.path() / "empty");
  EXPECT_EQ(f.run("run " + f.spec.string() + " --jobs 1 --no-traces --out " +
                      (f.tmp.path() / "empty").string(),
                  &out),
            0)
      << out;
}

// Item 8: `--seed -1` wrapped to 2^64 - 1 and 2^64 saturated; the spec's `seed:` refuses both.
TEST(Refusals, SeedOnTheCommandLineIsReadAsTheSpecReadsIt) {
  Folder f;
  for (const std::string seed : {"-1", "18446744073709551616", "1e3", "0x10", "", "12abc"}) {
    std::string out;
    EXPECT_EQ(f.study(" --seed '" + seed + "'", &out), 2) << seed << ": " << out;
    EXPECT_NE(out.find("--seed: '" + seed + "'"), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(f.out)) << seed;
  }
  std::string out;
  EXPECT_EQ(f.study(" --seed 18446744073709551615", &out), 0) << out;
  EXPECT_EQ(nlohmann::json::parse(bytes_of(f.out / "summary.json"))["seed"].get<std::uint64_t>(),
            18446744073709551615ULL);
}

// Item 12: a failed write of the results to stdout exited 0 without a word.
TEST(Refusals, AFailedWriteToStandardOutputIsAnError) {
  Folder f;
  std::string out;
  // stdout to /dev/full, stderr (the group's) to the test.
  EXPECT_EQ(testing::run_command("{ " + f.prefix() + "plugins > /dev/full; }", &out), 1) << out;
  EXPECT_NE(out.find("cannot write the results to standard output"), std::string::npos) << out;
}

}  // namespace
}  // namespace simtune
