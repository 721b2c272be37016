#include "plugin/registry.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <cstdlib>
#include <sstream>

namespace simtune {

namespace fs = std::filesystem;

const char* kind_name(std::uint32_t kind) {
  switch (kind) {
    case SIMTUNE_KIND_PLANT:
      return "plant";
    case SIMTUNE_KIND_CONTROLLER:
      return "controller";
    case SIMTUNE_KIND_OBJECTIVE:
      return "objective";
    case SIMTUNE_KIND_OPTIMIZER:
      return "optimizer";
    case SIMTUNE_KIND_PROBLEM:
      return "problem";
    default:
      return "unknown";
  }
}

namespace {
std::string describe_load_error(const std::string& reason, const std::string& requested,
                                const std::string& file, const std::string& available) {
  std::string out = reason;
  if (!requested.empty()) out += "\n  requested: " + requested;
  if (!file.empty()) out += "\n  file tried: " + file;
  if (!available.empty()) out += "\n  available: " + available;
  return out;
}
}  // namespace

PluginLoadError::PluginLoadError(std::string reason_, std::string requested_, std::string file_,
                                 std::string available_)
    : std::runtime_error(describe_load_error(reason_, requested_, file_, available_)),
      reason(std::move(reason_)),
      requested(std::move(requested_)),
      file(std::move(file_)),
      available(std::move(available_)) {}
PluginLoadError::~PluginLoadError() = default;

Registry::Registry(RegistryOptions options) : options_(std::move(options)) {}
Registry::~Registry() {
  // Records hold pointers into the libraries: drop them first, libraries last.
  records_.clear();
}

std::vector<SearchDir> Registry::search_dirs() const {
  std::vector<SearchDir> dirs;
  for (const auto& p : options_.plugin_paths) dirs.push_back({fs::path(p), "--plugin-path"});
  if (options_.use_environment) {
    if (const char* env = std::getenv("SIMTUNE_PLUGIN_PATH")) {
      std::stringstream in(env);
      std::string part;
      while (std::getline(in, part, ':'))
        if (!part.empty()) dirs.push_back({fs::path(part), "SIMTUNE_PLUGIN_PATH"});
    }
  }
  if (options_.use_default_dirs) {
    // The binary's own tree: bin/../lib/simtune/plugins. In the build tree that is the build's
    // plugin folder; in an installed tree it is the install prefix's folder. Only one of the two
    // is searched, so an installed copy never shadows (or duplicates) the build tree's plugins.
    std::error_code ec;
    const fs::path exe = boost::dll::program_location().string();
    const fs::path build_dir = SIMTUNE_BUILD_PLUGIN_DIR;
    const fs::path beside = exe.parent_path().parent_path() / "lib" / "simtune" / "plugins";
    const fs::path install_dir = exe.parent_path().parent_path() / SIMTUNE_INSTALL_PLUGIN_SUBDIR;
    if (fs::exists(beside, ec) && fs::equivalent(beside, build_dir, ec)) {
      dirs.push_back({build_dir, "build tree"});
    } else if (fs::exists(install_dir, ec)) {
      dirs.push_back({install_dir, "install prefix"});
    } else if (fs::exists(build_dir, ec)) {
      dirs.push_back({build_dir, "build tree"});
    }
  }
  return dirs;
}

void Registry::check_file_safety(const fs::path& file) const {
  if (options_.allow_unsafe) return;
  for (const fs::path& p : {file, file.parent_path()}) {
    struct stat st {};
    if (::stat(p.c_str(), &st) != 0) continue;
    if (st.st_mode & S_IWOTH)
      throw PluginLoadError(
          "refusing to load: '" + p.string() +
              "' is world-writable (anyone could replace the code); fix its permissions "
              "(chmod o-w) or pass --allow-unsafe-plugins",
          "", file.string(), "");
    if (st.st_uid != ::getuid() && st.st_uid != 0)
      throw PluginLoadError("refusing to load: '" + p.string() + "' is owned by user id " +
                                std::to_string(st.st_uid) +
                                ", not by you or root; pass --allow-unsafe-plugins to accept it",
                            "", file.string(), "");
  }
}

void Registry::discover() {
  for (const auto& dir : search_dirs()) {
    std::error_code ec;
    if (!fs::is_directory(dir.path, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir.path, ec)) {
      const auto name = entry.path().filename().string();
      if (name.rfind("simtune_", 0) == 0 && entry.path().extension() == ".so")
        files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      try {
        load_file(f);
      } catch (const PluginLoadError& e) {
        if (e.reason.rfind("duplicate", 0) == 0) throw;
        problems_.push_back(e);
      }
    }
  }
}

void Registry::load_file(const fs::path& file_in) {
  std::error_code ec;
  if (!fs::exists(file_in, ec))
    throw PluginLoadError("plugin file does not exist", "", file_in.string(), "");
  const fs::path file = fs::canonical(file_in, ec);
  if (std::find(loaded_files_.begin(), loaded_files_.end(), file.string()) != loaded_files_.end())
    return;  // the same library reached through two search paths
  check_file_safety(file);

  auto lib = std::make_shared<boost::dll::shared_library>();
  try {
    lib->load(file.string(), boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
  } catch (const std::exception& e) {
    throw PluginLoadError(std::string("cannot load the shared library: ") + e.what(), "",
                          file.string(), "");
  }
  if (!lib->has(SIMTUNE_MANIFEST_SYMBOL))
    throw PluginLoadError(std::string("not a simtune plugin: the library has no '") +
                              SIMTUNE_MANIFEST_SYMBOL +
                              "' function (add SIMTUNE_PLUGIN_LIBRARY(\"name\") to one source)",
                          "", file.string(), "");
  auto manifest_fn = lib->get<const simtune_manifest_v1*()>(SIMTUNE_MANIFEST_SYMBOL);
  const simtune_manifest_v1* m = manifest_fn();
  if (m == nullptr)
    throw PluginLoadError("the plugin's manifest function returned null", "", file.string(), "");
  // The ABI fields come first and are read before anything else in the struct.
  if (m->abi_version != kAbiVersion)
    throw PluginLoadError("built against simtune ABI " + std::to_string(m->abi_version) +
                              ", this is ABI " + std::to_string(kAbiVersion) +
                              ": rebuild the plugin against this simtune",
                          "", file.string(), "");
  if (m->manifest_size != sizeof(simtune_manifest_v1) ||
      m->manifest_align != alignof(simtune_manifest_v1) ||
      m->entry_size != sizeof(simtune_entry_v1))
    throw PluginLoadError(
        "manifest layout mismatch (size " + std::to_string(m->manifest_size) + "/" +
            std::to_string(sizeof(simtune_manifest_v1)) + ", alignment " +
            std::to_string(m->manifest_align) + "/" + std::to_string(alignof(simtune_manifest_v1)) +
            ", entry size " + std::to_string(m->entry_size) + "/" +
            std::to_string(sizeof(simtune_entry_v1)) + "): rebuild the plugin against this simtune",
        "", file.string(), "");
  if (m->entry_count > 0 && m->entries == nullptr)
    throw PluginLoadError("manifest lists entries but gives no table", "", file.string(), "");

  std::vector<PluginRecord> fresh;
  for (std::uint32_t i = 0; i < m->entry_count; ++i) {
    const simtune_entry_v1& e = m->entries[i];
    if (e.name == nullptr || e.create == nullptr || e.destroy == nullptr || e.schema == nullptr)
      throw PluginLoadError("manifest entry " + std::to_string(i) + " is incomplete", "",
                            file.string(), "");
    PluginRecord r;
    r.kind = e.kind;
    r.name = e.name;
    r.version = e.version ? e.version : "";
    r.summary = e.summary ? e.summary : "";
    r.library = file.string();
    r.library_name = m->library_name ? m->library_name : "";
    r.entry = &e;
    try {
      e.schema(&r.schema);
    } catch (const std::exception& ex) {
      throw PluginLoadError(std::string("the schema of '") + r.name + "' threw: " + ex.what(),
                            r.name, file.string(), "");
    }
    for (const auto& other : records_) {
      if (other.kind == r.kind && other.name == r.name)
        throw PluginLoadError("duplicate " + std::string(kind_name(r.kind)) + " plugin name '" +
                                  r.name + "' in two files: " + other.library + " and " +
                                  r.library + "; remove one or change a search path",
                              r.name, r.library, other.library);
    }
    fresh.push_back(std::move(r));
  }
  libraries_.push_back(std::move(lib));
  loaded_files_.push_back(file.string());
  for (auto& r : fresh) records_.push_back(std::move(r));
}

const PluginRecord* Registry::find_any(const std::string& name) const {
  for (const auto& r : records_)
    if (r.name == name) return &r;
  return nullptr;
}

const PluginRecord& Registry::find(std::uint32_t kind, const std::string& name) const {
  for (const auto& r : records_)
    if (r.kind == kind && r.name == name) return r;
  std::string available;
  for (const auto& r : records_)
    if (r.kind == kind) available += (available.empty() ? "" : ", ") + r.name;
  if (available.empty()) available = "(no " + std::string(kind_name(kind)) + " plugins found)";
  std::string reason = "no " + std::string(kind_name(kind)) + " plugin named '" + name + "'";
  if (const auto* other = find_any(name))
    reason += " ('" + name + "' is a " + kind_name(other->kind) + " plugin)";
  std::string searched;
  for (const auto& d : search_dirs())
    searched += "\n    " + d.path.string() + " (" + d.origin + ")";
  if (!searched.empty()) reason += "\n  searched:" + searched;
  for (const auto& p : problems_) reason += "\n  could not load " + p.file + ": " + p.reason;
  throw PluginLoadError(reason, name, "", available);
}

}  // namespace simtune
