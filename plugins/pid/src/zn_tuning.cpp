#include "zn_tuning.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "law_settings.hpp"
#include "simtune/error.hpp"
#include "zn_rules.hpp"

namespace simtune::pid {

void add_tuning_parameters(Schema& s) {
  s.choice("tuning.method", "none", {"none", "ziegler_nichols"},
           "calibrate kp, ki, kd before use (ziegler_nichols) or use them as given");
  s.choice("tuning.experiment", "ultimate_gain", {"ultimate_gain", "relay"},
           "P-only ultimate-gain search, or the Astrom-Hagglund relay experiment");
  s.choice("tuning.rule", "classic", ultimate_rule_names(),
           "rule from Ku, Tu to gains (table in docs/controllers.md)");
  s.real_list("tuning.gain_min", std::vector<double>{},
              "lowest Kp tried; empty = 1e-3 x the joint's effort limit per unit position")
      .with_unit("effort/position")
      .with_bounds(0.0, std::nullopt);
  s.real_list("tuning.gain_max", std::vector<double>{},
              "highest Kp tried; empty = 1e6 x the effort limit per unit position")
      .with_unit("effort/position")
      .with_bounds(0.0, std::nullopt);
  s.real_list("tuning.gain_start", std::vector<double>{},
              "first Kp tried; empty = 1 x the effort limit per unit position")
      .with_unit("effort/position")
      .with_bounds(0.0, std::nullopt);
  s.real_list("tuning.excitation", std::vector<double>{},
              "effort step that starts the P-only oscillation; empty = 5 % of the effort limit")
      .with_unit("effort");
  s.real("tuning.max_duration", 0.0, "longest trial; 0 = the plant's scenario duration")
      .with_unit("s")
      .with_bounds(0.0, std::nullopt);
  s.string_list("tuning.end_before_events", std::vector<std::string>{},
                "plant events (by label, e.g. load_step) that end every trial before they happen, "
                "so that a scheduled disturbance does not enter the measured oscillation");
  s.integer("tuning.skip_extrema", 4, "extrema ignored at the start of a trial (transients)")
      .with_bounds(0, 1000);
  s.integer("tuning.fit_extrema", 12, "extrema fitted for growth and period").with_bounds(3, 1000);
  s.real_list("tuning.noise_band", std::vector<double>{0.0},
              "hysteresis of the extremum detector (above the measurement noise)")
      .with_unit("position")
      .with_bounds(0.0, std::nullopt);
  s.real("tuning.tolerance", 1e-3, "relative width of the final Kp bracket").with_bounds(1e-9, 1.0);
  s.integer("tuning.max_trials", 60, "most P-only trials per joint").with_bounds(2, 10000);
  s.real_list("tuning.relay.amplitude", std::vector<double>{},
              "relay amplitude d; empty = 5 % of the effort limit")
      .with_unit("effort")
      .with_bounds(0.0, std::nullopt);
  s.real_list("tuning.relay.hysteresis", std::vector<double>{0.0},
              "relay hysteresis epsilon on the error")
      .with_unit("position")
      .with_bounds(0.0, std::nullopt);
  s.boolean("tuning.relay.adapt_bias", true,
            "after each period set the relay bias to the mean effort (static loads, gravity)");
  s.real_list("tuning.hold.kp", std::vector<double>{},
              "PD stiffness holding the other channels (one per plant channel); empty = 5 x "
              "effort limit per unit position")
      .with_unit("effort/position")
      .with_bounds(0.0, std::nullopt);
  s.real_list("tuning.hold.kd", std::vector<double>{},
              "PD damping (on the measured rate) holding the other channels; empty = 0.2 x "
              "effort limit per unit rate")
      .with_unit("effort*s/position")
      .with_bounds(0.0, std::nullopt);
  s.real("tuning.settle_time", 0.5,
         "hold the joint under test with the PD this long first and take its mean effort over the "
         "second half as the bias (static load, gravity); 0 = no settle phase")
      .with_unit("s")
      .with_bounds(0.0, std::nullopt);
  s.real_list("tuning.bias", std::vector<double>{},
              "operating-point effort of each joint; empty = measured in the settle phase, or 0")
      .with_unit("effort");
  s.integer("tuning.trace_points", 200, "samples kept of each experiment's trace")
      .with_bounds(0, 100000);
}

ZieglerNicholsTuner::ZieglerNicholsTuner(const Parameters& params, const PlantInfo& info,
                                         std::span<const std::size_t> channels)
    : params_(params), info_(info), channels_(channels.begin(), channels.end()) {}

ExperimentConfig ZieglerNicholsTuner::config_for(std::size_t j, const PlantInfo& info) const {
  const std::size_t n = channels_.size();
  const std::size_t all = info.channels.size();
  const std::size_t c = channels_[j];
  const double limit = info.channels.at(c).effort_limit;
  ExperimentConfig cfg;
  cfg.channel = c;
  cfg.gain_min = pid_law::optional_reals_for(params_, "tuning.gain_min", n, 1e-3 * limit)[j];
  cfg.gain_max = pid_law::optional_reals_for(params_, "tuning.gain_max", n, 1e6 * limit)[j];
  cfg.gain_start = pid_law::optional_reals_for(params_, "tuning.gain_start", n, limit)[j];
  if (!(cfg.gain_min > 0) || !(cfg.gain_min <= cfg.gain_start && cfg.gain_start <= cfg.gain_max))
    throw ParameterError("tuning.gain_start",
                         "needs 0 < tuning.gain_min <= tuning.gain_start <= tuning.gain_max for "
                         "joint '" +
                             info.channels[c].name + "'");
  cfg.excitation = pid_law::optional_reals_for(params_, "tuning.excitation", n, 0.05 * limit)[j];
  const double duration = params_.real("tuning.max_duration");
  cfg.max_duration = duration > 0 ? duration : info.duration;
  if (!(cfg.max_duration > 0))
    throw ParameterError("tuning.max_duration",
                         "the plant has no scenario duration; give tuning.max_duration");
  for (const auto& label : params_.strings("tuning.end_before_events")) {
    bool known = false;
    for (const auto& event : info.events) {
      if (event.label != label) continue;
      known = true;
      if (event.time > 0) cfg.max_duration = std::min(cfg.max_duration, event.time);
    }
    if (!known) {
      std::string labels;
      for (const auto& event : info.events)
        if (labels.find("'" + event.label + "'") == std::string::npos)
          labels += (labels.empty() ? "'" : ", '") + event.label + "'";
      throw ParameterError("tuning.end_before_events",
                           "the plant has no event '" + label +
                               "'; its events: " + (labels.empty() ? std::string("none") : labels));
    }
  }
  cfg.skip_extrema = static_cast<std::size_t>(params_.integer("tuning.skip_extrema"));
  cfg.fit_extrema = static_cast<std::size_t>(params_.integer("tuning.fit_extrema"));
  cfg.noise_band = params_.reals_for("tuning.noise_band", n)[j];
  cfg.tolerance = params_.real("tuning.tolerance");
  cfg.max_trials = static_cast<int>(params_.integer("tuning.max_trials"));
  cfg.relay_amplitude =
      pid_law::optional_reals_for(params_, "tuning.relay.amplitude", n, 0.05 * limit)[j];
  cfg.relay_hysteresis = params_.reals_for("tuning.relay.hysteresis", n)[j];
  cfg.relay_adapt_bias = params_.boolean("tuning.relay.adapt_bias");
  cfg.hold_kp = pid_law::optional_reals_for(params_, "tuning.hold.kp", all, -1.0);
  cfg.hold_kd = pid_law::optional_reals_for(params_, "tuning.hold.kd", all, -1.0);
  for (std::size_t k = 0; k < all; ++k) {
    if (cfg.hold_kp[k] < 0) cfg.hold_kp[k] = 5.0 * info.channels[k].effort_limit;
    if (cfg.hold_kd[k] < 0) cfg.hold_kd[k] = 0.2 * info.channels[k].effort_limit;
  }
  cfg.hold_bias.assign(all, 0.0);
  cfg.trace_points = static_cast<std::size_t>(params_.integer("tuning.trace_points"));
  return cfg;
}

Calibration ZieglerNicholsTuner::run(Experiment& experiment) {
  const std::size_t n = channels_.size();
  const auto& experiment_kind = params_.string("tuning.experiment");
  const auto& rule_name = params_.string("tuning.rule");
  const auto& rule = ultimate_rule(rule_name);
  const double settle_time = params_.real("tuning.settle_time");
  const auto given_bias = pid_law::optional_reals_for(params_, "tuning.bias", n,
                                                      std::numeric_limits<double>::quiet_NaN());

  std::vector<double> kp(n), ki(n), kd(n);
  nlohmann::json joints = nlohmann::json::array();
  std::vector<std::string> warnings;
  for (std::size_t j = 0; j < n; ++j) {
    auto plant = experiment.make_plant();
    const PlantInfo& info = plant->info();
    const std::size_t c = channels_[j];
    if (c >= info.channels.size() || info.channels[c].name != info_.channels[c].name)
      throw RuntimeFailure(
          "Ziegler-Nichols: the experiment's plant has other channels than the "
          "one the controller was bound to");
    ExperimentConfig cfg = config_for(j, info);
    JointExperiment run(*plant, experiment.seed(), cfg);
    std::string bias_source = "tuning.bias";
    std::vector<double> loads(info.channels.size(), 0.0);
    if (settle_time > 0) {
      // Every channel's static load, so that the held joints start in equilibrium too.
      loads = run.measure_biases(settle_time);
      cfg.hold_bias = loads;
      cfg.hold_bias[c] = 0;
    }
    if (std::isnan(given_bias[j])) {
      cfg.bias = loads[c];
      bias_source = settle_time > 0 ? "settle phase" : "none";
    } else {
      cfg.bias = given_bias[j];
    }
    // Re-create the experiment with the bias in its configuration.
    JointExperiment experiment_run(*plant, experiment.seed(), cfg);

    nlohmann::json entry{{"joint", info.channels[c].name},
                         {"experiment", experiment_kind},
                         {"rule", rule_name},
                         {"bias", cfg.bias},
                         {"bias_source", bias_source}};
    double ku = 0, tu = 0;
    if (experiment_kind == "relay") {
      const auto r = experiment_run.relay();
      ku = r.ku;
      tu = r.tu;
      entry["relay"] = {{"amplitude_d", r.relay_amplitude},
                        {"hysteresis", cfg.relay_hysteresis},
                        {"output_amplitude_a", r.amplitude},
                        {"final_bias", r.bias},
                        {"periods", r.periods},
                        {"converged", r.converged}};
      if (!r.converged)
        warnings.push_back("Ziegler-Nichols on joint '" + info.channels[c].name +
                           "': the relay limit cycle had not settled (its last periods and "
                           "amplitudes differ by more than 1 %) when tuning.max_duration = " +
                           std::to_string(cfg.max_duration) +
                           " s ran out; Ku and Tu are from an unsettled cycle: lengthen "
                           "tuning.max_duration");
      entry["trace"] = r.trace.decimated(cfg.trace_points);
    } else {
      const auto r = experiment_run.ultimate_gain();
      ku = r.ku;
      tu = r.tu;
      nlohmann::json trials = nlohmann::json::array();
      for (const auto& t : r.trials) {
        trials.push_back({{"kp", t.kp},
                          {"growth_per_period", std::isfinite(t.growth_per_period)
                                                    ? nlohmann::json(t.growth_per_period)
                                                    : nlohmann::json(t.outcome)},
                          {"period", t.period},
                          {"outcome", t.outcome}});
      }
      entry["trials"] = std::move(trials);
      entry["trace"] = r.trace.decimated(cfg.trace_points);
    }
    const LinearGains g = gains_from_ultimate(rule, ku, tu);
    kp[j] = g.kp;
    ki[j] = g.ki;
    kd[j] = g.kd;
    entry["Ku"] = ku;
    entry["Tu"] = tu;
    entry["kp"] = g.kp;
    entry["ki"] = g.ki;
    entry["kd"] = g.kd;
    joints.push_back(std::move(entry));
  }

  Calibration out;
  out.parameters = params_;
  out.parameters.set("kp", kp);
  out.parameters.set("ki", ki);
  out.parameters.set("kd", kd);
  out.parameters.set("tuning.method", std::string("none"));
  // What `simtune run` prints: the core shows this table as it stands.
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& e : joints)
    rows.push_back({e.value("joint", ""), e["Ku"], e["Tu"], e["kp"], e["ki"], e["kd"]});
  out.report = {
      {"method", "ziegler_nichols"},
      {"experiment", experiment_kind},
      {"rule", rule_name},
      {"rule_source", rule.source},
      {"joints", std::move(joints)},
      {"table", {{"header", {"joint", "Ku", "Tu [s]", "kp", "ki", "kd"}}, {"rows", rows}}}};
  if (!warnings.empty()) out.report["warnings"] = warnings;  // printed by the study
  return out;
}

}  // namespace simtune::pid
