#pragma once
// Ziegler-Nichols-type tuning rules from the ultimate gain Ku and period Tu (docs/sources.md).
// Controller form u = Kp [e + (1/Ti) int e + Td de/dt], so Ki = Kp / Ti and Kd = Kp Td.
#include <string>
#include <vector>

#include "simtune/controller.hpp"

namespace simtune::pid {

struct UltimateRule {
  std::string name;
  double kp_per_ku;  // Kp = kp_per_ku * Ku
  double ti_per_tu;  // Ti = ti_per_tu * Tu; 0 = no integral action
  double td_per_tu;  // Td = td_per_tu * Tu; 0 = no derivative action
  const char* source;
};

// classic, pi, p, pd, pessen, some_overshoot, no_overshoot, tyreus_luyben, tyreus_luyben_pi.
const std::vector<UltimateRule>& ultimate_rules();
std::vector<std::string> ultimate_rule_names();
// Throws std::invalid_argument for an unknown name.
const UltimateRule& ultimate_rule(const std::string& name);

LinearGains gains_from_ultimate(const UltimateRule& rule, double ku, double tu);

}  // namespace simtune::pid
