#pragma once
// The trial journal: every trial of a run in DIR/journal.sqlite, one transaction per trial, so a
// killed run loses at most the trial in flight and `--resume` continues where it stopped.
#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "simtune/export.hpp"
#include "simtune/optimizer.hpp"

struct sqlite3;

namespace simtune {

// A trial as the journal keeps it: which trial it was and what it gave. A persistence view: the
// study keeps TrialResults and tells the optimiser from them; the reason is typed here and
// written as its name only in the SQLite row.
struct TrialRecord {
  std::int64_t stage_index = 0;
  std::string stage;       // calibrate, tune, tune_sequential, compare, bench
  std::int64_t trial = 0;  // index within (stage, joint)
  std::string joint;       // tuned joint, or "" for whole-set trials
  std::string controller_set;
  std::string case_name;  // bench case, or ""
  nlohmann::json parameters = nlohmann::json::object();
  bool ok = false;
  double cost = 0;
  FailureReason reason = FailureReason::kNone;
  std::string message;
  nlohmann::json metrics = nlohmann::json::object();
  double wall_seconds = 0;
};

struct PluginRecord;
class Parameters;

// A component of a run as the fingerprints see it: where it is in the spec, its plugin, its
// validated parameters.
struct InputComponent {
  std::string key_path;
  const PluginRecord* record = nullptr;
  const Parameters* params = nullptr;
};

// Fingerprints of what determines a result besides the spec or suite text: every file that a
// component's parameters name (the plant's model and scenario, ...) and every plugin library a
// component comes from (name, version, file), each by content hash. Recorded in the journal,
// compared on resume.
SIMTUNE_API nlohmann::json input_fingerprints(const std::vector<InputComponent>& components);

// An exclusive lock (flock) on a run folder, held while a run or bench writes into it, so that a
// second process (a concurrent run or --resume into the same folder) is refused, not interleaved.
class SIMTUNE_API RunFolderLock {
 public:
  explicit RunFolderLock(const std::filesystem::path& dir);  // throws RuntimeFailure if held
  ~RunFolderLock();
  RunFolderLock(const RunFolderLock&) = delete;
  RunFolderLock& operator=(const RunFolderLock&) = delete;

 private:
  int fd_ = -1;
};

class SIMTUNE_API Journal {
 public:
  // Creates a new journal; refuses to touch an existing file. `inputs` is input_fingerprints().
  static Journal create(const std::filesystem::path& file, const std::string& spec_hash,
                        std::uint64_t seed, const std::string& kind,
                        const nlohmann::json& inputs = nlohmann::json::object());
  // Opens an existing journal to continue a run; checks that it is a simtune journal of the same
  // spec, seed and inputs (a changed scenario, model or plugin library is refused naming it). A
  // corrupted, foreign or read-only file is refused with a clear message, never modified.
  static Journal resume(const std::filesystem::path& file, const std::string& spec_hash,
                        std::uint64_t seed, const std::string& kind,
                        const nlohmann::json& inputs = nlohmann::json::object());
  Journal(Journal&& other) noexcept;
  Journal& operator=(Journal&&) = delete;
  Journal(const Journal&) = delete;
  ~Journal();

  // Records one trial in its own transaction. A trial already present (same stage, joint, trial,
  // case and set) is kept as it was: nothing recorded is ever overwritten.
  void record(const TrialRecord& r);
  [[nodiscard]] std::optional<TrialRecord> find(std::int64_t stage_index, const std::string& joint,
                                                std::int64_t trial, const std::string& case_name,
                                                const std::string& controller_set) const;
  [[nodiscard]] std::int64_t count() const;  // trials
  // No trial and no calibration recorded: deleting the journal loses nothing.
  [[nodiscard]] bool records_nothing() const;

  void record_calibration(std::int64_t stage_index, const std::string& controller_set,
                          std::int64_t entry, const nlohmann::json& result);
  [[nodiscard]] std::optional<nlohmann::json> find_calibration(std::int64_t stage_index,
                                                               const std::string& controller_set,
                                                               std::int64_t entry) const;
  [[nodiscard]] const std::filesystem::path& file() const { return file_; }
  // Closes the journal and deletes its files: the database and SQLite's companions next to it
  // (-wal, -shm, -journal). For a run that recorded nothing (records_nothing()); the journal is
  // closed afterwards and is only to be destroyed.
  void remove_files() noexcept;

 private:
  Journal(std::filesystem::path file, sqlite3* db);
  void exec(const std::string& sql) const;
  void check_rows() const;
  std::filesystem::path file_;
  sqlite3* db_ = nullptr;
  mutable std::mutex mutex_;
};

}  // namespace simtune
