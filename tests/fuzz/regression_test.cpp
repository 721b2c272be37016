// Replays every input the fuzzers once crashed on (tests/fuzz/regressions/<target>/) and every
// seed (tests/fuzz/seeds/, models/, bench/specs/) through the fuzz harness, in the normal build:
// each must load or be rejected with a simtune input error — no other exception, no crash; an
// input named refused_* must be rejected.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "loader_harness.hpp"

namespace simtune::fuzz {
namespace {
namespace fs = std::filesystem;

using Check = bool (*)(const std::uint8_t*, std::size_t);

std::vector<fs::path> files_in(const fs::path& dir, const std::string& extension = "") {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename().string()[0] != '.' &&
        (extension.empty() || e.path().extension() == extension))
      out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

enum class Expect { kAnyCleanOutcome, kAccepted };

// A regression input named refused_*: an input a loader once accepted though it is wrong (a
// negative collision radius, an empty case name); it must be rejected, cleanly.
bool must_be_refused(const fs::path& f) { return f.filename().string().rfind("refused_", 0) == 0; }

void replay(const std::vector<fs::path>& files, Check check,
            Expect expect = Expect::kAnyCleanOutcome) {
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    std::ifstream in(f, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    bool accepted = false;
    EXPECT_NO_THROW(accepted =
                        check(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
    if (expect == Expect::kAccepted) {
      EXPECT_TRUE(accepted) << "a shipped file was rejected";
    }
    if (must_be_refused(f)) {
      EXPECT_FALSE(accepted) << "an input that must be refused was accepted";
    }
  }
}

const fs::path kRoot = SIMTUNE_SOURCE_ROOT;
const fs::path kFuzz = kRoot / "tests" / "fuzz";

TEST(FuzzRegressions, SpecInputsAreLoadedOrRejectedCleanly) {
  replay(files_in(kFuzz / "regressions" / "spec"), check_spec);
  // The seeds named ok_*.yaml are valid specs for the test plugins; the others probe errors.
  for (const auto& f : files_in(kFuzz / "seeds" / "spec"))
    replay(
        {f}, check_spec,
        f.filename().string().rfind("ok_", 0) == 0 ? Expect::kAccepted : Expect::kAnyCleanOutcome);
  replay(files_in(kRoot / "bench" / "specs", ".yaml"), check_spec);
}

TEST(FuzzRegressions, SuiteInputsAreLoadedOrRejectedCleanly) {
  replay(files_in(kFuzz / "regressions" / "suite"), check_suite);
  for (const auto& f : files_in(kFuzz / "seeds" / "suite"))
    replay(
        {f}, check_suite,
        f.filename().string().rfind("ok_", 0) == 0 ? Expect::kAccepted : Expect::kAnyCleanOutcome);
  replay(files_in(kRoot / "models" / "suites", ".yaml"), check_suite);
}

TEST(FuzzRegressions, ScenarioInputsAreLoadedOrRejectedCleanly) {
  replay(files_in(kFuzz / "regressions" / "scenario"), check_scenario);
  const auto shipped = files_in(kRoot / "models" / "scenarios", ".yaml");
  EXPECT_FALSE(shipped.empty());
  replay(shipped, check_scenario, Expect::kAccepted);
}

TEST(FuzzRegressions, UrdfInputsAreLoadedOrRejectedCleanly) {
  replay(files_in(kFuzz / "regressions" / "urdf"), check_urdf);
  const auto shipped = files_in(kRoot / "models" / "robots", ".urdf");
  EXPECT_FALSE(shipped.empty());
  replay(shipped, check_urdf, Expect::kAccepted);
}

}  // namespace
}  // namespace simtune::fuzz
