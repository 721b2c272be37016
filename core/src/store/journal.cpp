#include "store/journal.hpp"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "params/params_json.hpp"
#include "plugin/registry.hpp"
#include "simtune/error.hpp"
#include "spec/spec.hpp"

namespace simtune {

namespace fs = std::filesystem;

namespace {
constexpr const char* kFormat = "simtune-journal";
// 2: the meta table records the input fingerprints ("inputs").
constexpr const char* kFormatVersion = "2";

[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  throw RuntimeFailure("journal " + file.string() + ": " + what);
}

// A prepared statement that finalises itself.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql, const fs::path& file) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK)
      fail(file, std::string("cannot prepare statement: ") + sqlite3_errmsg(db));
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() { return stmt_; }
  void text(int i, const std::string& s) {
    sqlite3_bind_text(stmt_, i, s.c_str(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
  }
  void integer(int i, std::int64_t v) { sqlite3_bind_int64(stmt_, i, v); }
  void real(int i, double v) { sqlite3_bind_double(stmt_, i, v); }
  std::string column_text(int i) {
    const auto* p = sqlite3_column_text(stmt_, i);
    return p ? reinterpret_cast<const char*>(p) : "";
  }

 private:
  sqlite3_stmt* stmt_ = nullptr;
};

// SQLite's message, and the reason behind an I/O error: "disk I/O error" alone hides a full disk
// or a file-size limit. SQLite keeps the system's errno for some failures only (a short write,
// which is what a file-size limit gives, leaves it 0), so the limit and the free space are looked
// at too.
std::string db_error(sqlite3* db, const fs::path& file) {
  std::string out = sqlite3_errmsg(db);
  const int code = sqlite3_extended_errcode(db) & 0xff;
  if (code != SQLITE_IOERR && code != SQLITE_FULL && code != SQLITE_CANTOPEN) return out;
  if (const int sys = sqlite3_system_errno(db); sys != 0)
    return out + " (" + std::strerror(sys) + ")";
  rlimit limit{};
  if (::getrlimit(RLIMIT_FSIZE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    std::error_code ec;
    for (const char* suffix : {"", "-wal", "-journal"}) {
      const auto size = fs::file_size(file.string() + suffix, ec);
      if (!ec && size + 65536 >= limit.rlim_cur)
        return out + " (File too large: " + file.filename().string() + suffix +
               " reached the process's file-size limit of " + std::to_string(limit.rlim_cur) +
               " bytes, ulimit -f)";
    }
  }
  struct statvfs disk {};
  if (::statvfs(file.parent_path().c_str(), &disk) == 0 &&
      static_cast<std::uint64_t>(disk.f_bavail) * disk.f_frsize < (1u << 20))
    return out + " (No space left on device: " + file.parent_path().string() + " is full)";
  return out;
}

sqlite3* open_db(const fs::path& file, int flags) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(file.c_str(), &db, flags, nullptr) != SQLITE_OK) {
    std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    fail(file, "cannot open: " + msg);
  }
  sqlite3_busy_timeout(db, 5000);
  return db;
}

// A JSON column of a row; a value that does not parse (a corrupted journal) is refused naming
// the file, the column and the row, instead of surfacing later as a raw JSON exception.
nlohmann::json parse_column(Statement& s, int column, const char* name, const fs::path& file) {
  nlohmann::json value = nlohmann::json::parse(s.column_text(column), nullptr, false);
  if (value.is_discarded())
    fail(file, std::string("is corrupted: the ") + name + " of a recorded trial (stage " +
                   std::to_string(sqlite3_column_int64(s.get(), 0)) + ", trial " +
                   std::to_string(sqlite3_column_int64(s.get(), 2)) +
                   ") is not valid JSON; refusing to use it (start a new run)");
  return value;
}

TrialRecord read_trial(Statement& s, const fs::path& file) {
  TrialRecord r;
  r.stage_index = sqlite3_column_int64(s.get(), 0);
  r.stage = s.column_text(1);
  r.trial = sqlite3_column_int64(s.get(), 2);
  r.joint = s.column_text(3);
  r.controller_set = s.column_text(4);
  r.case_name = s.column_text(5);
  r.parameters = parse_column(s, 6, "parameters", file);
  r.ok = sqlite3_column_int64(s.get(), 7) != 0;
  r.cost = sqlite3_column_double(s.get(), 8);
  const std::string reason = s.column_text(9);
  const auto typed = failure_reason_from_string(reason);
  if (!typed)
    fail(file, "is corrupted: a recorded trial (stage " + std::to_string(r.stage_index) +
                   ", trial " + std::to_string(r.trial) + ") has the failure reason '" + reason +
                   "', which this simtune does not know; refusing to use it (start a new run)");
  r.reason = *typed;
  r.message = s.column_text(10);
  r.metrics = parse_column(s, 11, "metrics", file);
  r.wall_seconds = sqlite3_column_double(s.get(), 12);
  return r;
}

constexpr const char* kTrialColumns =
    "stage_index, stage, trial, joint, controller_set, case_name, parameters, ok, cost, reason, "
    "message, metrics, wall_seconds";
// Refuses to resume when a recorded input differs from today's: a file or plugin library that
// changed, one the run did not use, one it used that the spec no longer names.
void check_inputs(const fs::path& file, const nlohmann::json& recorded,
                  const nlohmann::json& current) {
  if (!recorded.is_object())
    fail(file, "is corrupted: its record of the input files is not valid JSON");
  const auto describe = [](const std::string& label, const nlohmann::json& v) {
    if (!v.is_object() || !v.contains("file")) return label + " (" + v.value("plugin", "?") + ")";
    return label + " (" + v.value("file", std::string("?")) + ")";
  };
  for (const auto& [label, now] : current.items()) {
    if (!recorded.contains(label))
      fail(file, "was written by a run that did not use " + describe(label, now) +
                     "; resume with the spec the run started with, or start a new run");
    const auto& then = recorded[label];
    if (!then.is_object())
      fail(file, "is corrupted: its record of " + label + " is not a JSON object");
    if (then != now) {
      std::string what =
          !now.contains("file")
              ? "has other parameters than when the run started"
              : (then.value("file", std::string()) != now.value("file", std::string())
                     ? "now names another file (the run used " +
                           then.value("file", std::string("?")) + ")"
                     : "changed since the run started");
      fail(file, describe(label, now) + " " + what +
                     "; the recorded trials came from the old one and would not match new "
                     "ones. Restore it, or start a new run (without --resume or with another "
                     "--out)");
    }
  }
  for (const auto& [label, then] : recorded.items())
    if (!current.contains(label))
      fail(file, "was written by a run that also used " + describe(label, then) +
                     ", which this spec no longer names; resume with the spec the run started "
                     "with, or start a new run");
}

std::string file_hash(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "unreadable";
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return fnv1a_hex(bytes.str());
}

}  // namespace

nlohmann::json input_fingerprints(const std::vector<InputComponent>& components) {
  nlohmann::json out = nlohmann::json::object();
  for (const InputComponent& c : components) {
    if (c.record == nullptr || c.params == nullptr) continue;
    const PluginRecord& r = *c.record;
    out["plugin " + r.name] = {
        {"file", r.library}, {"version", r.version}, {"hash", file_hash(r.library)}};
    // The component's values, whatever file they came from (the spec, a suite, a run folder's
    // summary.json): a changed gain or case override decides the trials as much as a file does.
    out[c.key_path] = {{"plugin", r.name}, {"parameters", fnv1a_hex(to_json(*c.params).dump())}};
    for (const auto& [name, entry] : c.params->entries()) {
      const ParamSpec* p = r.schema.find(name);
      if (p == nullptr || p->type != ParamType::kPath) continue;
      const auto* value = std::get_if<std::string>(&entry.value);
      if (value == nullptr || value->empty()) continue;
      out[c.key_path + "." + name] = {{"file", *value}, {"hash", file_hash(*value)}};
    }
  }
  return out;
}

RunFolderLock::RunFolderLock(const fs::path& dir) {
  const fs::path file = dir / ".simtune.lock";
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw RuntimeFailure("cannot open the run folder's lock " + file.string() + ": " +
                         std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK)
      throw RuntimeFailure("another simtune process is writing into " + dir.string() +
                           " (it holds " + file.string() +
                           "); wait for it to finish, or use another --out folder");
    throw RuntimeFailure("cannot lock " + file.string() + ": " + std::strerror(error));
  }
}

RunFolderLock::~RunFolderLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

Journal::Journal(fs::path file, sqlite3* db) : file_(std::move(file)), db_(db) {}
Journal::Journal(Journal&& other) noexcept : file_(std::move(other.file_)), db_(other.db_) {
  other.db_ = nullptr;
}
Journal::~Journal() {
  if (db_) sqlite3_close(db_);
}

void Journal::remove_files() noexcept {
  std::lock_guard lock(mutex_);
  if (db_) sqlite3_close(db_);
  db_ = nullptr;
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"})
    std::filesystem::remove(file_.string() + suffix, ec);
}

void Journal::exec(const std::string& sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    const std::string detail = db_error(db_, file_);
    if (detail != msg && detail.rfind(msg, 0) == 0) msg = detail;
    fail(file_, msg);
  }
}

Journal Journal::create(const fs::path& file, const std::string& spec_hash, std::uint64_t seed,
                        const std::string& kind, const nlohmann::json& inputs) {
  std::error_code ec;
  if (fs::exists(file, ec))
    fail(file,
         "already exists; continue that run with --resume or choose another --out folder "
         "(an existing journal is never overwritten)");
  // Built under a temporary name and renamed into place once complete, so that a run killed while
  // creating its journal leaves either no journal or a complete one, never a half-made file that
  // --resume would have to refuse as foreign.
  const fs::path partial = file.string() + ".partial";
  for (const char* suffix : {"", "-journal", "-wal", "-shm"})
    fs::remove(partial.string() + suffix, ec);
  {
    Journal j(partial, open_db(partial, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE));
    j.exec(
        "BEGIN;"
        "CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);"
        "CREATE TABLE trials(id INTEGER PRIMARY KEY, stage_index INTEGER NOT NULL, stage TEXT NOT "
        "NULL, trial INTEGER NOT NULL, joint TEXT NOT NULL, controller_set TEXT NOT NULL, "
        "case_name TEXT NOT NULL, parameters TEXT NOT NULL, ok INTEGER NOT NULL, cost REAL, reason "
        "TEXT NOT NULL, message TEXT NOT NULL, metrics TEXT NOT NULL, wall_seconds REAL NOT NULL, "
        "UNIQUE(stage_index, joint, trial, case_name, controller_set));"
        "CREATE TABLE calibrations(stage_index INTEGER NOT NULL, controller_set TEXT NOT NULL, "
        "entry INTEGER NOT NULL, result TEXT NOT NULL, PRIMARY KEY(stage_index, controller_set, "
        "entry));");
    {
      Statement s(j.db_, "INSERT INTO meta(key, value) VALUES (?, ?)", partial);
      const std::pair<std::string, std::string> meta[] = {
          {"format", kFormat},      {"format_version", kFormatVersion},
          {"spec_hash", spec_hash}, {"seed", std::to_string(seed)},
          {"kind", kind},           {"inputs", inputs.dump()}};
      for (const auto& [k, v] : meta) {
        sqlite3_reset(s.get());
        s.text(1, k);
        s.text(2, v);
        if (sqlite3_step(s.get()) != SQLITE_DONE) fail(partial, db_error(j.db_, partial));
      }
    }
    j.exec("COMMIT;");
  }  // closed: everything is in the one file
  fs::rename(partial, file, ec);
  if (ec) fail(file, "cannot move the new journal into place: " + ec.message());
  Journal j(file, open_db(file, SQLITE_OPEN_READWRITE));
  j.exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
  return j;
}

Journal Journal::resume(const fs::path& file, const std::string& spec_hash, std::uint64_t seed,
                        const std::string& kind, const nlohmann::json& inputs) {
  std::error_code ec;
  if (!fs::exists(file, ec))
    fail(file, "does not exist; nothing to resume (start without --resume)");
  // SQLite opens a read-only file and only fails at the first read, with a message that would
  // make the journal look foreign: say what it is.
  for (const fs::path& p : {file, file.parent_path()})
    if (::access(p.c_str(), W_OK) != 0)
      fail(file, "cannot be resumed: '" + p.string() + "' is not writable (" +
                     std::strerror(errno) +
                     "); --resume writes into the run folder: make it writable or copy the run");
  Journal j(file, open_db(file, SQLITE_OPEN_READWRITE));
  std::map<std::string, std::string> meta;
  {
    sqlite3_stmt* raw = nullptr;
    if (sqlite3_prepare_v2(j.db_, "SELECT key, value FROM meta", -1, &raw, nullptr) != SQLITE_OK) {
      std::string msg = sqlite3_errmsg(j.db_);
      sqlite3_finalize(raw);
      fail(file, "is not a simtune journal (" + msg + "); refusing to use or modify it");
    }
    while (sqlite3_step(raw) == SQLITE_ROW) {
      const auto* k = sqlite3_column_text(raw, 0);
      const auto* v = sqlite3_column_text(raw, 1);
      if (k && v) meta[reinterpret_cast<const char*>(k)] = reinterpret_cast<const char*>(v);
    }
    sqlite3_finalize(raw);
  }
  if (meta["format"] != kFormat)
    fail(file, "is not a simtune journal (no format marker); refusing to use or modify it");
  if (meta["format_version"] != kFormatVersion)
    fail(file, "has journal format " + meta["format_version"] + ", this simtune writes " +
                   kFormatVersion);
  if (meta["kind"] != kind)
    fail(file, "belongs to a '" + meta["kind"] + "' run, not a '" + kind + "' run");
  if (meta["spec_hash"] != spec_hash)
    fail(file, "was written for another spec (hash " + meta["spec_hash"] + ", this spec " +
                   spec_hash + "); resume with the same spec file or start a new run");
  if (meta["seed"] != std::to_string(seed))
    fail(file, "was written with seed " + meta["seed"] + ", not " + std::to_string(seed));
  check_inputs(file, nlohmann::json::parse(meta["inputs"], nullptr, false), inputs);
  j.check_rows();
  j.exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
  return j;
}

// Every row read once, as a resumed run would read it, before the run writes anything: a
// corrupted row is refused now, not halfway through the replay (after the summary was rewritten).
void Journal::check_rows() const {
  {
    const std::string sql = std::string("SELECT ") + kTrialColumns + " FROM trials";
    Statement s(db_, sql.c_str(), file_);
    int rc = SQLITE_ROW;
    while ((rc = sqlite3_step(s.get())) == SQLITE_ROW) (void)read_trial(s, file_);
    if (rc != SQLITE_DONE)
      fail(file_, std::string("is corrupted: its trials cannot be read (") + sqlite3_errmsg(db_) +
                      "); refusing to use it (start a new run)");
  }
  Statement s(db_, "SELECT stage_index, controller_set, entry FROM calibrations", file_);
  while (sqlite3_step(s.get()) == SQLITE_ROW)
    (void)find_calibration(sqlite3_column_int64(s.get(), 0), s.column_text(1),
                           sqlite3_column_int64(s.get(), 2));
}

void Journal::record(const TrialRecord& r) {
  std::lock_guard lock(mutex_);
  exec("BEGIN IMMEDIATE;");
  {
    Statement s(db_,
                "INSERT OR IGNORE INTO trials(stage_index, stage, trial, joint, controller_set, "
                "case_name, parameters, ok, cost, reason, message, metrics, wall_seconds) VALUES "
                "(?,?,?,?,?,?,?,?,?,?,?,?,?)",
                file_);
    s.integer(1, r.stage_index);
    s.text(2, r.stage);
    s.integer(3, r.trial);
    s.text(4, r.joint);
    s.text(5, r.controller_set);
    s.text(6, r.case_name);
    s.text(7, r.parameters.dump());
    s.integer(8, r.ok ? 1 : 0);
    s.real(9, r.cost);
    s.text(10, to_string(r.reason));
    s.text(11, r.message);
    s.text(12, r.metrics.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    s.real(13, r.wall_seconds);
    if (sqlite3_step(s.get()) != SQLITE_DONE) {
      const std::string msg = db_error(db_, file_);
      sqlite3_exec(db_, "ROLLBACK;", nullptr, nullptr, nullptr);  // the step's error is the news
      fail(file_, "cannot record trial: " + msg);
    }
  }
  exec("COMMIT;");
}

std::optional<TrialRecord> Journal::find(std::int64_t stage_index, const std::string& joint,
                                         std::int64_t trial, const std::string& case_name,
                                         const std::string& controller_set) const {
  std::lock_guard lock(mutex_);
  const std::string sql = std::string("SELECT ") + kTrialColumns +
                          " FROM trials WHERE stage_index=? AND joint=? AND trial=? AND "
                          "case_name=? AND controller_set=?";
  Statement s(db_, sql.c_str(), file_);
  s.integer(1, stage_index);
  s.text(2, joint);
  s.integer(3, trial);
  s.text(4, case_name);
  s.text(5, controller_set);
  if (sqlite3_step(s.get()) == SQLITE_ROW) return read_trial(s, file_);
  return std::nullopt;
}

std::int64_t Journal::count() const {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT COUNT(*) FROM trials", file_);
  return sqlite3_step(s.get()) == SQLITE_ROW ? sqlite3_column_int64(s.get(), 0) : 0;
}

bool Journal::records_nothing() const {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT (SELECT COUNT(*) FROM trials) + (SELECT COUNT(*) FROM calibrations)",
              file_);
  return sqlite3_step(s.get()) == SQLITE_ROW && sqlite3_column_int64(s.get(), 0) == 0;
}

void Journal::record_calibration(std::int64_t stage_index, const std::string& controller_set,
                                 std::int64_t entry, const nlohmann::json& result) {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "INSERT OR IGNORE INTO calibrations(stage_index, controller_set, entry, result) "
              "VALUES (?,?,?,?)",
              file_);
  s.integer(1, stage_index);
  s.text(2, controller_set);
  s.integer(3, entry);
  s.text(4, result.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  if (sqlite3_step(s.get()) != SQLITE_DONE)
    fail(file_, "cannot record calibration: " + db_error(db_, file_));
}

std::optional<nlohmann::json> Journal::find_calibration(std::int64_t stage_index,
                                                        const std::string& controller_set,
                                                        std::int64_t entry) const {
  std::lock_guard lock(mutex_);
  Statement s(db_,
              "SELECT result FROM calibrations WHERE stage_index=? AND controller_set=? AND "
              "entry=?",
              file_);
  s.integer(1, stage_index);
  s.text(2, controller_set);
  s.integer(3, entry);
  if (sqlite3_step(s.get()) == SQLITE_ROW) {
    nlohmann::json result = nlohmann::json::parse(s.column_text(0), nullptr, false);
    if (result.is_discarded())
      fail(file_, "is corrupted: the calibration of set '" + controller_set + "' (stage " +
                      std::to_string(stage_index) +
                      ") is not valid JSON; refusing to use it (start a new run)");
    return result;
  }
  return std::nullopt;
}

}  // namespace simtune
