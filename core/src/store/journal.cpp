#include "store/journal.hpp"

#include <sqlite3.h>

#include "simtune/error.hpp"

namespace simtune {

namespace fs = std::filesystem;

namespace {
constexpr const char* kFormat = "simtune-journal";
constexpr const char* kFormatVersion = "1";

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

TrialRecord read_trial(Statement& s) {
  TrialRecord r;
  r.stage_index = sqlite3_column_int64(s.get(), 0);
  r.stage = s.column_text(1);
  r.trial = sqlite3_column_int64(s.get(), 2);
  r.joint = s.column_text(3);
  r.controller_set = s.column_text(4);
  r.case_name = s.column_text(5);
  r.parameters = nlohmann::json::parse(s.column_text(6), nullptr, false);
  r.ok = sqlite3_column_int64(s.get(), 7) != 0;
  r.cost = sqlite3_column_double(s.get(), 8);
  r.reason = s.column_text(9);
  r.message = s.column_text(10);
  r.metrics = nlohmann::json::parse(s.column_text(11), nullptr, false);
  r.wall_seconds = sqlite3_column_double(s.get(), 12);
  return r;
}

constexpr const char* kTrialColumns =
    "stage_index, stage, trial, joint, controller_set, case_name, parameters, ok, cost, reason, "
    "message, metrics, wall_seconds";
}  // namespace

Journal::Journal(fs::path file, sqlite3* db) : file_(std::move(file)), db_(db) {}
Journal::Journal(Journal&& other) noexcept : file_(std::move(other.file_)), db_(other.db_) {
  other.db_ = nullptr;
}
Journal::~Journal() {
  if (db_) sqlite3_close(db_);
}

void Journal::exec(const std::string& sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    fail(file_, msg);
  }
}

Journal Journal::create(const fs::path& file, const std::string& spec_hash, std::uint64_t seed,
                        const std::string& kind) {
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
      const std::pair<std::string, std::string> meta[] = {{"format", kFormat},
                                                          {"format_version", kFormatVersion},
                                                          {"spec_hash", spec_hash},
                                                          {"seed", std::to_string(seed)},
                                                          {"kind", kind}};
      for (const auto& [k, v] : meta) {
        sqlite3_reset(s.get());
        s.text(1, k);
        s.text(2, v);
        if (sqlite3_step(s.get()) != SQLITE_DONE) fail(partial, sqlite3_errmsg(j.db_));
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
                        const std::string& kind) {
  std::error_code ec;
  if (!fs::exists(file, ec))
    fail(file, "does not exist; nothing to resume (start without --resume)");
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
  j.exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
  return j;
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
    s.text(10, r.reason);
    s.text(11, r.message);
    s.text(12, r.metrics.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    s.real(13, r.wall_seconds);
    if (sqlite3_step(s.get()) != SQLITE_DONE) {
      std::string msg = sqlite3_errmsg(db_);
      exec("ROLLBACK;");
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
  if (sqlite3_step(s.get()) == SQLITE_ROW) return read_trial(s);
  return std::nullopt;
}

std::vector<TrialRecord> Journal::trials() const {
  std::lock_guard lock(mutex_);
  const std::string sql = std::string("SELECT ") + kTrialColumns + " FROM trials ORDER BY id";
  Statement s(db_, sql.c_str(), file_);
  std::vector<TrialRecord> out;
  while (sqlite3_step(s.get()) == SQLITE_ROW) out.push_back(read_trial(s));
  return out;
}

std::int64_t Journal::count() const {
  std::lock_guard lock(mutex_);
  Statement s(db_, "SELECT COUNT(*) FROM trials", file_);
  return sqlite3_step(s.get()) == SQLITE_ROW ? sqlite3_column_int64(s.get(), 0) : 0;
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
    fail(file_, std::string("cannot record calibration: ") + sqlite3_errmsg(db_));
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
  if (sqlite3_step(s.get()) == SQLITE_ROW)
    return nlohmann::json::parse(s.column_text(0), nullptr, false);
  return std::nullopt;
}

}  // namespace simtune
