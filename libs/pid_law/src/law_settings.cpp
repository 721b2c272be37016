#include "law_settings.hpp"

#include <cmath>
#include <limits>

#include "simtune/error.hpp"

namespace simtune::pid_law {

void add_law_parameters(Schema& s) {
  s.choice("derivative.on", "error", {"error", "measurement"},
           "differentiate the error r - y, or -y only (no set-point kick)");
  s.choice("derivative.source", "difference", {"difference", "measured_rate"},
           "backward difference of the position signal, or the plant's measured rate (qd)");
  s.real_list("derivative.time_constant", std::vector<double>{0.0},
              "derivative filter time constant Tf; 0 = no filter")
      .with_unit("s")
      .with_bounds(0.0, std::nullopt);
  s.real_list("derivative.n", std::vector<double>{0.0},
              "derivative filter as N: Tf = Td / N = kd / (kp N); 0 = use time_constant")
      .with_bounds(0.0, std::nullopt);
  s.real_list("output_limit", std::vector<double>{},
              "symmetric output saturation; empty = the joint's effort limit")
      .with_unit("effort")
      .with_bounds(0.0, std::nullopt);
  s.choice("antiwindup.method", "none", {"none", "clamping", "back_calculation"},
           "integrator anti-windup under output saturation");
  s.real_list("antiwindup.tracking_time", std::vector<double>{},
              "back-calculation tracking time Tt; empty = sqrt(Ti Td), or Ti when Td = 0")
      .with_unit("s")
      .with_bounds(0.0, std::nullopt);
  s.real_list("integral.limit", std::vector<double>{},
              "bound on the integral term |I|; empty = no bound")
      .with_unit("effort")
      .with_bounds(0.0, std::nullopt);
  s.real_list("integral.initial", std::vector<double>{0.0},
              "value of the integral term after reset (e.g. the operating-point effort)")
      .with_unit("effort");
  s.real_list("feed_forward.constant", std::vector<double>{0.0},
              "constant effort added to the output (e.g. a known load)")
      .with_unit("effort");
  s.real_list("feed_forward.velocity", std::vector<double>{0.0},
              "gain on the reference rate qd_ref added to the output")
      .with_unit("effort*s/position");
  s.boolean("bumpless_reset", true,
            "after reset the first tick differentiates from the current signal (no derivative "
            "spike); false = from 0");
}

std::vector<double> optional_reals_for(const Parameters& params, const std::string& name,
                                       std::size_t n, double when_empty) {
  const auto& entry = params.entry(name);
  if (const auto* v = std::get_if<std::vector<double>>(&entry.value); v && v->empty())
    return std::vector<double>(n, when_empty);
  return params.reals_for(name, n);
}

std::vector<std::string> owned_names(const PlantInfo& info, std::span<const std::size_t> channels) {
  std::vector<std::string> names;
  names.reserve(channels.size());
  for (auto c : channels) names.push_back(info.channels.at(c).name);
  return names;
}

std::vector<LawSettings> read_law_settings(const Parameters& params, const PlantInfo& info,
                                           std::span<const std::size_t> channels,
                                           std::span<const LinearGains> nominal) {
  const std::size_t n = channels.size();
  constexpr double kNone = std::numeric_limits<double>::infinity();
  const auto tf = params.reals_for("derivative.time_constant", n);
  const auto filter_n = params.reals_for("derivative.n", n);
  const auto output_limit = optional_reals_for(params, "output_limit", n, -1.0);
  const auto tracking = optional_reals_for(params, "antiwindup.tracking_time", n, -1.0);
  const auto integral_limit = optional_reals_for(params, "integral.limit", n, kNone);
  const auto integral_initial = params.reals_for("integral.initial", n);
  const auto ff_constant = params.reals_for("feed_forward.constant", n);
  const auto ff_velocity = params.reals_for("feed_forward.velocity", n);
  const auto& on = params.string("derivative.on");
  const auto& source = params.string("derivative.source");
  const auto& aw = params.string("antiwindup.method");
  const bool bumpless = params.boolean("bumpless_reset");

  std::vector<LawSettings> out(n);
  for (std::size_t j = 0; j < n; ++j) {
    const auto& channel = info.channels.at(channels[j]);
    const auto& g = nominal[j];
    LawSettings& s = out[j];
    s.period = info.control_period;
    s.derivative_on = on == "measurement" ? DerivativeOn::kMeasurement : DerivativeOn::kError;
    s.derivative_source =
        source == "measured_rate" ? DerivativeSource::kMeasuredRate : DerivativeSource::kDifference;
    if (tf[j] > 0 && filter_n[j] > 0)
      throw ParameterError("derivative.n",
                           "give either derivative.time_constant or derivative.n "
                           "for joint '" +
                               channel.name + "', not both");
    s.filter_time = tf[j];
    if (filter_n[j] > 0) {
      if (g.kp <= 0)
        throw ParameterError("derivative.n",
                             "derivative.n needs kp > 0 (Tf = kd / (kp N)) for "
                             "joint '" +
                                 channel.name + "'");
      s.filter_time = g.kd / (g.kp * filter_n[j]);
    }
    s.output_limit = output_limit[j] < 0 ? channel.effort_limit : output_limit[j];
    s.integral_limit = integral_limit[j];
    s.integral_initial = integral_initial[j];
    s.feed_forward_constant = ff_constant[j];
    s.feed_forward_velocity = ff_velocity[j];
    s.derivative_kick_free = bumpless;
    s.anti_windup = aw == "clamping"           ? AntiWindup::kClamping
                    : aw == "back_calculation" ? AntiWindup::kBackCalculation
                                               : AntiWindup::kNone;
    if (tracking[j] > 0) {
      s.tracking_time = tracking[j];
    } else if (g.kp > 0 && g.ki > 0) {
      const double ti = g.kp / g.ki;
      const double td = g.kd / g.kp;
      s.tracking_time = td > 0 ? std::sqrt(ti * td) : ti;
    } else {
      s.tracking_time = 10 * info.control_period;  // integral-only or no integral: fast tracking
    }
    if (s.anti_windup == AntiWindup::kBackCalculation && !(s.tracking_time > 0))
      throw ParameterError(
          "antiwindup.tracking_time",
          "back-calculation needs a positive tracking time for joint '" + channel.name + "'");
  }
  return out;
}

}  // namespace simtune::pid_law
