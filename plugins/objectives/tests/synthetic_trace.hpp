#pragma once
// Builds traces from analytic signals for tests with known answers.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "simtune/trace.hpp"

namespace simtune::testing {

using Signal = std::function<double(double)>;

struct ChannelSignals {
  std::string name;
  Signal q;
  Signal q_ref;
  Signal effort = [](double) { return 0.0; };
  double effort_limit = 150.0;
};

// Samples t_k = k * dt for k = 0..floor(duration / dt + 0.5).
inline Trace synthetic_trace(const std::vector<ChannelSignals>& channels, double dt,
                             double duration) {
  Trace trace;
  trace.control_period = dt;
  trace.duration = duration;
  const auto n = static_cast<std::size_t>(duration / dt + 0.5) + 1;
  for (std::size_t k = 0; k < n; ++k) trace.time.push_back(static_cast<double>(k) * dt);
  for (const auto& ch : channels) {
    trace.channels.push_back(ch.name);
    trace.effort_limit.push_back(ch.effort_limit);
    std::vector<double> q, qd, q_ref, effort;
    for (double t : trace.time) {
      q.push_back(ch.q(t));
      qd.push_back(0.0);
      q_ref.push_back(ch.q_ref(t));
      effort.push_back(ch.effort(t));
    }
    trace.q.push_back(std::move(q));
    trace.qd.push_back(std::move(qd));
    trace.q_ref.push_back(std::move(q_ref));
    trace.effort.push_back(std::move(effort));
  }
  return trace;
}

inline void add_extra(Trace& trace, const std::string& name, const Signal& signal) {
  trace.extra_names.push_back(name);
  std::vector<double> values;
  for (double t : trace.time) values.push_back(signal(t));
  trace.extras.push_back(std::move(values));
}

}  // namespace simtune::testing
