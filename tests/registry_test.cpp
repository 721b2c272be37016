// Plugin loading: a good plugin, a wrong ABI, a library without a manifest, a missing file and a
// duplicate name each give a clear, structured result.
#include "plugin/registry.hpp"

#include <sys/stat.h>

#include "expect_throws.hpp"
#include "test_support.hpp"

namespace simtune {
namespace {

using testing::isolated_options;
using testing::plugin_dir;

TEST(Registry, LoadsGoodPluginWithSchemaAndCreatesObjects) {
  auto registry = testing::test_registry();
  const auto& plant = registry->find(SIMTUNE_KIND_PLANT, "test.oscillator");
  EXPECT_EQ(plant.version, "1.0.0");
  EXPECT_NE(plant.library.find("simtune_test_plugins.so"), std::string::npos);
  ASSERT_NE(plant.schema.find("stiffness"), nullptr);
  EXPECT_EQ(plant.schema.find("stiffness")->unit, "N/m");
  EXPECT_TRUE(registry->problems().empty());
  Parameters p = complete(plant.schema, Parameters{});
  auto instance = registry->create<Plant>(plant, p);
  ASSERT_TRUE(instance);
  EXPECT_EQ(instance->info().channels.at(0).name, "x");
  EXPECT_DOUBLE_EQ(instance->info().control_period, 0.01);
}

TEST(Registry, RefusesWrongAbiBeforeReadingEntries) {
  Registry registry(isolated_options({}));
  const std::string expected = "built against simtune ABI " +
                               std::to_string(SIMTUNE_ABI_VERSION + 98) + ", this is ABI " +
                               std::to_string(SIMTUNE_ABI_VERSION) + ": rebuild the plugin";
  const auto e = testing::thrown<PluginLoadError>(
      [&] { registry.load_file(plugin_dir("wrong_abi") / "simtune_wrong_abi.so"); }, expected);
  ASSERT_TRUE(e);
  EXPECT_NE(e->reason.find(expected), std::string::npos) << e->reason;
  EXPECT_NE(e->file.find("simtune_wrong_abi.so"), std::string::npos);
  EXPECT_TRUE(registry.plugins().empty());
}

TEST(Registry, RefusesLibraryWithoutManifest) {
  Registry registry(isolated_options({}));
  const auto e = testing::thrown<PluginLoadError>(
      [&] { registry.load_file(plugin_dir("no_manifest") / "simtune_not_a_plugin.so"); },
      "not a simtune plugin");
  ASSERT_TRUE(e);
  EXPECT_NE(e->reason.find("not a simtune plugin"), std::string::npos) << e->reason;
  EXPECT_NE(e->reason.find("simtune_plugin_manifest"), std::string::npos) << e->reason;
}

TEST(Registry, MissingFileIsAClearError) {
  Registry registry(isolated_options({}));
  const auto e = testing::thrown<PluginLoadError>(
      [&] { registry.load_file("/nonexistent/simtune_nothing.so"); }, "does not exist");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->reason, "plugin file does not exist");
  EXPECT_EQ(e->file, "/nonexistent/simtune_nothing.so");
}

TEST(Registry, DuplicateNameNamesBothFiles) {
  Registry registry(
      isolated_options({plugin_dir("good").string(), plugin_dir("duplicate").string()}));
  const auto e = testing::thrown<PluginLoadError>(
      [&] { registry.discover(); }, "duplicate plant plugin name 'test\\.oscillator'");
  ASSERT_TRUE(e);
  EXPECT_NE(e->reason.find("simtune_test_plugins.so"), std::string::npos) << e->reason;
  EXPECT_NE(e->reason.find("simtune_duplicate.so"), std::string::npos) << e->reason;
}

TEST(Registry, UnknownNameListsWhatExistsAndLoadProblems) {
  Registry registry(
      isolated_options({plugin_dir("good").string(), plugin_dir("wrong_abi").string()}));
  registry.discover();
  ASSERT_EQ(registry.problems().size(), 1u);
  const auto e = testing::thrown<PluginLoadError>(
      [&] { (void)registry.find(SIMTUNE_KIND_CONTROLLER, "pdd"); }, "could not load");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->requested, "pdd");
  EXPECT_EQ(e->available, "test.pd, test.scaled_pd");
  EXPECT_NE(e->reason.find("ABI"), std::string::npos) << e->reason;
  SIMTUNE_EXPECT_THROWS_MESSAGE((void)registry.find(SIMTUNE_KIND_CONTROLLER, "test.oscillator"),
                                PluginLoadError, "is a plant plugin");
}

TEST(Registry, SearchOrderPutsFlagsBeforeEnvironment) {
  ::setenv("SIMTUNE_PLUGIN_PATH", "/env/a:/env/b", 1);
  RegistryOptions o;
  o.plugin_paths = {"/flag"};
  o.use_default_dirs = false;
  Registry registry(o);
  const auto dirs = registry.search_dirs();
  ::unsetenv("SIMTUNE_PLUGIN_PATH");
  ASSERT_EQ(dirs.size(), 3u);
  EXPECT_EQ(dirs[0].path, "/flag");
  EXPECT_EQ(dirs[0].origin, "--plugin-path");
  EXPECT_EQ(dirs[1].path, "/env/a");
  EXPECT_EQ(dirs[2].origin, "SIMTUNE_PLUGIN_PATH");
}

TEST(Registry, RefusesWorldWritablePluginUnlessAllowed) {
  testing::TempDir tmp;
  const auto copy = tmp.path() / "simtune_copy.so";
  std::filesystem::copy_file(plugin_dir("good") / "simtune_test_plugins.so", copy);
  ::chmod(copy.c_str(), 0777);
  Registry strict(isolated_options({}));
  SIMTUNE_EXPECT_THROWS_MESSAGE(strict.load_file(copy), PluginLoadError, "world-writable");
  auto lenient_options = isolated_options({});
  lenient_options.allow_unsafe = true;
  Registry lenient(lenient_options);
  EXPECT_NO_THROW(lenient.load_file(copy));
  EXPECT_NE(lenient.find_any("test.pd"), nullptr);
}

// Issue 23, item 12: plugin-path entries that are missing folders, files or symlink loops were
// called "missing" or not mentioned at all. Each is now a problem saying what it is.
TEST(Registry, PluginPathEntriesThatCannotBeSearchedAreProblemsSayingWhy) {
  testing::TempDir tmp;
  const auto file = tmp.write("not_a_folder", "x\n");
  const auto loop = tmp.path() / "loop";
  std::filesystem::create_symlink(loop, loop);
  const auto missing = tmp.path() / "missing";
  Registry registry(isolated_options(
      {file.string(), loop.string(), missing.string(), plugin_dir("good").string()}));
  registry.discover();
  EXPECT_NE(registry.find_any("test.pd"), nullptr);
  ASSERT_EQ(registry.problems().size(), 3u);
  const std::vector<std::pair<std::filesystem::path, std::string>> expected = {
      {file, "is not a folder"},
      {loop, "Too many levels of symbolic links"},
      {missing, "does not exist"}};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const std::string& reason = registry.problems()[i].reason;
    EXPECT_NE(reason.find("the plugin folder " + expected[i].first.string() + " (--plugin-path)"),
              std::string::npos)
        << reason;
    EXPECT_NE(reason.find(expected[i].second), std::string::npos) << reason;
  }
}

}  // namespace
}  // namespace simtune
