#include "simtune/input.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/anchor.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/emitterstyle.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <utility>

namespace simtune {

namespace {

constexpr std::uint64_t kDefaultMaxInputBytes = 16ull << 20;

[[noreturn]] void refuse(const std::string& path, const std::string& message) {
  throw InputError({{SourceMark{path, 0, 0}, "", message}});
}

std::string kind_of(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Closes a file descriptor on every path out of read_input_file().
struct Descriptor {
  int fd;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

// Key paths as the spec reader writes them: "a.b", "a[2].c".
std::string child_path(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// Thrown from the event handler when yaml-cpp starts a document where the previous one started.
struct ParserMadeNoProgress {
  YAML::Mark mark;
};

// Walks the parser's events (no document tree is built, aliases stay references), recording
// duplicate keys and excessive nesting, and stops the parser when it makes no progress.
class StructureCheck final : public YAML::EventHandler {
 public:
  StructureCheck(std::string file, std::vector<Diagnostic>& out)
      : file_(std::move(file)), out_(out) {}

  // yaml-cpp 0.7 (Debian 12) does not consume a token its document parser cannot place (a ','
  // outside a flow collection, after a stray NUL or a quoted scalar, ...): it returns an empty
  // document and starts the next one on the same token, forever (fixed upstream by yaml-cpp
  // PR #1319; all three YAML fuzzers found such texts). A document that starts where the
  // previous one started is that loop; the text cannot be read on from there.
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (documents_++ > 0 && mark.pos == last_document_pos_) throw ParserMadeNoProgress{mark};
    last_document_pos_ = mark.pos;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { value(mark, "~"); }
  // An alias inside the very map or list its anchor names makes the document a cycle: yaml-cpp
  // builds it as a node that contains itself, and any walk of it (the loaders flatten nested maps)
  // never ends (found by the spec fuzzer: `a: &x {b: *x}`, a stack overflow).
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    for (const Frame& f : frames_) {
      if (anchor != YAML::NullAnchor && f.anchor == anchor) {
        out_.push_back({mark_of(mark), f.path,
                        "this alias refers to the map or list it is part of (its anchor is at "
                        "line " +
                            std::to_string(f.line) +
                            "), which would make it contain itself; copy the values instead"});
        break;
      }
    }
    value(mark, "*alias");
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string& text) override {
    value(mark, text);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, false, anchor);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(mark, true, anchor);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Frame {
    bool map = false;
    std::string path;
    YAML::anchor_t anchor = YAML::NullAnchor;  // the anchor this collection defines, if any
    int line = 0;                              // where it starts (1-based)
    bool expecting_key = true;                 // maps: the next event is a key
    std::size_t index = 0;                     // lists: the next item's index
    std::string key;                           // maps: the key whose value comes next
    std::map<std::string, int> first_line;
  };

  SourceMark mark_of(const YAML::Mark& m) const { return {file_, m.line + 1, m.column + 1}; }

  // The key path of the node that starts now, and advances the parent frame.
  std::string path_of_next(const YAML::Mark& mark, const std::string* scalar_key) {
    if (frames_.empty()) return "";
    Frame& f = frames_.back();
    if (!f.map) return f.path + "[" + std::to_string(f.index++) + "]";
    if (f.expecting_key) {
      f.expecting_key = false;
      f.key = scalar_key ? *scalar_key : std::string("<complex key>");
      if (scalar_key) {
        const auto [it, inserted] = f.first_line.emplace(*scalar_key, mark.line + 1);
        if (!inserted)
          out_.push_back({mark_of(mark), child_path(f.path, *scalar_key),
                          "key '" + *scalar_key + "' given twice in one map: first at line " +
                              std::to_string(it->second) + ", again at line " +
                              std::to_string(mark.line + 1) + "; remove one"});
      }
      return "";  // a key is not a value with a path of its own
    }
    f.expecting_key = true;
    return child_path(f.path, f.key);
  }

  void value(const YAML::Mark& mark, const std::string& text) { path_of_next(mark, &text); }

  void open(const YAML::Mark& mark, bool map, YAML::anchor_t anchor) {
    const bool is_key = !frames_.empty() && frames_.back().map && frames_.back().expecting_key;
    std::string path = path_of_next(mark, nullptr);
    if (is_key) path = frames_.back().path + ".<complex key>";
    if (static_cast<int>(frames_.size()) >= kMaxYamlNesting && !too_deep_) {
      too_deep_ = true;
      out_.push_back({mark_of(mark), path,
                      "nesting deeper than " + std::to_string(kMaxYamlNesting) +
                          " levels of maps and lists; simtune inputs need far fewer"});
    }
    Frame f;
    f.map = map;
    f.path = std::move(path);
    f.anchor = anchor;
    f.line = static_cast<int>(mark.line) + 1;
    frames_.push_back(std::move(f));
  }

  void close() {
    if (!frames_.empty()) frames_.pop_back();
  }

  std::string file_;
  std::vector<Diagnostic>& out_;
  std::vector<Frame> frames_;
  bool too_deep_ = false;
  long documents_ = 0;
  int last_document_pos_ = -1;
};

}  // namespace

std::uint64_t max_input_bytes() {
  const char* env = std::getenv("SIMTUNE_MAX_INPUT_BYTES");
  if (!env || !*env) return kDefaultMaxInputBytes;
  const std::string text = env;
  std::size_t used = 0;
  unsigned long long value = 0;
  try {
    value = std::stoull(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  std::uint64_t scale = 1;
  if (used > 0 && used + 1 == text.size()) {
    const char unit = text.back();
    scale = unit == 'K' ? 1ull << 10 : unit == 'M' ? 1ull << 20 : unit == 'G' ? 1ull << 30 : 0;
    if (scale) ++used;
  }
  if (used == 0 || used != text.size() || value == 0 || text.front() == '-')
    throw InputError({{SourceMark{}, "SIMTUNE_MAX_INPUT_BYTES",
                       "expected a positive number of bytes, optionally with K, M or G (e.g. "
                       "64M), found '" +
                           text + "'"}});
  return static_cast<std::uint64_t>(value) * scale;
}

std::string read_input_file(const std::string& path, const std::string& what) {
  const std::uint64_t limit = max_input_bytes();
  // O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then refuses it unread.
  Descriptor d{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (d.fd < 0) refuse(path, "cannot open the " + what + " file: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(d.fd, &st) != 0)
    refuse(path, "cannot inspect the " + what + " file: " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    refuse(path, "the " + what + " file is " + kind_of(st.st_mode) +
                     "; simtune reads its inputs only from regular files");
  const auto too_large = [&](std::uint64_t size) {
    refuse(path, "the " + what + " file has " + std::to_string(size) +
                     " bytes, more than the limit of " + std::to_string(limit) +
                     " bytes (set SIMTUNE_MAX_INPUT_BYTES to read larger inputs)");
  };
  if (static_cast<std::uint64_t>(st.st_size) > limit) too_large(st.st_size);
  std::string text;
  text.reserve(static_cast<std::size_t>(st.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(d.fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      refuse(path, "cannot read the " + what + " file: " + std::strerror(errno));
    }
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    if (text.size() > limit) too_large(text.size());  // it grew while being read
  }
  return text;
}

std::vector<Diagnostic> check_yaml_text(const std::string& text, const std::string& file) {
  std::vector<Diagnostic> out;
  std::istringstream in(text);
  try {
    YAML::Parser parser(in);
    StructureCheck check(file, out);
    while (parser.HandleNextDocument(check)) {
    }
  } catch (const ParserMadeNoProgress& stuck) {
    out.push_back({SourceMark{file, stuck.mark.line + 1, stuck.mark.column + 1}, "",
                   "not valid YAML: the parser cannot read on from here (often a ',' outside "
                   "[ ] or { }, or a stray character after a value); quote the text if it is "
                   "part of a string"});
  } catch (const YAML::DeepRecursion& e) {
    if (out.empty() || out.back().message.rfind("nesting deeper", 0) != 0)
      out.push_back({SourceMark{file, e.mark.line + 1, e.mark.column + 1}, "",
                     "nesting deeper than " + std::to_string(kMaxYamlNesting) +
                         " levels of maps and lists; simtune inputs need far fewer"});
  } catch (const YAML::Exception& e) {
    out.push_back(
        {SourceMark{file, e.mark.line + 1, e.mark.column + 1}, "", "not valid YAML: " + e.msg});
  }
  return out;
}

std::string read_yaml_input(const std::string& path, const std::string& what) {
  std::string text = read_input_file(path, what);
  auto problems = check_yaml_text(text, path);
  if (!problems.empty()) throw InputError(std::move(problems));
  return text;
}

}  // namespace simtune
