#pragma once
// Shared helpers for the cross-cutting tests.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "plugin/registry.hpp"

namespace simtune::testing {

inline std::filesystem::path plugin_dir(const std::string& which) {
  return std::filesystem::path(TEST_PLUGIN_ROOT) / which;
}

inline RegistryOptions isolated_options(std::vector<std::string> dirs) {
  RegistryOptions o;
  o.plugin_paths = std::move(dirs);
  o.use_environment = false;
  o.use_default_dirs = false;
  return o;
}

// A registry with only the test plugins.
inline std::unique_ptr<Registry> test_registry() {
  auto r = std::make_unique<Registry>(isolated_options({plugin_dir("good").string()}));
  r->discover();
  return r;
}

#ifdef SIMTUNE_FIRST_PARTY_PLUGIN_DIR
// The test plugins and the project's own (for tests that need a real optimiser, e.g. gp_ei).
inline std::unique_ptr<Registry> test_and_first_party_registry() {
  auto r = std::make_unique<Registry>(
      isolated_options({plugin_dir("good").string(), SIMTUNE_FIRST_PARTY_PLUGIN_DIR}));
  r->discover();
  return r;
}
#endif

// A fresh temporary directory, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("simtune-test-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::ofstream(p) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

// Runs a command, returns its exit code and captures stdout+stderr.
inline int run_command(const std::string& cmd, std::string* output) {
  std::string full = cmd + " 2>&1";
  FILE* pipe = ::popen(full.c_str(), "r");
  if (!pipe) return -1;
  char buf[4096];
  std::string out;
  while (std::fgets(buf, sizeof buf, pipe)) out += buf;
  const int status = ::pclose(pipe);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace simtune::testing
