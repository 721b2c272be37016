#pragma once
// Trace: what an episode recorded, one sample per recorded control tick. Column layout
// [signal][sample]. Preallocated for the whole episode so recording never allocates.
#include <cstddef>
#include <string>
#include <vector>

#include "simtune/plant.hpp"

namespace simtune {

struct Trace {
  std::vector<std::string> channels;
  std::vector<double> effort_limit;  // per channel
  double control_period = 0;
  double duration = 0;  // scenario duration [s]
  std::vector<PlantEvent> events;
  std::vector<double> time;                 // [sample]
  std::vector<std::vector<double>> q;       // [channel][sample] measured position
  std::vector<std::vector<double>> qd;      // measured velocity
  std::vector<std::vector<double>> q_ref;   // reference position
  std::vector<std::vector<double>> effort;  // effort sent to the plant (after saturation)
  std::vector<std::string> telemetry_names;
  std::vector<std::vector<double>> telemetry;  // [signal][sample]
  std::vector<std::string> extra_names;
  std::vector<std::vector<double>> extras;  // [signal][sample]

  [[nodiscard]] std::size_t size() const { return time.size(); }
  // Index of a channel by name, or channels.size() when absent.
  [[nodiscard]] std::size_t channel_index(const std::string& name) const {
    for (std::size_t i = 0; i < channels.size(); ++i)
      if (channels[i] == name) return i;
    return channels.size();
  }
  [[nodiscard]] std::size_t extra_index(const std::string& name) const {
    for (std::size_t i = 0; i < extra_names.size(); ++i)
      if (extra_names[i] == name) return i;
    return extra_names.size();
  }
};

}  // namespace simtune
