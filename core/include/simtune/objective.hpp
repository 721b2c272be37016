#pragma once
// Objective: turns a recorded Trace into a Score (a cost plus named metrics).
#include <map>
#include <string>

#include "simtune/trace.hpp"

namespace simtune {

struct Score {
  double cost = 0;                        // lower is better; must be finite
  std::map<std::string, double> metrics;  // e.g. "iae.shoulder_pan", "cost.elbow", "peak_effort"
};

class Objective {
 public:
  virtual ~Objective() = default;
  // Throws RuntimeFailure if the trace cannot be scored (e.g. a selected joint is missing).
  [[nodiscard]] virtual Score evaluate(const Trace& trace) const = 0;
};

}  // namespace simtune
