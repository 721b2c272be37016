#pragma once
// The Astrom-Hagglund PID benchmark processes ("Benchmark systems for PID control", IFAC PID'00)
// as named presets: a SISO transfer function and a dead time.
#include <string>
#include <vector>

#include "state_space.hpp"

namespace simtune::lti_process {

struct PresetSettings {
  double gain = 1;           // K, static gain (the integrating preset: velocity gain)
  double time_constant = 1;  // T [s]
  double dead_time = 1;      // L [s]
  int order = 3;             // n
  double alpha = 0.5;        // zero / lag-ratio parameter
  double zeta = 0.1;         // damping of the oscillatory pair
  double omega = 2.0;        // [rad/s] natural frequency of the oscillatory pair
};

struct PresetModel {
  Polynomial num, den;
  double dead_time = 0;  // [s]
  std::string formula;   // human-readable G(s), e.g. "1/(1+sT)^n"
};

// Names accepted by preset_model(); "none" is not among them.
const std::vector<std::string>& preset_names();

// Throws std::invalid_argument for an unknown name.
PresetModel preset_model(const std::string& name, const PresetSettings& settings);

}  // namespace simtune::lti_process
