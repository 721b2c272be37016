#include "effort_weighted_ise.hpp"

#include <cstddef>
#include <simtune/error.hpp>
#include <simtune/metrics.hpp>

namespace example {

simtune::Schema EffortWeightedIse::schema() {
  simtune::Schema s;
  s.real("effort_weight", 0.1, "weight w of the normalised effort term")
      .with_bounds(0.0, std::nullopt);
  s.string_list("joints", std::vector<std::string>{}, "joints that count (empty: all)");
  return s;
}

EffortWeightedIse::EffortWeightedIse(const simtune::Parameters& params)
    : effort_weight_(params.real("effort_weight")), joints_(params.strings("joints")) {}

simtune::Score EffortWeightedIse::evaluate(const simtune::Trace& trace) const {
  simtune::check_trace_shape(trace);  // a malformed trace is a RuntimeFailure, not a crash
  std::vector<std::size_t> selected;
  if (joints_.empty()) {
    for (std::size_t c = 0; c < trace.channels.size(); ++c) selected.push_back(c);
  } else {
    for (const auto& name : joints_) {
      const std::size_t c = trace.channel_index(name);
      if (c == trace.channels.size())
        throw simtune::RuntimeFailure("example.effort_weighted_ise: joint '" + name +
                                      "' is not in the trace");
      selected.push_back(c);
    }
  }
  simtune::Score score;
  std::vector<double> squared(trace.size());
  for (std::size_t c : selected) {
    const std::string& name = trace.channels[c];
    for (std::size_t k = 0; k < trace.size(); ++k) {
      const double e = trace.q_ref[c][k] - trace.q[c][k];
      squared[k] = e * e;
    }
    const double ise = simtune::integrate_trapezoid(trace.time, squared);
    const double limit = trace.effort_limit[c] > 0 ? trace.effort_limit[c] : 1.0;
    for (std::size_t k = 0; k < trace.size(); ++k) {
      const double u = trace.effort[c][k] / limit;
      squared[k] = u * u;
    }
    const double effort = simtune::integrate_trapezoid(trace.time, squared);
    score.metrics["ise." + name] = ise;
    score.metrics["effort." + name] = effort;
    score.cost += ise + effort_weight_ * effort;
  }
  return score;
}

}  // namespace example
