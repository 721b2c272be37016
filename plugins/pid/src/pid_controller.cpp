#include "pid_controller.hpp"

#include "law_settings.hpp"
#include "simtune/error.hpp"
#include "zn_rules.hpp"
#include "zn_tuning.hpp"

namespace simtune::pid {

Schema PidController::schema() {
  Schema s;
  s.real_list("kp", std::vector<double>{0.0}, "proportional gain, one per joint or one for all")
      .with_unit("effort/position")
      .with_bounds(0.0, std::nullopt)
      .make_tunable(Scale::kLog);
  s.real_list("ki", std::vector<double>{0.0}, "integral gain")
      .with_unit("effort/(position*s)")
      .with_bounds(0.0, std::nullopt)
      .make_tunable(Scale::kLog);
  s.real_list("kd", std::vector<double>{0.0}, "derivative gain")
      .with_unit("effort*s/position")
      .with_bounds(0.0, std::nullopt)
      .make_tunable(Scale::kLog);
  pid_law::add_law_parameters(s);
  add_tuning_parameters(s);
  return s;
}

PidController::PidController(const Parameters& params) : params_(params) {
  // Checks that need no plant: the tuning settings are read again in calibrate().
  if (params_.string("tuning.method") == "ziegler_nichols") {
    const auto& rule = params_.string("tuning.rule");
    (void)ultimate_rule(rule);
  }
}

void PidController::bind(const PlantInfo& info, std::span<const std::size_t> channels) {
  info_ = info;
  channels_.assign(channels.begin(), channels.end());
  names_ = pid_law::owned_names(info, channels);
  const std::size_t n = channels_.size();
  const auto kp = params_.reals_for("kp", n);
  const auto ki = params_.reals_for("ki", n);
  const auto kd = params_.reals_for("kd", n);
  gains_.resize(n);
  for (std::size_t j = 0; j < n; ++j) gains_[j] = {kp[j], ki[j], kd[j]};
  // A controller that tunes itself gets its gains from calibrate(), which builds a new controller
  // with them; until then the law is set up with unit placeholder gains, so that settings that
  // depend on the gains (derivative.n: Tf = kd / (kp N)) are checked without refusing kp = 0.
  std::vector<LinearGains> law_gains = gains_;
  if (needs_calibration())
    for (auto& g : law_gains)
      if (!(g.kp > 0)) g = {1.0, 0.0, 1.0};
  const auto settings = pid_law::read_law_settings(params_, info, channels_, law_gains);
  laws_.clear();
  for (const auto& s : settings) laws_.emplace_back(s);
  terms_.assign(n, pid_law::LawTerms{});
  bound_ = true;
}

void PidController::reset() {
  for (auto& law : laws_) law.reset();
  for (auto& t : terms_) t = pid_law::LawTerms{};
}

void PidController::update(const Observation& obs, std::span<double> effort) {
  for (std::size_t j = 0; j < channels_.size(); ++j) {
    const std::size_t c = channels_[j];
    const pid_law::ChannelSignals signals{obs.q[c], obs.qd[c], obs.q_ref[c], obs.qd_ref[c]};
    terms_[j] = laws_[j].step(signals, gains_[j].kp, gains_[j].ki, gains_[j].kd);
    effort[c] = terms_[j].u;
  }
}

std::vector<std::string> PidController::telemetry_names() const {
  std::vector<std::string> names;
  for (const auto& n : names_) {
    names.push_back(n + ".e");
    names.push_back(n + ".p");
    names.push_back(n + ".i");
    names.push_back(n + ".d");
    names.push_back(n + ".u");
  }
  return names;
}

void PidController::telemetry(std::span<double> out) const {
  std::size_t k = 0;
  for (const auto& t : terms_) {
    out[k++] = t.error;
    out[k++] = t.p;
    out[k++] = t.i;
    out[k++] = t.d;
    out[k++] = t.u;
  }
}

bool PidController::needs_calibration() const {
  return params_.string("tuning.method") == "ziegler_nichols";
}

nlohmann::json PidController::run_experiment(std::size_t index, Experiment& experiment) {
  if (!bound_) throw RuntimeFailure("pid: run_experiment() called before bind()");
  return ZieglerNicholsTuner(params_, info_, channels_).run_joint(index, experiment);
}

Calibration PidController::conclude(std::span<const nlohmann::json> results) {
  if (!bound_) throw RuntimeFailure("pid: conclude() called before bind()");
  return ZieglerNicholsTuner(params_, info_, channels_).conclude(results);
}

std::optional<LinearGains> PidController::linear_gains(const std::string& channel) const {
  for (std::size_t j = 0; j < names_.size(); ++j)
    if (names_[j] == channel) return gains_[j];
  return std::nullopt;
}

}  // namespace simtune::pid
