#pragma once
// Objective: turns a recorded Trace into a Score (a cost plus named metrics).
#include <cstddef>
#include <map>
#include <string>

#include "simtune/trace.hpp"

namespace simtune {

// The one parameter name of an objective that the core writes, part of its public vocabulary
// like `cost` and the standard metrics: a tune stage with `cost_on: tuned_joints` (the default)
// sets an objective's string-list parameter of this name, when its schema declares one, to the
// joints the stage tunes, so that the cost is theirs alone. An objective without it scores
// whatever it scores.
inline constexpr const char* kObjectiveJointsParameter = "joints";

struct Score {
  double cost = 0;                        // lower is better; must be finite
  std::map<std::string, double> metrics;  // e.g. "iae.shoulder_pan", "cost.elbow", "peak_effort"
};

class Objective {
 public:
  virtual ~Objective() = default;
  // Throws RuntimeFailure if the trace cannot be scored (e.g. a selected joint is missing).
  [[nodiscard]] virtual Score evaluate(const Trace& trace) const = 0;
  // The fewest recorded samples a trace must have for a meaningful score. A spec whose episode
  // records fewer (a 0 s episode, a control period longer than the episode) is refused at check
  // time: a sum over nothing would cost 0 and win every comparison. At least 2 (one interval).
  [[nodiscard]] virtual std::size_t samples_needed() const { return 2; }
};

}  // namespace simtune
