#include "zn_rules.hpp"

#include <stdexcept>

namespace simtune::pid {

const std::vector<UltimateRule>& ultimate_rules() {
  // Ziegler & Nichols 1942; Pessen and the overshoot variants after McCormack & Godfrey 1998;
  // Tyreus-Luyben and Ciancone-Marlin as in the Arduino relay autotuner (docs/sources.md).
  static const std::vector<UltimateRule> rules{
      {"classic", 0.60, 0.50, 0.125, "Ziegler-Nichols PID"},
      {"pi", 0.45, 1.0 / 1.2, 0.0, "Ziegler-Nichols PI"},
      {"p", 0.50, 0.0, 0.0, "Ziegler-Nichols P"},
      {"pd", 0.80, 0.0, 0.125, "Ziegler-Nichols PD"},
      {"pessen", 0.70, 0.40, 0.15, "Pessen integral rule"},
      {"some_overshoot", 1.0 / 3.0, 0.50, 1.0 / 3.0, "some overshoot"},
      {"no_overshoot", 0.20, 0.50, 1.0 / 3.0, "no overshoot"},
      {"tyreus_luyben", 1.0 / 2.2, 2.2, 1.0 / 6.3, "Tyreus-Luyben PID"},
      {"tyreus_luyben_pi", 1.0 / 3.2, 2.2, 0.0, "Tyreus-Luyben PI"},
  };
  return rules;
}

std::vector<std::string> ultimate_rule_names() {
  std::vector<std::string> names;
  for (const auto& r : ultimate_rules()) names.push_back(r.name);
  return names;
}

const UltimateRule& ultimate_rule(const std::string& name) {
  for (const auto& r : ultimate_rules())
    if (r.name == name) return r;
  throw std::invalid_argument("unknown tuning rule '" + name + "'");
}

LinearGains gains_from_ultimate(const UltimateRule& rule, double ku, double tu) {
  LinearGains g;
  g.kp = rule.kp_per_ku * ku;
  g.ki = rule.ti_per_tu > 0 ? g.kp / (rule.ti_per_tu * tu) : 0.0;
  g.kd = g.kp * rule.td_per_tu * tu;
  return g;
}

}  // namespace simtune::pid
