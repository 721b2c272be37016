// A run folder's results cannot go stale or collide (issue 16, items 1, 15 and 17): --resume
// refuses when a file or plugin library that determines a result changed, naming it; a corrupted
// journal row or a read-only run is called what it is; a second process writing into a folder
// that a run holds is refused.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "journal_check.hpp"
#include "test_support.hpp"

namespace simtune {
namespace {

namespace fs = std::filesystem;

// A study whose plant reads its reference from `reference_file` (a referenced input, like a
// scenario) and whose plugins come from `plugin_dir`.
struct RunFolder {
  testing::TempDir tmp;
  fs::path plugins = testing::plugin_dir("faulty");
  fs::path reference = tmp.write("reference.txt", "1.0\n");
  fs::path spec;
  fs::path out = tmp.path() / "out";

  explicit RunFolder(const std::string& plant_extra = "") {
    spec = tmp.write("study.yaml",
                     "spec_version: 1\n"
                     "name: inputs\n"
                     "seed: 5\n"
                     "plant: {plugin: fault.plant, duration: 0.2, reference_file: reference.txt" +
                         plant_extra +
                         "}\n"
                         "controllers:\n"
                         "  baseline: [{plugin: fault.controller, joints: all, kp: 1.0}]\n"
                         "objective: {plugin: fault.objective}\n"
                         "study:\n"
                         "  - stage: tune\n"
                         "    from: baseline\n"
                         "    joints: [x]\n"
                         "    candidate: {plugin: fault.controller, search: {kp: [0.1, 50.0]}}\n"
                         "    optimizer: {plugin: fault.optimizer, evaluations: 4}\n"
                         "  - {stage: compare, controllers: [baseline, tuned]}\n");
  }
  [[nodiscard]] std::string command(bool resume) const {
    return std::string(SIMTUNE_BINARY) + " --plugin-path " + plugins.string() + " run " +
           spec.string() + " --jobs 1 --no-traces --out " + out.string() +
           (resume ? " --resume" : "");
  }
  int run(bool resume, std::string* output) const {
    return testing::run_command(command(resume), output);
  }
};

using testing::bytes_of;

TEST(RunFolder, ResumeRefusesAChangedReferencedFileNamingIt) {
  RunFolder f;
  std::string out;
  ASSERT_EQ(f.run(false, &out), 0) << out;
  ASSERT_EQ(f.run(true, &out), 0) << "an unchanged run must resume: " << out;
  std::ofstream(f.reference) << "2.0\n";  // the input changes, the spec does not
  const std::string journal = bytes_of(f.out / "journal.sqlite");
  EXPECT_EQ(f.run(true, &out), 1) << out;
  EXPECT_NE(out.find("plant.reference_file (" + f.reference.string() + ") changed"),
            std::string::npos)
      << out;
  EXPECT_EQ(bytes_of(f.out / "journal.sqlite"), journal) << "the journal was modified";
}

TEST(RunFolder, ResumeRefusesAChangedPluginLibraryNamingIt) {
  RunFolder f;
  const fs::path copy = f.tmp.path() / "plugins";
  fs::create_directory(copy);
  fs::copy_file(f.plugins / "simtune_faulty_plugins.so", copy / "simtune_faulty_plugins.so");
  f.plugins = copy;
  std::string out;
  ASSERT_EQ(f.run(false, &out), 0) << out;
  std::ofstream(copy / "simtune_faulty_plugins.so", std::ios::app) << "rebuilt";
  EXPECT_EQ(f.run(true, &out), 1) << out;
  // The first of the library's plugins the run used is named (fault.controller).
  EXPECT_NE(out.find("plugin fault.controller (" + fs::canonical(copy).string() +
                     "/simtune_faulty_plugins.so) changed"),
            std::string::npos)
      << out;
}

TEST(RunFolder, CorruptedJournalRowIsRefusedNamingTheFile) {
  RunFolder f;
  std::string out;
  ASSERT_EQ(f.run(false, &out), 0) << out;
  const fs::path journal = f.out / "journal.sqlite";
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(journal.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE trials SET parameters = '{\"kp\": 1.' WHERE trial = 1",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  EXPECT_EQ(f.run(true, &out), 1) << out;
  EXPECT_NE(out.find("journal " + journal.string() + ": is corrupted: the parameters"),
            std::string::npos)
      << out;
  EXPECT_EQ(out.find("json.exception"), std::string::npos) << out;
}

// Root writes into a read-only file anyway, and CI runs as root: there the resume runs as
// `nobody` (setpriv, util-linux), who owns the run folder but not the right to write the journal.
TEST(RunFolder, ReadOnlyFinishedRunIsCalledReadOnly) {
  RunFolder f;
  std::string out;
  ASSERT_EQ(f.run(false, &out), 0) << out;
  std::string as_user;
  if (::geteuid() == 0) {
    constexpr uid_t kNobody = 65534;
    if (testing::run_command("setpriv --version", &out) != 0) GTEST_SKIP() << "no setpriv";
    ASSERT_EQ(::chown(f.tmp.path().c_str(), kNobody, kNobody), 0);
    for (const auto& entry : fs::recursive_directory_iterator(f.tmp.path()))
      ASSERT_EQ(::lchown(entry.path().c_str(), kNobody, kNobody), 0) << entry.path();
    as_user = "setpriv --reuid=65534 --regid=65534 --clear-groups ";
  }
  fs::permissions(f.out / "journal.sqlite", fs::perms::owner_read);
  EXPECT_EQ(testing::run_command(as_user + f.command(true), &out), 1) << out;
  EXPECT_NE(out.find("is not writable"), std::string::npos) << out;
  EXPECT_EQ(out.find("not a simtune journal"), std::string::npos) << out;
  fs::permissions(f.out / "journal.sqlite", fs::perms::owner_read | fs::perms::owner_write);
}

// A run and a --resume into one folder both did all the work: the second is now refused while
// the first holds the folder, and the first finishes as if alone.
TEST(RunFolder, SecondProcessIntoAHeldFolderIsRefused) {
  RunFolder f(", fault: slow_step, sleep: 0.01");  // 20 ticks of 10 ms per trial: seconds in all
  const pid_t first = ::fork();
  if (first == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::dup2(devnull, 2);
    ::execl("/bin/sh", "sh", "-c", f.command(false).c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait (without a time limit of our own) until the first run has created its journal.
  while (!fs::exists(f.out / "journal.sqlite")) {
    int status = 0;
    ASSERT_EQ(::waitpid(first, &status, WNOHANG), 0) << "the first run ended before its journal";
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::string out;
  const int second = f.run(true, &out);
  int status = 0;
  ::waitpid(first, &status, 0);
  EXPECT_EQ(second, 1) << out;
  EXPECT_NE(out.find("another simtune process is writing into " + f.out.string()),
            std::string::npos)
      << out;
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
}  // namespace simtune
