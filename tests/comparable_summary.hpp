#pragma once
// A summary.json without what differs between two runs of the same work: wall times (any key that
// contains "wall_seconds", at any depth), the job count and the spec file's path. Header-only and
// JSON-only, so that tests linking nothing of simtune (the MPI tests) can use it too.
#include <nlohmann/json.hpp>
#include <string>

namespace simtune::testing {

inline void strip_run_details(nlohmann::json& j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      const std::string& k = it.key();
      if (k == "jobs" || k == "spec_file" || k.find("wall_seconds") != std::string::npos) {
        it = j.erase(it);
      } else {
        strip_run_details(it.value());
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (auto& e : j) strip_run_details(e);
  }
}

inline nlohmann::json comparable_summary(nlohmann::json s) {
  strip_run_details(s);
  return s;
}

}  // namespace simtune::testing
