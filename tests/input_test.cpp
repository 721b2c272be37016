// Input files: only regular files under the size limit are read, once; YAML that yaml-cpp
// accepts silently (duplicate keys) or reports vaguely (deep nesting) is an error with its lines.
#include "simtune/input.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <string>
#include <tuple>

#include "bench/bench.hpp"
#include "expect_throws.hpp"
#include "spec/spec.hpp"
#include "test_support.hpp"

namespace simtune {
namespace {

// Sets an environment variable for one test.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
  ~ScopedEnv() { ::unsetenv(name_); }

 private:
  const char* name_;
};

TEST(InputFile, ReadsARegularFileWhole) {
  testing::TempDir tmp;
  const auto file = tmp.write("a.yaml", "a: 1\nb: [2, 3]\n");
  EXPECT_EQ(read_input_file(file.string(), "spec"), "a: 1\nb: [2, 3]\n");
}

TEST(InputFile, AFifoIsRefusedWithoutWaitingForAWriter) {
  testing::TempDir tmp;
  const auto fifo = tmp.path() / "spec.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  SIMTUNE_EXPECT_THROWS_MESSAGE(read_input_file(fifo.string(), "spec"), InputError,
                                "spec\\.yaml: the spec file is a FIFO; simtune reads its inputs "
                                "only from regular files");
}

TEST(InputFile, ADeviceIsRefusedUnread) {
  // /dev/zero never ends: reading it would grow memory until bad_alloc.
  SIMTUNE_EXPECT_THROWS_MESSAGE(read_input_file("/dev/zero", "robot model"), InputError,
                                "/dev/zero: the robot model file is a character device");
}

TEST(InputFile, AFolderAndAMissingFileAreRefused) {
  testing::TempDir tmp;
  SIMTUNE_EXPECT_THROWS_MESSAGE(read_input_file(tmp.path().string(), "scenario"), InputError,
                                "the scenario file is a folder");
  SIMTUNE_EXPECT_THROWS_MESSAGE(read_input_file((tmp.path() / "none.yaml").string(), "suite"),
                                InputError, "none\\.yaml: cannot open the suite file: No such");
}

TEST(InputFile, TheSizeLimitIsConfigurable) {
  testing::TempDir tmp;
  const auto file = tmp.write("big.yaml", std::string(200, '#'));
  {
    ScopedEnv limit("SIMTUNE_MAX_INPUT_BYTES", "100");
    EXPECT_EQ(max_input_bytes(), 100u);
    SIMTUNE_EXPECT_THROWS_MESSAGE(read_input_file(file.string(), "spec"), InputError,
                                  "has 200 bytes, more than the limit of 100 bytes \\(set "
                                  "SIMTUNE_MAX_INPUT_BYTES");
  }
  {
    ScopedEnv limit("SIMTUNE_MAX_INPUT_BYTES", "1K");
    EXPECT_EQ(max_input_bytes(), 1024u);
    EXPECT_EQ(read_input_file(file.string(), "spec").size(), 200u);
  }
  EXPECT_EQ(max_input_bytes(), 16u << 20);  // the default
  ScopedEnv bad("SIMTUNE_MAX_INPUT_BYTES", "lots");
  SIMTUNE_EXPECT_THROWS_MESSAGE(max_input_bytes(), InputError,
                                "SIMTUNE_MAX_INPUT_BYTES: expected a positive number of bytes.*"
                                "found 'lots'");
}

TEST(YamlText, ADuplicateKeyNamesBothLinesInEveryMap) {
  const auto problems =
      check_yaml_text("a: 1\nb:\n  c: 2\n  c: 3\nd: [{x: 1, x: 2}]\na: 4\n", "f.yaml");
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(problems[0].key_path, "b.c");
  EXPECT_EQ(problems[0].mark.line, 4);
  EXPECT_EQ(problems[0].message,
            "key 'c' given twice in one map: first at line 3, again at "
            "line 4; remove one");
  EXPECT_EQ(problems[1].key_path, "d[0].x");
  EXPECT_EQ(problems[1].mark.line, 5);
  EXPECT_EQ(problems[2].key_path, "a");
  EXPECT_EQ(problems[2].mark.str(), "f.yaml:6:1");
  EXPECT_NE(problems[2].message.find("first at line 1, again at line 6"), std::string::npos);
  // The same key in two different maps is fine.
  EXPECT_TRUE(check_yaml_text("a: {k: 1}\nb: {k: 2}\nl: [{k: 1}, {k: 2}]\n", "f.yaml").empty());
}

TEST(YamlText, DeepNestingSaysHowDeep) {
  const std::string deep = std::string(100, '[') + std::string(100, ']');
  const auto problems = check_yaml_text(deep, "f.yaml");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].message.rfind("nesting deeper than 64 levels", 0), 0u)
      << problems[0].message;
  EXPECT_EQ(problems[0].mark.line, 1);
  // Beyond yaml-cpp's own recursion limit the message is the same, not "bad file".
  const std::string deeper = std::string(3000, '[') + std::string(3000, ']');
  const auto more = check_yaml_text(deeper, "f.yaml");
  ASSERT_EQ(more.size(), 1u);
  EXPECT_EQ(more[0].message.rfind("nesting deeper than 64 levels", 0), 0u) << more[0].message;
  EXPECT_TRUE(check_yaml_text(std::string(60, '[') + std::string(60, ']'), "f.yaml").empty());
}

TEST(YamlText, TextTheParserCannotReadOnIsRefusedAtItsPlaceWithoutHanging) {
  // yaml-cpp 0.7 loops forever on each of these (found by the fuzzers): a token its document
  // parser cannot place is never consumed. Each is invalid YAML; the error names where it is.
  using namespace std::string_literals;
  for (const auto& [text, line, column] : std::vector<std::tuple<std::string, int, int>>{
           {", a\n", 1, 1},
           {"# comment\n\n  ,\n", 3, 3},
           {"a: 1\n---\n, b\n", 3, 1},
           {"--- , a\n", 1, 5},
           {"a: 1\n%x\n, b\n", 3, 1},
           {"\"x\"\n, b\n", 2, 1},
           {"\"\"\"\",\"\"\n", 1, 5},    // the scenario fuzzer's second find, reduced
           {"\0, name: 1\n"s, 1, 1}}) {  // the spec fuzzer's: a NUL, then ','
    SCOPED_TRACE(text);
    const auto problems = check_yaml_text(text, "f.yaml");
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_EQ(problems[0].mark.file, "f.yaml");
    EXPECT_EQ(problems[0].mark.line, line);
    EXPECT_EQ(problems[0].mark.column, column);
    EXPECT_EQ(problems[0].message.rfind("not valid YAML: the parser cannot read on from here", 0),
              0u)
        << problems[0].message;
  }
  // A ',' that YAML can place is read as YAML reads it: a flow list continued on a new line, a
  // plain scalar continued on a more indented line, text in block scalars and comments.
  EXPECT_TRUE(check_yaml_text("a: [1\n  , 2]\n", "f.yaml").empty());
  EXPECT_TRUE(check_yaml_text("a:\n  b: 1\n   , name]\n", "f.yaml").empty());
  EXPECT_TRUE(check_yaml_text("a: [1, 2]\nb: x, y\n# , c\n", "f.yaml").empty());
  EXPECT_TRUE(check_yaml_text("d: >-\n  some text\n  , more text\ne: 1\n", "f.yaml").empty());
  EXPECT_TRUE(check_yaml_text("d: |\n  , text\n", "f.yaml").empty());
  // Several documents that each make progress are not taken for the loop.
  EXPECT_TRUE(check_yaml_text("a: 1\n---\n---\nb: 2\n", "f.yaml").empty());
}

TEST(YamlText, AnAliasInsideItsOwnAnchorIsRefusedAsACycle) {
  // yaml-cpp builds these as nodes that contain themselves; walking one never ends.
  for (const auto& [text, line, column] :
       std::vector<std::tuple<std::string, int, int>>{{"a: &x {b: *x}\n", 1, 11},
                                                      {"a: &x\n  b:\n    c: [1, *x]\n", 3, 12},
                                                      {"- &l [1, 2, *l]\n", 1, 13}}) {
    SCOPED_TRACE(text);
    const auto problems = check_yaml_text(text, "f.yaml");
    ASSERT_EQ(problems.size(), 1u);
    EXPECT_EQ(problems[0].mark.line, line);
    EXPECT_EQ(problems[0].mark.column, column);
    EXPECT_NE(problems[0].message.find("refers to the map or list it is part of"),
              std::string::npos)
        << problems[0].message;
  }
  // An alias after its anchored collection has closed is an ordinary reuse.
  EXPECT_TRUE(check_yaml_text("a: &x {b: 1}\nc: *x\nd: {e: *x}\n", "f.yaml").empty());
}

TEST(YamlText, AliasesAreCheckedOnceNotExpanded) {
  // A billion-laughs document: expanding the aliases would take 10^9 visits.
  std::string text = "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 9; ++i) {
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "l" + std::to_string(...).
    const std::string name = std::to_string(i), previous = std::to_string(i - 1);
    text += 'l';
    text += name;
    text += ": &l";
    text += name;
    text += " [";
    for (int k = 0; k < 10; ++k) {
      text += k ? ", *l" : "*l";
      text += previous;
    }
    text += "]\n";
  }
  EXPECT_TRUE(check_yaml_text(text, "f.yaml").empty());
}

TEST(YamlText, SyntaxErrorsHaveTheirLineAndColumn) {
  const auto problems = check_yaml_text("a: 1\nb: [1, 2\n", "f.yaml");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].mark.file, "f.yaml");
  EXPECT_GT(problems[0].mark.line, 1);
  EXPECT_EQ(problems[0].message.rfind("not valid YAML: ", 0), 0u) << problems[0].message;
}

}  // namespace
}  // namespace simtune

// Every file kind goes through the same reading: specs and suites here, scenarios in the plant's
// tests.
namespace simtune {
namespace {

const char* kSuite = R"(suite_version: 1
name: s
plant: {plugin: test.oscillator, duration: 1.0}
objective: {plugin: test.iae}
cases:
  - {name: soft, plant: {stiffness: 1.0}}
  - {name: stiff, plant: {stiffness: 9.0}}
)";

std::string with(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(SuiteReading, AGoodSuiteLoads) {
  testing::TempDir tmp;
  auto registry = testing::test_registry();
  const Suite suite = load_suite(tmp.write("suite.yaml", kSuite), *registry);
  ASSERT_EQ(suite.cases.size(), 2u);
  EXPECT_EQ(suite.cases[1].name, "stiff");
}

TEST(SuiteReading, RecordEveryZeroIsAnErrorNotADivisionByZero) {
  testing::TempDir tmp;
  auto registry = testing::test_registry();
  const auto file = tmp.write(
      "suite.yaml",
      with(kSuite, "cases:", "episode: {record_every: 0, max_saturation_time: -1}\ncases:"));
  const auto e = testing::thrown<InputError>([&] { load_suite(file, *registry); },
                                             "episode\\.record_every: value 0 is out of range");
  ASSERT_TRUE(e);
  ASSERT_EQ(e->diagnostics().size(), 2u);  // both episode errors of this phase together
  EXPECT_EQ(e->diagnostics()[0].mark.line, 5);
  EXPECT_EQ(e->diagnostics()[1].key_path, "episode.max_saturation_time");
}

TEST(SuiteReading, UnknownEpisodeAndCaseKeysAreErrors) {
  testing::TempDir tmp;
  auto registry = testing::test_registry();
  std::string text = with(kSuite, "cases:", "episode: {record_evry: 5}\ncases:");
  text = with(text, "{name: stiff,", "{name: stiff, seeds: 3,");
  const auto e = testing::thrown<InputError>(
      [&] { load_suite(tmp.write("suite.yaml", text), *registry); }, "unknown key");
  ASSERT_TRUE(e);
  ASSERT_EQ(e->diagnostics().size(), 2u) << e->what();
  EXPECT_EQ(e->diagnostics()[0].key_path, "episode.record_evry");
  EXPECT_EQ(e->diagnostics()[1].key_path, "cases[1].seeds");
  EXPECT_EQ(e->diagnostics()[1].mark.line, 8);
  EXPECT_NE(e->diagnostics()[1].message.find("allowed: name, plant"), std::string::npos);
}

TEST(SuiteReading, DuplicateCaseNamesAreErrorsWithBothLines) {
  testing::TempDir tmp;
  auto registry = testing::test_registry();
  const auto file = tmp.write("suite.yaml", with(kSuite, "name: stiff", "name: soft"));
  SIMTUNE_EXPECT_THROWS_MESSAGE(load_suite(file, *registry), InputError,
                                "suite\\.yaml:7:5: cases: duplicate case name 'soft' \\(first at "
                                "line 6\\)");
}

TEST(FileKinds, DuplicateKeysAreErrorsInSpecsAndSuites) {
  testing::TempDir tmp;
  auto registry = testing::test_registry();
  const auto suite = tmp.write("suite.yaml", with(kSuite, "name: s\n", "name: s\nname: t\n"));
  SIMTUNE_EXPECT_THROWS_MESSAGE(load_suite(suite, *registry), InputError,
                                "suite\\.yaml:3:1: name: key 'name' given twice in one map: first "
                                "at line 2, again at line 3");
  const auto spec = tmp.write("spec.yaml", "spec_version: 1\nseed: 1\nseed: 2\n");
  SIMTUNE_EXPECT_THROWS_MESSAGE(load_spec(spec), InputError,
                                "spec\\.yaml:3:1: seed: key 'seed' given twice in one map: first "
                                "at line 2, again at line 3");
  // Two controller sets of one name are two keys of one map.
  const auto sets =
      tmp.write("sets.yaml", "spec_version: 1\ncontrollers:\n  a: []\n  b: []\n  a: []\n");
  SIMTUNE_EXPECT_THROWS_MESSAGE(load_spec(sets), InputError,
                                "sets\\.yaml:5:3: controllers\\.a: key 'a' given twice");
}

TEST(FileKinds, SpecsAndSuitesMustBeRegularFiles) {
  auto registry = testing::test_registry();
  SIMTUNE_EXPECT_THROWS_MESSAGE(load_spec("/dev/zero"), InputError,
                                "the spec file is a character device");
  SIMTUNE_EXPECT_THROWS_MESSAGE(load_suite("/dev/zero", *registry), InputError,
                                "the suite file is a character device");
}

}  // namespace
}  // namespace simtune
