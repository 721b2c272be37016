#include "presets.hpp"

#include <stdexcept>

namespace simtune::lti_process {

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names{
      "lag",               // K/(1+sT)^n                 (n = 1, 2, 3, 4, 8 in the benchmark)
      "lag_dead_time",     // K e^{-sL}/(1+sT)
      "lag2_dead_time",    // K e^{-sL}/(1+sT)^2
      "multi_lag",         // K/((1+s)(1+a s)(1+a^2 s)(1+a^3 s))
      "nonminimum_phase",  // K(1-a s)/(1+s)^3
      "integrating",       // K/(s(1+sT)^2)
      "oscillatory",       // K w^2/((1+sT)(s^2+2 z w s+w^2))
  };
  return names;
}

PresetModel preset_model(const std::string& name, const PresetSettings& p) {
  const Polynomial lag{p.time_constant, 1.0};  // 1 + sT
  PresetModel m;
  if (name == "lag") {
    if (p.order < 1) throw std::invalid_argument("preset.order must be >= 1");
    m.num = {p.gain};
    m.den = power(lag, p.order);
    m.formula = "K/(1+sT)^n";
  } else if (name == "lag_dead_time") {
    m.num = {p.gain};
    m.den = lag;
    m.dead_time = p.dead_time;
    m.formula = "K e^{-sL}/(1+sT)";
  } else if (name == "lag2_dead_time") {
    m.num = {p.gain};
    m.den = power(lag, 2);
    m.dead_time = p.dead_time;
    m.formula = "K e^{-sL}/(1+sT)^2";
  } else if (name == "multi_lag") {
    const double a = p.alpha;
    m.num = {p.gain};
    m.den = multiply(multiply(Polynomial{1.0, 1.0}, Polynomial{a, 1.0}),
                     multiply(Polynomial{a * a, 1.0}, Polynomial{a * a * a, 1.0}));
    m.formula = "K/((1+s)(1+as)(1+a^2 s)(1+a^3 s))";
  } else if (name == "nonminimum_phase") {
    m.num = {-p.alpha * p.gain, p.gain};
    m.den = power(Polynomial{1.0, 1.0}, 3);
    m.formula = "K(1-as)/(1+s)^3";
  } else if (name == "integrating") {
    m.num = {p.gain};
    m.den = multiply(Polynomial{1.0, 0.0}, power(lag, 2));
    m.formula = "K/(s(1+sT)^2)";
  } else if (name == "oscillatory") {
    const double w = p.omega;
    m.num = {p.gain * w * w};
    m.den = multiply(lag, Polynomial{1.0, 2.0 * p.zeta * w, w * w});
    m.formula = "K w^2/((1+sT)(s^2+2 zeta w s+w^2))";
  } else {
    throw std::invalid_argument("unknown preset '" + name + "'");
  }
  return m;
}

}  // namespace simtune::lti_process
