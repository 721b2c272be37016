#pragma once
// Looking up a plant's measured signal by name, for controllers that read Observation::extras.
// A controller sees only measured signals (PlantInfo::extra_names); ground truth
// (PlantInfo::truth_names) is for traces, objectives and reports. Asking for a truth-only or an
// absent signal is an error naming the signal, the plant and what it measures, raised from
// bind(), which `simtune check` runs for every controller of a spec.
#include <cstddef>
#include <string>

#include "simtune/error.hpp"
#include "simtune/plant.hpp"

namespace simtune {

// Index of `signal` in info.extra_names. Throws ParameterError(key, ...) when the plant does not
// measure it: `key` is the controller parameter that asked for it (e.g. "base_feed_forward"),
// `who` the controller's registered name.
inline std::size_t measured_signal_index(const PlantInfo& info, const std::string& signal,
                                         const std::string& key, const std::string& who) {
  for (std::size_t i = 0; i < info.extra_names.size(); ++i)
    if (info.extra_names[i] == signal) return i;
  std::string measured;
  for (const auto& name : info.extra_names) measured += (measured.empty() ? "" : ", ") + name;
  if (measured.empty()) measured = "none";
  for (const auto& name : info.truth_names) {
    if (name == signal) {
      throw ParameterError(key, who + " asks for signal '" + signal + "', which plant '" +
                                    info.name +
                                    "' records as ground truth only: controllers see measured "
                                    "signals, which are: " +
                                    measured);
    }
  }
  throw ParameterError(key, who + " asks for signal '" + signal + "', which plant '" + info.name +
                                "' does not have; its measured signals are: " + measured);
}

}  // namespace simtune
