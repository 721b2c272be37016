#pragma once
// Plugin discovery and loading (internal to libsimtune and the CLI; plugins never see this).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "plugin/instance.hpp"
#include "simtune/parameters.hpp"
#include "simtune/plugin.hpp"

namespace boost::dll {
class shared_library;
}

namespace simtune {

SIMTUNE_API const char* kind_name(std::uint32_t kind);  // "plant", "controller", ...

// A structured load error: the reason, the requested name, the file tried, what exists instead.
class SIMTUNE_API PluginLoadError : public std::runtime_error {
 public:
  PluginLoadError(std::string reason, std::string requested, std::string file,
                  std::string available);
  ~PluginLoadError() override;
  std::string reason, requested, file, available;
};

struct PluginRecord {
  std::uint32_t kind = 0;
  std::string name;
  std::string version;
  std::string summary;
  std::string library;  // absolute path of the .so
  std::string library_name;
  Schema schema;
  const simtune_entry_v1* entry = nullptr;
};

struct SearchDir {
  std::filesystem::path path;
  std::string origin;  // "--plugin-path", "SIMTUNE_PLUGIN_PATH", "build tree", "install prefix"
};

struct RegistryOptions {
  std::vector<std::string> plugin_paths;  // --plugin-path, searched first
  bool use_environment = true;            // SIMTUNE_PLUGIN_PATH (colon-separated)
  bool use_default_dirs = true;           // build tree / install prefix next to the binary
  // When set, searched instead of the binary's tree (the study API's folder next to libsimtune,
  // for programs such as python3 that live outside simtune's tree).
  std::string own_plugin_dir;
  bool allow_unsafe = false;    // accept world-writable or foreign-owned plugin files
  bool probe_in_child = false;  // load each library in a child first (run --isolate)
};

// Why a name from a plugin's manifest cannot be used (empty, too long, not printable ASCII), or "".
SIMTUNE_API std::string plugin_name_problem(const char* name);
// Why a schema from a plugin cannot be used (unusable parameter names, empty bounds), or "".
SIMTUNE_API std::string schema_problem(const Schema& schema);

// A note of the plugin call in progress ("plugin 'pid' (FILE) create()"), kept in a buffer that
// a parent process can read after a crash: `simtune --isolate` runs a command in a child and names
// the plugin whose call ended it. No buffer set: nothing is noted.
SIMTUNE_API void set_plugin_call_buffer(char* buffer, std::size_t size) noexcept;
SIMTUNE_API void note_plugin_call(const std::string& plugin, const std::string& file,
                                  const char* call) noexcept;

// Why `dir` cannot be searched for plugins ("does not exist", "is not a folder", "Too many levels
// of symbolic links", ...), or "" when it is a folder.
SIMTUNE_API std::string search_dir_problem(const std::filesystem::path& dir);

class SIMTUNE_API Registry {
 public:
  explicit Registry(RegistryOptions options = {});
  ~Registry();
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;

  // Discovers and loads every plugin library in the search directories, in order. Libraries that
  // cannot be loaded are kept as problems (shown by `simtune plugins -v` and in lookup errors);
  // two plugins of one kind and name in different files is an error naming both files.
  void discover();
  // Loads one library file; throws PluginLoadError.
  void load_file(const std::filesystem::path& file);

  [[nodiscard]] std::vector<SearchDir> search_dirs() const;
  [[nodiscard]] const std::vector<PluginRecord>& plugins() const { return records_; }
  [[nodiscard]] const std::vector<PluginLoadError>& problems() const { return problems_; }

  // Finds a plugin by kind and name; throws PluginLoadError listing what exists.
  [[nodiscard]] const PluginRecord& find(std::uint32_t kind, const std::string& name) const;
  [[nodiscard]] const PluginRecord* find_any(const std::string& name) const;

  // Lines naming each library that was refused and why ("" when none): for lookup errors.
  [[nodiscard]] std::string refused_libraries() const;

  template <class T>
  [[nodiscard]] Instance<T> create(const PluginRecord& record, const Parameters& params) const {
    note_plugin_call(record.name, record.library, "create()");
    void* raw = record.entry->create(&params);
    if (raw == nullptr)
      throw std::runtime_error("plugin '" + record.name + "' (" + record.library +
                               ") returned no object from create()");
    return Instance<T>(static_cast<T*>(raw), PluginDeleter{record.entry->destroy});
  }

 private:
  void check_file_safety(const std::filesystem::path& file) const;
  void check_environment() const;  // throws on a relative SIMTUNE_PLUGIN_PATH entry
  void probe_in_child(const std::filesystem::path& file) const;
  RegistryOptions options_;
  std::vector<std::shared_ptr<boost::dll::shared_library>> libraries_;  // never unloaded early
  std::vector<PluginRecord> records_;
  std::vector<PluginLoadError> problems_;
  std::vector<std::string> loaded_files_;
};

}  // namespace simtune
