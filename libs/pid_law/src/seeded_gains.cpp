#include "seeded_gains.hpp"

#include "simtune/error.hpp"

namespace simtune::pid_law {

void add_seeded_gain_parameters(Schema& s) {
  s.real_list("kp", std::vector<double>{0.0},
              "proportional gain per joint (absolute, or a multiple of init.kp when relative)")
      .with_unit("effort/position")
      .with_bounds(0.0, std::nullopt)
      .make_tunable(Scale::kLog)
      .with_relative_to("kp");
  s.real_list("ki", std::vector<double>{0.0},
              "integral gain per joint (absolute, or a multiple of init.ki when relative)")
      .with_unit("effort/(position*s)")
      .with_bounds(0.0, std::nullopt)
      .make_tunable(Scale::kLog)
      .with_relative_to("ki");
  s.real_list("kd", std::vector<double>{0.0},
              "derivative gain per joint (absolute, or a multiple of init.kd when relative)")
      .with_unit("effort*s/position")
      .with_bounds(0.0, std::nullopt)
      .make_tunable(Scale::kLog)
      .with_relative_to("kd");
  s.real_list("init.kp", std::vector<double>{0.0},
              "the joint's linear (e.g. Ziegler-Nichols) kp that a relative kp multiplies")
      .with_unit("effort/position")
      .with_bounds(0.0, std::nullopt)
      .with_seeded_by("kp");
  s.real_list("init.ki", std::vector<double>{0.0}, "the joint's linear ki (relative ki)")
      .with_unit("effort/(position*s)")
      .with_bounds(0.0, std::nullopt)
      .with_seeded_by("ki");
  s.real_list("init.kd", std::vector<double>{0.0}, "the joint's linear kd (relative kd)")
      .with_unit("effort*s/position")
      .with_bounds(0.0, std::nullopt)
      .with_seeded_by("kd");
  s.boolean("relative", false, "kp, ki, kd are multiples of init.kp, init.ki, init.kd");
}

std::vector<LinearGains> read_seeded_gains(const Parameters& p,
                                           std::span<const std::string> joint_names) {
  const std::size_t n = joint_names.size();
  const auto kp = p.reals_for("kp", n);
  const auto ki = p.reals_for("ki", n);
  const auto kd = p.reals_for("kd", n);
  const bool relative = p.boolean("relative");
  std::vector<LinearGains> gains(n);
  if (!relative) {
    for (std::size_t j = 0; j < n; ++j) gains[j] = {kp[j], ki[j], kd[j]};
    return gains;
  }
  const auto init_kp = p.reals_for("init.kp", n);
  const auto init_ki = p.reals_for("init.ki", n);
  const auto init_kd = p.reals_for("init.kd", n);
  for (std::size_t j = 0; j < n; ++j) {
    const auto need = [&](const char* key, double seed, double factor) {
      if (factor > 0 && !(seed > 0))
        throw ParameterError(key, std::string("relative gains need ") + key + " > 0 for joint '" +
                                      joint_names[j] +
                                      "' (pass the joint's linear, e.g. Ziegler-Nichols, gains)");
    };
    need("init.kp", init_kp[j], kp[j]);
    need("init.ki", init_ki[j], ki[j]);
    need("init.kd", init_kd[j], kd[j]);
    gains[j] = {kp[j] * init_kp[j], ki[j] * init_ki[j], kd[j] * init_kd[j]};
  }
  return gains;
}

}  // namespace simtune::pid_law
