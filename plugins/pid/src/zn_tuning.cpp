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
              "smallest effort step that starts the P-only oscillation (a set-point step of "
              "excitation/Kp), raised above the measurement floor and the breakaway effort "
              "(tuning.floor.*); empty = 5 % of the effort limit")
      .with_unit("effort");
  s.real("tuning.floor.quanta", 10.0,
         "measurement floor: no trial classifies a swing (half peak-to-peak) smaller than this "
         "many quanta of the channel's position resolution (as the plant reports it); 0 = none")
      .with_bounds(0.0, 1e6);
  s.real("tuning.floor.noise_std", 6.0,
         "measurement floor: ... nor smaller than this many standard deviations of the "
         "channel's position noise (as the plant reports it); 0 = none")
      .with_bounds(0.0, 1e6);
  s.real("tuning.floor.breakaway", 5.0,
         "the step's initial effort, and the relay amplitude, are at least this many times the "
         "channel's breakaway (Coulomb friction) effort, as the plant reports it")
      .with_bounds(0.0, 1e6);
  s.real("tuning.floor.friction", 1.0,
         "measurement floor: ... nor a swing whose P-only effort (Kp times the swing) is below "
         "this many times the channel's breakaway effort: there the joint sticks or creeps")
      .with_bounds(0.0, 1e6);
  s.integer("tuning.floor.raises", 4,
            "a trial whose swings all stay below the floor is repeated with twice the step, at "
            "most this many times (then the loop does not oscillate above the floor: damped); "
            "when the effort limit leaves no room for the next step the calibration fails, "
            "naming the joint, the swing and the floor")
      .with_bounds(0, 30);
  s.boolean("tuning.numerics_check", true,
            "after each joint's search, run it again on a plant with twice as fine numerics (twice "
            "the integrator steps, or a tighter tolerance) and warn when Ku or Tu moves by more "
            "than tuning.numerics_tolerance");
  s.real("tuning.numerics_tolerance", 0.01,
         "relative change of Ku or Tu under the numerics check above which simtune warns")
      .with_bounds(0.0, 1.0);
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
  // The measurement floor from what the plant reports of the channel's sensor and friction.
  const ChannelInfo& ch = info.channels[c];
  const double quanta = params_.real("tuning.floor.quanta");
  const double sigmas = params_.real("tuning.floor.noise_std");
  const double by_resolution = quanta * ch.position_resolution;
  const double by_noise = sigmas * ch.position_noise;
  cfg.floor = std::max(by_resolution, by_noise);
  if (cfg.floor > 0)
    cfg.floor_source =
        by_resolution >= by_noise
            ? short_number(quanta) + " quanta of " + short_number(ch.position_resolution)
            : short_number(sigmas) + " x the noise std " + short_number(ch.position_noise);
  cfg.min_kick = params_.real("tuning.floor.breakaway") * ch.breakaway_effort;
  cfg.friction_floor = params_.real("tuning.floor.friction") * ch.breakaway_effort;
  cfg.max_raises = static_cast<int>(params_.integer("tuning.floor.raises"));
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

ZieglerNicholsTuner::NumericsCheck ZieglerNicholsTuner::check_numerics(
    Experiment& experiment, const ExperimentConfig& cfg, const UltimateGainResult& found) const {
  constexpr int kFactor = 2;
  NumericsCheck out;
  const std::string joint = info_.channels.at(cfg.channel).name;
  auto plant = experiment.make_plant();
  if (!plant->refine_numerics(kFactor)) {
    out.report = {{"factor", kFactor}, {"skipped", "the plant has no numerics to refine"}};
    return out;
  }
  const double tolerance = params_.real("tuning.numerics_tolerance");
  try {
    // Like with like: the whole search again on the finer plant. (A short search near Ku would
    // cost a third as much, but its Tu rests on fewer growing trials than the first search's and
    // moved by up to 9 % on the elbow with the numerics unchanged: a check that warns of itself.)
    JointExperiment fine(*plant, experiment.seed(), cfg);
    const UltimateGainResult again = fine.ultimate_gain();
    const double ku_change = again.ku / found.ku - 1, tu_change = again.tu / found.tu - 1;
    out.report = {{"factor", kFactor},      {"Ku", again.ku},
                  {"Tu", again.tu},         {"Ku_change", ku_change},
                  {"Tu_change", tu_change}, {"trials", again.trials.size()}};
    if (std::abs(ku_change) > tolerance || std::abs(tu_change) > tolerance)
      out.warning = "Ziegler-Nichols on joint '" + joint + "': with " + std::to_string(kFactor) +
                    "x finer numerics Ku moves by " + short_number(100 * ku_change) +
                    " % and Tu by " + short_number(100 * tu_change) + " % (more than " +
                    short_number(100 * tolerance) +
                    " %): the baseline depends on the numerics; refine the plant's integrator "
                    "(e.g. integrator.substeps) until it does not";
  } catch (const RuntimeFailure& e) {
    out.report = {{"factor", kFactor}, {"outcome", e.what()}};
    out.warning = std::string("the numerics check failed: ") + e.what();
  }
  return out;
}

nlohmann::json ZieglerNicholsTuner::run_joint(std::size_t j, Experiment& experiment) const {
  const auto& experiment_kind = params_.string("tuning.experiment");
  const auto& rule_name = params_.string("tuning.rule");
  const auto& rule = ultimate_rule(rule_name);
  const double settle_time = params_.real("tuning.settle_time");
  const auto given_bias = pid_law::optional_reals_for(params_, "tuning.bias", channels_.size(),
                                                      std::numeric_limits<double>::quiet_NaN());
  std::vector<std::string> warnings;
  auto plant = experiment.make_plant();
  const PlantInfo& info = plant->info();
  const std::size_t c = channels_.at(j);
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
                       {"bias_source", bias_source},
                       {"floor", cfg.floor},
                       {"floor_source", cfg.floor_source},
                       {"min_kick", cfg.min_kick},
                       {"friction_floor", cfg.friction_floor}};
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
                        {"outcome", t.outcome},
                        {"step", t.step},
                        {"swing_min", t.swing_min},
                        {"swing_max", t.swing_max},
                        {"floor", t.floor},
                        {"below_floor", t.below_floor}});
    }
    entry["trials"] = std::move(trials);
    entry["trace"] = r.trace.decimated(cfg.trace_points);
    if (params_.boolean("tuning.numerics_check")) {
      auto check = check_numerics(experiment, cfg, r);
      if (!check.warning.empty()) warnings.push_back(check.warning);
      entry["numerics_check"] = std::move(check.report);
    }
  }
  const LinearGains g = gains_from_ultimate(rule, ku, tu);
  entry["Ku"] = ku;
  entry["Tu"] = tu;
  entry["kp"] = g.kp;
  entry["ki"] = g.ki;
  entry["kd"] = g.kd;
  return {{"entry", std::move(entry)}, {"warnings", std::move(warnings)}};
}

Calibration ZieglerNicholsTuner::conclude(std::span<const nlohmann::json> results) const {
  const std::size_t n = channels_.size();
  if (results.size() != n)
    throw RuntimeFailure("Ziegler-Nichols: " + std::to_string(results.size()) +
                         " experiment results for " + std::to_string(n) + " joints");
  const auto& experiment_kind = params_.string("tuning.experiment");
  const auto& rule_name = params_.string("tuning.rule");
  const auto& rule = ultimate_rule(rule_name);
  std::vector<double> kp(n), ki(n), kd(n);
  nlohmann::json joints = nlohmann::json::array();
  std::vector<std::string> warnings;
  for (std::size_t j = 0; j < n; ++j) {
    const nlohmann::json& entry = results[j].at("entry");
    kp[j] = entry.at("kp").get<double>();
    ki[j] = entry.at("ki").get<double>();
    kd[j] = entry.at("kd").get<double>();
    for (const auto& w : results[j].at("warnings")) warnings.push_back(w.get<std::string>());
    joints.push_back(entry);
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
