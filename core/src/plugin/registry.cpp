#include "plugin/registry.hpp"

#include <elf.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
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
char* g_call_buffer = nullptr;
std::size_t g_call_buffer_size = 0;
}  // namespace

void set_plugin_call_buffer(char* buffer, std::size_t size) noexcept {
  g_call_buffer = buffer;
  g_call_buffer_size = size;
}

void note_plugin_call(const std::string& plugin, const std::string& file,
                      const char* call) noexcept {
  if (g_call_buffer == nullptr || g_call_buffer_size == 0) return;
  try {
    const std::string note = "plugin '" + plugin + "' (" + file + ") " + call;
    const std::size_t n = std::min(note.size(), g_call_buffer_size - 1);
    std::memcpy(g_call_buffer, note.data(), n);
    g_call_buffer[n] = '\0';
  } catch (...) {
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

namespace {

// Why `file` is not a complete ELF shared object of this machine's class, or "": every segment
// its program headers list, and the section header table, must lie inside the file. dlopen maps
// the segments; a half-copied library ends before them, and touching the missing pages raises
// SIGBUS inside dlopen, which no caller can catch.
template <class Ehdr, class Phdr>
std::string elf_problem(const std::string& bytes_head, std::ifstream& in, std::uint64_t size) {
  if (bytes_head.size() < sizeof(Ehdr)) return "it ends inside its ELF header";
  Ehdr h;
  std::memcpy(&h, bytes_head.data(), sizeof h);
  if (h.e_type != ET_DYN)
    return "it is an ELF file but not a shared library (type " + std::to_string(h.e_type) + ")";
  if (h.e_phentsize != sizeof(Phdr) || h.e_phnum == 0)
    return "its ELF header lists no usable program headers";
  const std::uint64_t ph_bytes = std::uint64_t{h.e_phnum} * sizeof(Phdr);
  const std::uint64_t ph_end = static_cast<std::uint64_t>(h.e_phoff) + ph_bytes;
  if (h.e_phoff > size || ph_bytes > size - h.e_phoff)
    return "it is truncated: its program headers end at byte " + std::to_string(ph_end) +
           " but the file has " + std::to_string(size) + " bytes";
  if (h.e_shnum > 0) {
    const std::uint64_t sh_bytes = std::uint64_t{h.e_shnum} * std::uint64_t{h.e_shentsize};
    const std::uint64_t sh_end = static_cast<std::uint64_t>(h.e_shoff) + sh_bytes;
    if (h.e_shoff > size || sh_bytes > size - h.e_shoff)
      return "it is truncated: its section headers end at byte " + std::to_string(sh_end) +
             " but the file has " + std::to_string(size) + " bytes (a half-copied library?)";
  }
  std::vector<Phdr> ph(h.e_phnum);
  in.seekg(static_cast<std::streamoff>(h.e_phoff));
  in.read(reinterpret_cast<char*>(ph.data()),
          static_cast<std::streamsize>(ph.size() * sizeof(Phdr)));
  if (!in) return "its program headers cannot be read";
  for (std::size_t i = 0; i < ph.size(); ++i) {
    const std::uint64_t offset = ph[i].p_offset, length = ph[i].p_filesz;
    // Compared without adding, so that no offset and length can wrap around past the check.
    if (length > 0 && (offset > size || length > size - offset))
      return "it is truncated: its segment " + std::to_string(i) + " (bytes " +
             std::to_string(offset) + " to " +
             (length > std::numeric_limits<std::uint64_t>::max() - offset
                  ? std::string("beyond 2^64")
                  : std::to_string(offset + length)) +
             ") ends beyond the file's " + std::to_string(size) + " bytes (a half-copied library?)";
  }
  return "";
}

std::string shared_object_problem(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::string("it cannot be opened: ") + std::strerror(errno);
  std::error_code ec;
  const std::uint64_t size = fs::file_size(file, ec);
  if (ec) return "its size cannot be read: " + ec.message();
  std::string head(sizeof(Elf64_Ehdr), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  in.clear();
  if (head.size() < EI_NIDENT || std::memcmp(head.data(), ELFMAG, SELFMAG) != 0)
    return "it is not an ELF shared library (no ELF header)";
  if (head[EI_CLASS] == ELFCLASS64) return elf_problem<Elf64_Ehdr, Elf64_Phdr>(head, in, size);
  if (head[EI_CLASS] == ELFCLASS32) return elf_problem<Elf32_Ehdr, Elf32_Phdr>(head, in, size);
  return "its ELF class " + std::to_string(static_cast<int>(head[EI_CLASS])) + " is unknown";
}

constexpr std::uint32_t kMaxEntries = 10000;
constexpr std::size_t kMaxNameLength = 200;

// Why `name` cannot name a plugin or a parameter, or "": names appear in specs, tables and file
// names, so they are printable ASCII without spaces.
std::string name_problem(const char* name) {
  const std::size_t length = std::strlen(name);
  if (length == 0) return "it is empty";
  if (length > kMaxNameLength) return "it is longer than 200 characters";
  for (std::size_t i = 0; i < length; ++i) {
    const auto c = static_cast<unsigned char>(name[i]);
    if (c <= 0x20 || c >= 0x7f)
      return "character " + std::to_string(i) + " (code " + std::to_string(c) +
             ") is not printable ASCII";
  }
  return "";
}

}  // namespace

std::string plugin_name_problem(const char* name) { return name_problem(name); }

std::string schema_problem(const Schema& schema) {
  for (const auto& p : schema.params()) {
    if (const std::string why = name_problem(p.name.c_str()); !why.empty())
      return "a parameter name is invalid: " + why;
    if ((p.min && std::isnan(*p.min)) || (p.max && std::isnan(*p.max)) ||
        (p.min && p.max && *p.min > *p.max))
      return "parameter '" + p.name + "' has bounds that contain no value";
    if (p.type == ParamType::kEnum && p.allowed.empty())
      return "choice parameter '" + p.name + "' allows no value";
    for (const std::string* gain : {&p.relative_to, &p.seeded_by})
      if (!gain->empty() && *gain != "kp" && *gain != "ki" && *gain != "kd")
        return "parameter '" + p.name + "' names the linear gain '" + *gain +
               "'; allowed: kp, ki, kd";
  }
  return "";
}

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
      while (std::getline(in, part, ':')) {
        if (part.empty()) continue;
        // A relative entry would depend on the current folder ("." runs whatever library the
        // current folder holds): refused, see check_environment().
        if (fs::path(part).is_relative()) continue;
        dirs.push_back({fs::path(part), "SIMTUNE_PLUGIN_PATH"});
      }
    }
  }
  if (!options_.own_plugin_dir.empty()) {
    dirs.push_back({fs::path(options_.own_plugin_dir), "next to libsimtune"});
  } else if (options_.use_default_dirs) {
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

namespace {

// Why `p` (one component of a plugin's path) lets someone else replace the code, or "".
std::string unsafe_component(const fs::path& p) {
  struct stat st {};
  if (::lstat(p.c_str(), &st) != 0) return "";
  if (S_ISLNK(st.st_mode)) {
    // A symlink's own mode means nothing; who owns it does (only its owner can re-point it).
  } else if ((st.st_mode & S_IWOTH) && !(S_ISDIR(st.st_mode) && (st.st_mode & S_ISVTX))) {
    // A sticky world-writable folder (/tmp) lets nobody replace what they do not own; the next
    // component's owner is checked next.
    return "'" + p.string() +
           "' is world-writable (anyone could replace the code); fix its permissions (chmod o-w) "
           "or pass --allow-unsafe-plugins";
  }
  if (st.st_uid != ::getuid() && st.st_uid != 0)
    return "'" + p.string() + "' is owned by user id " + std::to_string(st.st_uid) +
           ", not by you or root; pass --allow-unsafe-plugins to accept it";
  return "";
}

// Every folder from the root down to `path`, and `path` itself.
std::vector<fs::path> chain_of(const fs::path& path) {
  std::vector<fs::path> out;
  fs::path prefix;
  for (const auto& part : path) {
    prefix /= part;
    out.push_back(prefix);
  }
  return out;
}

}  // namespace

void Registry::check_file_safety(const fs::path& file) const {
  if (options_.allow_unsafe) return;
  std::error_code ec;
  // The path as found (through any symlinks) and the file it resolves to: every component of
  // both, so a symlink in a world-writable folder, or a link to such a place, is refused.
  const fs::path as_found = fs::absolute(file, ec).lexically_normal();
  const fs::path resolved = fs::canonical(file, ec);
  std::vector<fs::path> components = chain_of(as_found);
  if (!ec)
    for (const auto& p : chain_of(resolved)) components.push_back(p);
  for (const auto& p : components) {
    const std::string why = unsafe_component(p);
    if (!why.empty()) throw PluginLoadError("refusing to load: " + why, "", file.string(), "");
  }
}

void Registry::check_environment() const {
  if (!options_.use_environment) return;
  const char* env = std::getenv("SIMTUNE_PLUGIN_PATH");
  if (env == nullptr) return;
  std::stringstream in(env);
  std::string part;
  while (std::getline(in, part, ':')) {
    if (!part.empty() && fs::path(part).is_relative())
      throw PluginLoadError("SIMTUNE_PLUGIN_PATH entry '" + part +
                                "' is a relative folder; it would load whatever the current "
                                "folder holds. Give absolute folders (e.g. \"$PWD/" +
                                part + "\") or use --plugin-path",
                            "", "", "");
  }
}

std::string search_dir_problem(const fs::path& dir) {
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) return ec.message();
  if (!fs::exists(st)) {
    if (fs::is_symlink(fs::symlink_status(dir, ec))) return "a symlink to nothing (dangling)";
    return "does not exist";
  }
  if (!fs::is_directory(st)) return "is not a folder";
  return "";
}

void Registry::discover() {
  check_environment();
  for (const auto& dir : search_dirs()) {
    std::error_code ec;
    if (const std::string why = search_dir_problem(dir.path); !why.empty()) {
      // A folder the user named (--plugin-path, SIMTUNE_PLUGIN_PATH) that cannot be searched is
      // a problem shown with the others; the default folders may be absent.
      if (dir.origin == "--plugin-path" || dir.origin == "SIMTUNE_PLUGIN_PATH")
        problems_.emplace_back("the plugin folder " + dir.path.string() + " (" + dir.origin +
                                   ") cannot be searched: it " + why,
                               "", dir.path.string(), "");
      continue;
    }
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir.path, ec)) {
      const auto name = entry.path().filename().string();
      if (name.rfind("simtune_", 0) == 0 && entry.path().extension() == ".so")
        files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      try {
        if (options_.probe_in_child) probe_in_child(f);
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
    return;                    // the same library reached through two search paths
  check_file_safety(file_in);  // the path as found, symlinks included, and what it resolves to

  if (const std::string why = shared_object_problem(file); !why.empty())
    throw PluginLoadError("refusing to load: " + why, "", file.string(), "");
  note_plugin_call(file.filename().string(), file.string(), "loading (dlopen)");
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
  note_plugin_call(file.filename().string(), file.string(), "manifest (while loading)");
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
  if (m->entry_count > kMaxEntries)
    throw PluginLoadError("manifest lists " + std::to_string(m->entry_count) +
                              " entries; at most " + std::to_string(kMaxEntries) +
                              " are accepted (a garbage manifest?)",
                          "", file.string(), "");

  std::vector<PluginRecord> fresh;
  for (std::uint32_t i = 0; i < m->entry_count; ++i) {
    const simtune_entry_v1& e = m->entries[i];
    const std::string entry = "manifest entry " + std::to_string(i);
    if (e.name == nullptr || e.create == nullptr || e.destroy == nullptr || e.schema == nullptr)
      throw PluginLoadError(entry + " is incomplete (a null name, schema, create or destroy)", "",
                            file.string(), "");
    if (e.kind < SIMTUNE_KIND_PLANT || e.kind > SIMTUNE_KIND_PROBLEM)
      throw PluginLoadError(entry + " has kind " + std::to_string(e.kind) +
                                "; allowed: 1 plant, 2 controller, 3 objective, 4 optimizer, "
                                "5 problem",
                            "", file.string(), "");
    if (const std::string why = plugin_name_problem(e.name); !why.empty())
      throw PluginLoadError(entry + " has an invalid name: " + why, "", file.string(), "");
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
    if (const std::string why = schema_problem(r.schema); !why.empty())
      throw PluginLoadError("the schema of '" + r.name + "' is invalid: " + why, r.name,
                            file.string(), "");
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

void Registry::probe_in_child(const fs::path& file) const {
  // Load the library in a child first: a manifest or schema function that crashes ends only the
  // child, and the library is refused instead of taking the process down (`run --isolate`).
  const pid_t pid = ::fork();
  if (pid < 0) return;  // no child: load in-process as without isolation
  if (pid == 0) {
    try {
      Registry probe(options_);
      probe.load_file(file);
    } catch (...) {
      // A refusal: the parent loads the file again and records the reason.
    }
    ::_exit(0);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status))
    throw PluginLoadError(std::string("refusing to load: the library crashed while it was being "
                                      "loaded and checked in a child process (signal ") +
                              std::to_string(WTERMSIG(status)) + ", " +
                              ::strsignal(WTERMSIG(status)) + ")",
                          "", file.string(), "");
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
  reason += refused_libraries();
  throw PluginLoadError(reason, name, "", available);
}

std::string Registry::refused_libraries() const {
  std::string out;
  for (const auto& p : problems_) out += "\n  could not load " + p.file + ": " + p.reason;
  return out;
}

}  // namespace simtune
