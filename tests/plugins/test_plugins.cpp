// Test plugins. test.oscillator: a mass-spring-damper m x'' + c x' + k x = u, integrated with
// classical RK4 at a fine internal step, so the episode loop can be checked against the closed-form
// solution.
#include <cmath>
#include <random>

#include "simtune/simtune.hpp"

namespace {

class OscillatorPlant final : public simtune::Plant {
 public:
  static simtune::Schema schema() {
    simtune::Schema s;
    s.real("mass", 1.0, "moving mass").with_unit("kg").with_bounds(1e-9, std::nullopt);
    s.real("stiffness", 4.0, "spring constant").with_unit("N/m").with_bounds(0.0, std::nullopt);
    s.real("damping", 0.4, "viscous damping").with_unit("N*s/m").with_bounds(0.0, std::nullopt);
    s.real("x0", 1.0, "initial position").with_unit("m");
    s.real("reference", 0.0, "constant position reference").with_unit("m");
    s.real("duration", 5.0, "episode length").with_unit("s").with_bounds(1e-3, 1e4);
    s.real("control_rate", 100.0, "control rate").with_unit("Hz").with_bounds(1.0, 1e6);
    s.real("effort_limit", 100.0, "force limit").with_unit("N").with_bounds(1e-9, std::nullopt);
    s.integer("substeps", 50, "RK4 steps per control period").with_bounds(1, 100000);
    return s;
  }
  explicit OscillatorPlant(const simtune::Parameters& p)
      : m_(p.real("mass")),
        k_(p.real("stiffness")),
        c_(p.real("damping")),
        x0_(p.real("x0")),
        ref_(p.real("reference")),
        substeps_(p.integer("substeps")) {
    info_.name = "test.oscillator";
    info_.channels.push_back({"x", p.real("effort_limit"), -1e3, 1e3, 1e300});
    info_.control_period = 1.0 / p.real("control_rate");
    info_.duration = p.real("duration");
    info_.extra_names = {"energy"};
    info_.events = {{0.0, "start"}};
  }
  const simtune::PlantInfo& info() const override { return info_; }
  void reset(std::uint64_t) override {
    x_ = x0_;
    v_ = 0;
    t_ = 0;
  }
  void observe(simtune::Observation& o) const override {
    o.time = t_;
    o.q[0] = x_;
    o.qd[0] = v_;
    o.q_ref[0] = ref_;
    o.qd_ref[0] = 0;
    o.extras[0] = 0.5 * m_ * v_ * v_ + 0.5 * k_ * x_ * x_;
  }
  simtune::StepStatus step(std::span<const double> u) override {
    const double h = info_.control_period / static_cast<double>(substeps_);
    auto acc = [&](double x, double v) { return (u[0] - c_ * v - k_ * x) / m_; };
    for (std::int64_t i = 0; i < substeps_; ++i) {
      const double k1x = v_, k1v = acc(x_, v_);
      const double k2x = v_ + 0.5 * h * k1v, k2v = acc(x_ + 0.5 * h * k1x, v_ + 0.5 * h * k1v);
      const double k3x = v_ + 0.5 * h * k2v, k3v = acc(x_ + 0.5 * h * k2x, v_ + 0.5 * h * k2v);
      const double k4x = v_ + h * k3v, k4v = acc(x_ + h * k3x, v_ + h * k3v);
      x_ += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
      v_ += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
    t_ += info_.control_period;
    if (!std::isfinite(x_) || !std::isfinite(v_)) return {simtune::StepCode::kNonFinite, "x"};
    return {};
  }

 private:
  simtune::PlantInfo info_;
  double m_, k_, c_, x0_, ref_;
  std::int64_t substeps_;
  double x_ = 0, v_ = 0, t_ = 0;
};

// test.pd: u = kp e + kd (0 - v) + bias; bias lets tests apply a constant force.
class PdController final : public simtune::Controller, public simtune::ExposesLinearGains {
 public:
  static simtune::Schema schema() {
    simtune::Schema s;
    s.real_list("kp", std::vector<double>{0.0}, "proportional gain").make_tunable();
    s.real_list("kd", std::vector<double>{0.0}, "derivative gain").make_tunable();
    s.real("bias", 0.0, "constant added effort").with_unit("N");
    s.boolean("throw_on_update", false, "fault injection: throw from update()");
    s.boolean("nan_on_update", false, "fault injection: return NaN efforts");
    return s;
  }
  explicit PdController(const simtune::Parameters& p)
      : params_(p),
        bias_(p.real("bias")),
        throw_(p.boolean("throw_on_update")),
        nan_(p.boolean("nan_on_update")) {
    if (p.reals("kp").size() > 1 && p.reals("kd").size() != p.reals("kp").size())
      throw simtune::ParameterError("kd", "kd must have as many values as kp");
  }
  void bind(const simtune::PlantInfo&, std::span<const std::size_t> channels) override {
    channels_.assign(channels.begin(), channels.end());
    kp_ = params_.reals_for("kp", channels_.size());
    kd_ = params_.reals_for("kd", channels_.size());
  }
  void reset() override {}
  void update(const simtune::Observation& o, std::span<double> effort) override {
    if (throw_) throw std::runtime_error("injected fault");
    for (std::size_t i = 0; i < channels_.size(); ++i) {
      const std::size_t c = channels_[i];
      effort[c] = nan_ ? std::nan("") : kp_[i] * (o.q_ref[c] - o.q[c]) - kd_[i] * o.qd[c] + bias_;
    }
  }
  const simtune::ExposesLinearGains* linear_gains_source() const override { return this; }
  std::optional<simtune::LinearGains> linear_gains(const std::string&) const override {
    return simtune::LinearGains{kp_.empty() ? 0 : kp_[0], 0.0, kd_.empty() ? 0 : kd_[0]};
  }

 private:
  simtune::Parameters params_;
  double bias_;
  bool throw_, nan_;
  std::vector<std::size_t> channels_;
  std::vector<double> kp_, kd_;
};

// test.scaled_pd: u = scale (base_kp e - base_kd v); base_kp and base_kd are seeded from the
// linear gains of the controller it replaces (names no first-party plugin uses, so that a test
// can show the core writes them by `seeded_by` alone).
class ScaledPdController final : public simtune::Controller {
 public:
  static simtune::Schema schema() {
    simtune::Schema s;
    s.real("scale", 1.0, "multiplies both seeded gains").make_tunable();
    s.real("base_kp", 0.0, "seeded proportional gain").with_seeded_by("kp");
    s.real("base_kd", 0.0, "seeded derivative gain").with_seeded_by("kd");
    return s;
  }
  explicit ScaledPdController(const simtune::Parameters& p)
      : kp_(p.real("scale") * p.real("base_kp")), kd_(p.real("scale") * p.real("base_kd")) {}
  void bind(const simtune::PlantInfo&, std::span<const std::size_t> channels) override {
    channels_.assign(channels.begin(), channels.end());
  }
  void reset() override {}
  void update(const simtune::Observation& o, std::span<double> effort) override {
    for (std::size_t c : channels_) effort[c] = kp_ * (o.q_ref[c] - o.q[c]) - kd_ * o.qd[c];
  }

 private:
  double kp_, kd_;
  std::vector<std::size_t> channels_;
};

// test.iae: integral of |q - q_ref| over all channels (rectangle rule on recorded samples).
class IaeObjective final : public simtune::Objective {
 public:
  static simtune::Schema schema() {
    simtune::Schema s;
    s.real("effort_weight", 0.0, "weight of the integral of effort squared");
    return s;
  }
  explicit IaeObjective(const simtune::Parameters& p) : w_(p.real("effort_weight")) {}
  simtune::Score evaluate(const simtune::Trace& t) const override {
    simtune::Score s;
    const double dt = t.size() > 1 ? t.time[1] - t.time[0] : 0.0;
    for (std::size_t c = 0; c < t.channels.size(); ++c)
      for (std::size_t k = 0; k < t.size(); ++k)
        s.cost += dt * (std::abs(t.q[c][k] - t.q_ref[c][k]) + w_ * t.effort[c][k] * t.effort[c][k]);
    s.metrics["iae"] = s.cost;
    return s;
  }

 private:
  double w_;
};

// test.random: uniform random search that evaluates the space's initial guesses first.
class RandomOptimizer final : public simtune::Optimizer {
 public:
  static simtune::Schema schema() {
    simtune::Schema s;
    s.boolean("throw_on_ask", false, "fault injection: throw from ask()");
    return s;
  }
  explicit RandomOptimizer(const simtune::Parameters& p) : throw_(p.boolean("throw_on_ask")) {}
  void begin(const simtune::SearchSpace& space, std::size_t, std::uint64_t seed) override {
    space_ = space;
    rng_.seed(seed);
    asked_ = 0;
  }
  std::vector<double> ask() override {
    if (throw_) throw std::runtime_error("injected optimizer fault");
    if (asked_ < space_.initial_guesses.size()) return space_.initial_guesses[asked_++];
    ++asked_;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<double> x(space_.size());
    for (auto& v : x) v = u(rng_);
    return x;
  }
  void tell(std::span<const double>, const simtune::Outcome&) override {}

 private:
  bool throw_;
  simtune::SearchSpace space_;
  std::mt19937_64 rng_;
  std::size_t asked_ = 0;
};

}  // namespace

SIMTUNE_REGISTER_OPTIMIZER(RandomOptimizer, "test.random", "1.0.0", "Random search (for tests)");
SIMTUNE_REGISTER_PLANT(OscillatorPlant, "test.oscillator", "1.0.0",
                       "Mass-spring-damper with RK4 (for tests)");
SIMTUNE_REGISTER_CONTROLLER(PdController, "test.pd", "1.0.0", "PD with bias (for tests)");
SIMTUNE_REGISTER_CONTROLLER(ScaledPdController, "test.scaled_pd", "1.0.0",
                            "PD scaling gains seeded from the replaced controller (for tests)");
SIMTUNE_REGISTER_OBJECTIVE(IaeObjective, "test.iae", "1.0.0", "Integral of absolute error");
SIMTUNE_PLUGIN_LIBRARY("test_plugins")
