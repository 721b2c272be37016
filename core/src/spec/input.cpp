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
#include <string_view>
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

// Walks the parser's events (no document tree is built, aliases stay references), recording
// duplicate keys and excessive nesting.
class StructureCheck final : public YAML::EventHandler {
 public:
  StructureCheck(std::string file, std::vector<Diagnostic>& out)
      : file_(std::move(file)), out_(out) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { value(mark, "~"); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { value(mark, "*alias"); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string& text) override {
    value(mark, text);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    open(mark, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    open(mark, true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Frame {
    bool map = false;
    std::string path;
    bool expecting_key = true;  // maps: the next event is a key
    std::size_t index = 0;      // lists: the next item's index
    std::string key;            // maps: the key whose value comes next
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

  void open(const YAML::Mark& mark, bool map) {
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
    frames_.push_back(std::move(f));
  }

  void close() {
    if (!frames_.empty()) frames_.pop_back();
  }

  std::string file_;
  std::vector<Diagnostic>& out_;
  std::vector<Frame> frames_;
  bool too_deep_ = false;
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

namespace {

// The line and column (1-based) of a line whose first character is ',' (outside block scalars),
// or {0, 0}. yaml-cpp 0.7 (Debian 12) can loop forever on such a line (found by the spec, suite
// and scenario fuzzers), so it is refused before yaml-cpp sees the text; simtune's inputs never
// need one (a flow list continued on a new line puts the ',' at the end of the line before; a
// plain scalar continued on a line that starts with ',' must be quoted).
std::pair<int, int> comma_starting_a_line(const std::string& text) {
  int line_number = 0, flow_depth = 0;
  std::size_t block_scalar_indent = std::string::npos;  // inside a | or > scalar when set
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    ++line_number;
    // After a document marker ("--- , a") the rest of the line is read like a line of its own.
    const bool marker = line.substr(0, 3) == "---" || line.substr(0, 3) == "...";
    const std::size_t first = line.find_first_not_of(" \t\r", marker ? 3 : 0);
    if (first == std::string_view::npos) continue;
    if (block_scalar_indent != std::string::npos) {
      if (first > block_scalar_indent) continue;  // the scalar's own text
      block_scalar_indent = std::string::npos;
    }
    if (line[first] == ',') return {line_number, static_cast<int>(first) + 1};
    char quote = 0;
    std::size_t last = first;  // the last significant character (before a comment)
    for (std::size_t i = first; i < line.size(); ++i) {
      const char c = line[i];
      if (quote) {
        if (c == quote) quote = 0;
        continue;
      }
      if (c == '#' && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t')) break;
      if (c == '\'' || c == '"') quote = c;
      if (c == '[' || c == '{') ++flow_depth;
      if ((c == ']' || c == '}') && flow_depth > 0) --flow_depth;
      if (c != ' ' && c != '\t' && c != '\r') last = i;
    }
    // A block scalar header ("key: |", "- >-", "|2"): the more indented lines after it are text.
    std::size_t h = last;
    while (h > first && (line[h] == '-' || line[h] == '+' || (line[h] >= '0' && line[h] <= '9')))
      --h;
    if (flow_depth == 0 && (line[h] == '|' || line[h] == '>') && (h == first || line[h - 1] == ' '))
      block_scalar_indent = first;
  }
  return {0, 0};
}

}  // namespace

std::vector<Diagnostic> check_yaml_text(const std::string& text, const std::string& file) {
  std::vector<Diagnostic> out;
  if (const auto [line, column] = comma_starting_a_line(text); line > 0) {
    out.push_back({SourceMark{file, line, column}, "",
                   "a line cannot start with ',' (yaml-cpp may not return on it): end the line "
                   "before with the ',' instead, or quote the text if it is part of a string"});
    return out;
  }
  std::istringstream in(text);
  try {
    YAML::Parser parser(in);
    StructureCheck check(file, out);
    while (parser.HandleNextDocument(check)) {
    }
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
