#pragma once
// Reopens a run's journal the way a reader would (read-only SQLite) and checks that it is intact:
// SQLite's integrity check passes, every row's JSON columns parse, every reason is one of the
// fixed FailureReason names, and no trial appears twice.
#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "simtune/optimizer.hpp"

namespace simtune::testing {

// A file's bytes, to check that something was never modified.
inline std::string bytes_of(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct JournalRow {
  std::int64_t stage_index = 0;
  std::string stage, joint, controller_set, case_name;
  std::int64_t trial = 0;
  bool ok = false;
  double cost = 0;
  std::string reason, message;
  nlohmann::json parameters, metrics;
};

struct JournalCheck {
  bool opened = false;
  std::string integrity;  // "ok" when SQLite finds nothing wrong
  std::vector<JournalRow> rows;
  std::vector<std::string> problems;  // bad JSON, unknown reasons, duplicates
};

// The number of trials, or -1 when the file cannot be read as a journal. Cheap enough to poll.
inline std::int64_t count_trials(const std::filesystem::path& file) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return -1;
  }
  sqlite3_busy_timeout(db, 1000);
  sqlite3_stmt* s = nullptr;
  std::int64_t n = -1;
  if (sqlite3_prepare_v2(db, "SELECT COUNT(*) FROM trials", -1, &s, nullptr) == SQLITE_OK &&
      sqlite3_step(s) == SQLITE_ROW)
    n = sqlite3_column_int64(s, 0);
  sqlite3_finalize(s);
  sqlite3_close(db);
  return n;
}

inline JournalCheck check_journal(const std::filesystem::path& file) {
  JournalCheck out;
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return out;
  }
  out.opened = true;
  sqlite3_busy_timeout(db, 2000);
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &s, nullptr) == SQLITE_OK &&
      sqlite3_step(s) == SQLITE_ROW)
    out.integrity = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
  sqlite3_finalize(s);
  const char* sql =
      "SELECT stage_index, stage, trial, joint, controller_set, case_name, parameters, ok, cost, "
      "reason, message, metrics FROM trials ORDER BY id";
  std::set<std::tuple<std::int64_t, std::string, std::int64_t, std::string, std::string>> seen;
  if (sqlite3_prepare_v2(db, sql, -1, &s, nullptr) != SQLITE_OK) {
    out.problems.push_back(std::string("cannot read trials: ") + sqlite3_errmsg(db));
  } else {
    auto text = [&](int i) {
      const auto* p = sqlite3_column_text(s, i);
      return p ? std::string(reinterpret_cast<const char*>(p)) : std::string();
    };
    while (sqlite3_step(s) == SQLITE_ROW) {
      JournalRow r;
      r.stage_index = sqlite3_column_int64(s, 0);
      r.stage = text(1);
      r.trial = sqlite3_column_int64(s, 2);
      r.joint = text(3);
      r.controller_set = text(4);
      r.case_name = text(5);
      r.parameters = nlohmann::json::parse(text(6), nullptr, false);
      r.ok = sqlite3_column_int64(s, 7) != 0;
      r.cost = sqlite3_column_double(s, 8);
      r.reason = text(9);
      r.message = text(10);
      r.metrics = nlohmann::json::parse(text(11), nullptr, false);
      const std::string where =
          r.stage + " " + r.controller_set + " " + r.joint + " #" + std::to_string(r.trial);
      if (r.parameters.is_discarded()) out.problems.push_back(where + ": parameters not JSON");
      if (r.metrics.is_discarded()) out.problems.push_back(where + ": metrics not JSON");
      if (!failure_reason_from_string(r.reason))
        out.problems.push_back(where + ": unknown reason '" + r.reason + "'");
      if (r.ok != (r.reason == "none")) out.problems.push_back(where + ": ok and reason disagree");
      if (!seen.insert({r.stage_index, r.joint, r.trial, r.case_name, r.controller_set}).second)
        out.problems.push_back(where + ": recorded twice");
      out.rows.push_back(std::move(r));
    }
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
  return out;
}

}  // namespace simtune::testing
