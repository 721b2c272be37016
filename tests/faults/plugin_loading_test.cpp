// Plugin loading against hostile libraries and search paths (issue 16, items 8, 12, 15, 18):
// manifests that return garbage are refused naming the file and the fault; a manifest that
// crashes costs only a child process under `run --isolate`; a relative SIMTUNE_PLUGIN_PATH entry
// and a symlink in a world-writable folder are refused; a refused library is named in the
// "unknown plugin" error of the spec that wanted it.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "expect_throws.hpp"
#include "journal_check.hpp"
#include "spec/spec.hpp"
#include "test_support.hpp"

namespace simtune {
namespace {

namespace fs = std::filesystem;

fs::path bad_manifest(int fault) {
  return testing::plugin_dir(fault == 8 ? "crashing_manifest" : "bad_manifest") /
         ("simtune_bad_manifest_" + std::to_string(fault) + ".so");
}

std::string load_error(const fs::path& file) {
  Registry registry(testing::isolated_options({}));
  try {
    registry.load_file(file);
  } catch (const PluginLoadError& e) {
    // The file as found (a refused symlink) or as loaded (its target).
    EXPECT_TRUE(e.file == file.string() || e.file == fs::canonical(file).string()) << e.file;
    return e.reason;
  }
  return "";
}

TEST(PluginLoading, ManifestGarbageIsRefusedNamingTheFault) {
  const std::vector<std::pair<int, std::string>> cases = {
      {1, "has kind 99; allowed: 1 plant"},
      {2, "has an invalid name: it is empty"},
      {3, "has an invalid name: character 4 (code 27) is not printable ASCII"},
      {4, "a parameter name is invalid: character 3 (code 32) is not printable ASCII"},
      {5, "parameter 'gain' has bounds that contain no value"},
      {6, "is incomplete"},
      {7, "entries; at most 10000"},
      {9, "parameter 'init.kx' names the linear gain 'kx'; allowed: kp, ki, kd"},
  };
  for (const auto& [fault, needle] : cases) {
    SCOPED_TRACE(fault);
    const std::string reason = load_error(bad_manifest(fault));
    EXPECT_NE(reason.find(needle), std::string::npos) << reason;
  }
  EXPECT_EQ(load_error(bad_manifest(0)), "");  // the valid manifest of the family loads
}

TEST(PluginLoading, CreateReturningNullIsAnErrorNotACrash) {
  Registry registry(testing::isolated_options({}));
  registry.load_file(bad_manifest(0));
  const PluginRecord& record = registry.find(SIMTUNE_KIND_CONTROLLER, "bad_manifest.controller");
  Parameters params;
  SIMTUNE_EXPECT_THROWS_MESSAGE((void)registry.create<Controller>(record, params),
                                std::runtime_error, "returned no object");
}

TEST(PluginLoading, CrashingManifestCostsOnlyTheChildWhenProbed) {
  auto options = testing::isolated_options(
      {testing::plugin_dir("crashing_manifest").string(), testing::plugin_dir("faulty").string()});
  options.probe_in_child = true;
  Registry registry(options);
  registry.discover();
  ASSERT_EQ(registry.problems().size(), 1u);
  EXPECT_NE(registry.problems()[0].reason.find("crashed while it was being loaded"),
            std::string::npos)
      << registry.problems()[0].reason;
  EXPECT_NE(registry.find_any("fault.plant"), nullptr);
}

std::string study_spec(const testing::TempDir& tmp) {
  return tmp
      .write("study.yaml",
             "spec_version: 1\n"
             "name: loading\n"
             "plant: {plugin: fault.plant}\n"
             "controllers:\n"
             "  baseline: [{plugin: fault.controller, joints: all}]\n"
             "objective: {plugin: fault.objective}\n"
             "study:\n"
             "  - {stage: compare, controllers: [baseline]}\n")
      .string();
}

TEST(PluginLoading, RunIsolateSurvivesACrashingManifest) {
  testing::TempDir tmp;
  const std::string cmd = std::string(SIMTUNE_BINARY) + " --plugin-path " +
                          testing::plugin_dir("crashing_manifest").string() + " --plugin-path " +
                          testing::plugin_dir("faulty").string() + " run --isolate " +
                          study_spec(tmp) + " --no-traces --out " + (tmp.path() / "out").string();
  std::string out;
  EXPECT_EQ(testing::run_command(cmd, &out), 0) << out;
}

// Issue 23, item 5: a half-copied library in the plugin path raised SIGBUS inside dlopen for
// every command (rc 135, nothing printed). Its ELF headers are checked against its size first.
TEST(PluginLoading, TruncatedLibraryIsRefusedNamingTheFileWithoutACrash) {
  testing::TempDir tmp;
  const fs::path dir = tmp.path() / "plugins";
  fs::create_directory(dir);
  const std::string whole =
      testing::bytes_of(testing::plugin_dir("faulty") / "simtune_faulty_plugins.so");
  const fs::path half = dir / "simtune_half.so";
  std::ofstream(half, std::ios::binary) << whole.substr(0, whole.size() / 2);
  const std::string reason = load_error(half);
  EXPECT_NE(reason.find("refusing to load: it is truncated"), std::string::npos) << reason;
  std::ofstream(dir / "simtune_text.so") << "not a library\n";
  EXPECT_NE(load_error(dir / "simtune_text.so").find("not an ELF shared library"),
            std::string::npos);
  std::string out;
  for (const std::string& command : {std::string("plugins -v"), "check " + study_spec(tmp)}) {
    EXPECT_EQ(testing::run_command(std::string(SIMTUNE_BINARY) + " --plugin-path " + dir.string() +
                                       " --plugin-path " + testing::plugin_dir("faulty").string() +
                                       " " + command,
                                   &out),
              0)
        << command << ": " << out;
    if (command == "plugins -v") {
      EXPECT_NE(out.find(half.string() + ": refusing to load: it is truncated"), std::string::npos)
          << out;
    }
  }
}

// Issue 23, item 6: a create() returning a bad pointer crashed plugins, check, describe and
// bench. With --isolate the command runs in a child, and the crash is a message naming the
// plugin call.
TEST(PluginLoading, IsolateTurnsACrashInCreateIntoAMessageNamingThePlugin) {
  testing::TempDir tmp;
  const std::string spec =
      tmp.write("study.yaml",
                "spec_version: 1\n"
                "plant: {plugin: fault.plant}\n"
                "controllers:\n"
                "  baseline: [{plugin: bad_manifest.controller, joints: all}]\n"
                "objective: {plugin: fault.objective}\n"
                "study:\n"
                "  - {stage: compare, controllers: [baseline]}\n")
          .string();
  const std::string simtune = std::string(SIMTUNE_BINARY) + " --plugin-path " +
                              testing::plugin_dir("bad_pointer").string() + " --plugin-path " +
                              testing::plugin_dir("faulty").string() + " ";
  std::string out;
  EXPECT_EQ(testing::run_command(simtune + "check --isolate " + spec, &out), 1) << out;
  EXPECT_NE(out.find("simtune check was ended by signal"), std::string::npos) << out;
  EXPECT_NE(out.find("the last plugin call was plugin 'bad_manifest.controller'"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("create()"), std::string::npos) << out;
  // The other commands still work, isolated or not, as long as they build no such object.
  EXPECT_EQ(testing::run_command(simtune + "plugins --isolate", &out), 0) << out;
  EXPECT_NE(out.find("bad_manifest.controller"), std::string::npos) << out;
  EXPECT_EQ(testing::run_command(simtune + "describe --isolate bad_manifest.controller", &out), 0)
      << out;
}

TEST(PluginLoading, RelativePluginPathEntryIsRefused) {
  ::setenv("SIMTUNE_PLUGIN_PATH", (".:" + testing::plugin_dir("faulty").string()).c_str(), 1);
  RegistryOptions options;
  options.use_default_dirs = false;
  Registry registry(options);
  try {
    registry.discover();
    ADD_FAILURE() << "a relative SIMTUNE_PLUGIN_PATH entry was searched";
  } catch (const PluginLoadError& e) {
    EXPECT_NE(e.reason.find("entry '.' is a relative folder"), std::string::npos) << e.reason;
  }
  ::unsetenv("SIMTUNE_PLUGIN_PATH");
}

TEST(PluginLoading, SymlinkInAWorldWritableFolderIsRefused) {
  testing::TempDir tmp;
  const fs::path open_dir = tmp.path() / "open";
  fs::create_directory(open_dir);
  ::chmod(open_dir.c_str(), 0777);  // world-writable, not sticky: anyone may swap the link
  const fs::path link = open_dir / "simtune_linked.so";
  fs::create_symlink(testing::plugin_dir("faulty") / "simtune_faulty_plugins.so", link);
  const std::string reason = load_error(link);
  // Appended, not "'" + ...: GCC 12 warns falsely (-Wrestrict, GCC bug 105329) on the latter.
  std::string needle = "'";
  needle += open_dir.string();
  needle += "' is world-writable";
  EXPECT_NE(reason.find(needle), std::string::npos) << reason;
}

TEST(PluginLoading, UnknownPluginErrorNamesTheRefusedLibrary) {
  testing::TempDir tmp;
  const std::string spec_file = tmp.write("study.yaml",
                                          "spec_version: 1\n"
                                          "plant: {plugin: fault.plant}\n"
                                          "controllers:\n"
                                          "  baseline: [{plugin: absent.controller, joints: all}]\n"
                                          "objective: {plugin: fault.objective}\n"
                                          "study:\n"
                                          "  - {stage: compare, controllers: [baseline]}\n")
                                    .string();
  Registry registry(testing::isolated_options(
      {testing::plugin_dir("bad_manifest").string(), testing::plugin_dir("faulty").string()}));
  registry.discover();
  Spec spec = load_spec(spec_file);
  const auto e = testing::thrown<InputError>([&] { (void)validate_spec(spec, registry); },
                                             "unknown controller plugin 'absent\\.controller'");
  ASSERT_TRUE(e);
  const std::string what = e->what();
  EXPECT_NE(what.find("simtune_bad_manifest_1.so: manifest entry 0 has kind 99"), std::string::npos)
      << what;
}

}  // namespace
}  // namespace simtune
