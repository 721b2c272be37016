#include "nonlinear_pid.hpp"

#include <algorithm>

#include "law_settings.hpp"
#include "simtune/error.hpp"

namespace simtune::nonlinear_pid {

Schema NonlinearPid::schema() {
  Schema s;
  s.real_list("kp_min", std::vector<double>{1.0},
              "Kp at e = 0 (absolute, or a multiple of init.kp when relative)")
      .with_unit("effort/position")
      .with_bounds(0.0, std::nullopt)
      .make_tunable()
      .with_relative_to("kp");
  s.real_list("kp_max", std::vector<double>{1.0},
              "Kp for large |e| (absolute, or a multiple of init.kp when relative)")
      .with_unit("effort/position")
      .with_bounds(0.0, std::nullopt)
      .make_tunable()
      .with_relative_to("kp");
  s.real_list("tau_p", std::vector<double>{1.0},
              "rate of Kp(e) = kp_max - (kp_max - kp_min) "
              "sech(tau_p e); 0 = Kp constant at kp_min")
      .with_unit("1/position")
      .with_bounds(0.0, 1e9)
      .make_tunable(Scale::kLog);
  s.real_list("kd_max", std::vector<double>{1.0},
              "Kd at e = 0 (absolute, or a multiple of init.kd when relative)")
      .with_unit("effort*s/position")
      .with_bounds(0.0, std::nullopt)
      .make_tunable()
      .with_relative_to("kd");
  s.real_list("tau_d", std::vector<double>{1.0},
              "width of Kd(e) = kd_max exp(-tau_d e^2); 0 = Kd constant at kd_max")
      .with_unit("1/position^2")
      .with_bounds(0.0, 1e9)
      .make_tunable(Scale::kLog);
  s.real_list("ki", std::vector<double>{},
              "constant integral gain (absolute, never relative); empty = init.ki")
      .with_unit("effort/(position*s)")
      .with_bounds(0.0, std::nullopt);
  s.real_list("init.kp", std::vector<double>{0.0},
              "the joint's linear (e.g. Ziegler-Nichols) kp that relative gains multiply")
      .with_unit("effort/position")
      .with_bounds(0.0, std::nullopt)
      .with_seeded_by("kp");
  s.real_list("init.ki", std::vector<double>{0.0}, "the joint's linear ki (default for ki)")
      .with_unit("effort/(position*s)")
      .with_bounds(0.0, std::nullopt)
      .with_seeded_by("ki");
  s.real_list("init.kd", std::vector<double>{0.0},
              "the joint's linear kd that relative kd_max multiplies")
      .with_unit("effort*s/position")
      .with_bounds(0.0, std::nullopt)
      .with_seeded_by("kd");
  s.boolean("relative", false, "kp_min, kp_max are multiples of init.kp and kd_max of init.kd");
  pid_law::add_law_parameters(s);
  return s;
}

namespace {
// kp_min <= kp_max for every joint; lists may be broadcast, so compare up to the longer one.
void check_order(const Parameters& p, std::size_t n_hint) {
  const auto& lo = p.reals("kp_min");
  const auto& hi = p.reals("kp_max");
  const std::size_t n = n_hint ? n_hint : std::max(lo.size(), hi.size());
  if (lo.size() > 1 && hi.size() > 1 && lo.size() != hi.size() && !n_hint) return;  // at bind
  for (std::size_t j = 0; j < n; ++j) {
    const double a = lo[lo.size() == 1 ? 0 : j], b = hi[hi.size() == 1 ? 0 : j];
    if (a > b)
      throw ParameterError("kp_min", "kp_min (" + std::to_string(a) + ") must not exceed kp_max (" +
                                         std::to_string(b) + ") (element " + std::to_string(j) +
                                         ")");
  }
}
}  // namespace

NonlinearPid::NonlinearPid(const Parameters& params) : params_(params) { check_order(params_, 0); }

void NonlinearPid::bind(const PlantInfo& info, std::span<const std::size_t> channels) {
  channels_.assign(channels.begin(), channels.end());
  names_ = pid_law::owned_names(info, channels);
  const std::size_t n = channels_.size();
  check_order(params_, n);
  const auto kp_min = params_.reals_for("kp_min", n);
  const auto kp_max = params_.reals_for("kp_max", n);
  const auto tau_p = params_.reals_for("tau_p", n);
  const auto kd_max = params_.reals_for("kd_max", n);
  const auto tau_d = params_.reals_for("tau_d", n);
  const auto init_kp = params_.reals_for("init.kp", n);
  const auto init_ki = params_.reals_for("init.ki", n);
  const auto init_kd = params_.reals_for("init.kd", n);
  const auto& ki_given = params_.reals("ki");
  const auto ki = ki_given.empty() ? init_ki : params_.reals_for("ki", n);
  const bool relative = params_.boolean("relative");

  shapes_.resize(n);
  std::vector<LinearGains> nominal(n);
  for (std::size_t j = 0; j < n; ++j) {
    if (relative && !(init_kp[j] > 0))
      throw ParameterError("init.kp", "relative gains need init.kp > 0 for joint '" + names_[j] +
                                          "' (pass the joint's Ziegler-Nichols gains)");
    if (relative && !(init_kd[j] > 0) && kd_max[j] > 0)
      throw ParameterError("init.kd",
                           "relative kd_max needs init.kd > 0 for joint '" + names_[j] + "'");
    GainShape& g = shapes_[j];
    const double kp_scale = relative ? init_kp[j] : 1.0;
    const double kd_scale = relative ? init_kd[j] : 1.0;
    g.kp_min = kp_min[j] * kp_scale;
    g.kp_max = kp_max[j] * kp_scale;
    g.tau_p = tau_p[j];
    g.kd_max = kd_max[j] * kd_scale;
    g.tau_d = tau_d[j];
    g.ki = ki[j];
    nominal[j] = {g.kp_min, g.ki, g.kd_max};
  }
  const auto settings = pid_law::read_law_settings(params_, info, channels_, nominal);
  laws_.clear();
  for (const auto& s : settings) laws_.emplace_back(s);
  terms_.assign(n, pid_law::LawTerms{});
  tick_gains_.assign(n, TickGains{});
}

void NonlinearPid::reset() {
  for (auto& law : laws_) law.reset();
  for (auto& t : terms_) t = pid_law::LawTerms{};
}

void NonlinearPid::update(const Observation& obs, std::span<double> effort) {
  for (std::size_t j = 0; j < channels_.size(); ++j) {
    const std::size_t c = channels_[j];
    const double e = obs.q_ref[c] - obs.q[c];
    const GainShape& g = shapes_[j];
    tick_gains_[j] = {kp_of(g, e), kd_of(g, e)};
    const pid_law::ChannelSignals signals{obs.q[c], obs.qd[c], obs.q_ref[c], obs.qd_ref[c]};
    terms_[j] = laws_[j].step(signals, tick_gains_[j].kp, g.ki, tick_gains_[j].kd);
    effort[c] = terms_[j].u;
  }
}

std::vector<std::string> NonlinearPid::telemetry_names() const {
  std::vector<std::string> names;
  for (const auto& n : names_)
    for (const char* suffix : {".e", ".kp", ".kd", ".p", ".i", ".d", ".u"})
      names.push_back(n + suffix);
  return names;
}

void NonlinearPid::telemetry(std::span<double> out) const {
  std::size_t k = 0;
  for (std::size_t j = 0; j < terms_.size(); ++j) {
    const auto& t = terms_[j];
    out[k++] = t.error;
    out[k++] = tick_gains_[j].kp;
    out[k++] = tick_gains_[j].kd;
    out[k++] = t.p;
    out[k++] = t.i;
    out[k++] = t.d;
    out[k++] = t.u;
  }
}

std::optional<LinearGains> NonlinearPid::linear_gains(const std::string& channel) const {
  for (std::size_t j = 0; j < names_.size(); ++j)
    if (names_[j] == channel)
      return LinearGains{shapes_[j].kp_min, shapes_[j].ki, shapes_[j].kd_max};
  return std::nullopt;
}

}  // namespace simtune::nonlinear_pid
