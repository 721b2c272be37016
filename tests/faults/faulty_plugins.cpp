// Plugins that fail on purpose, one fault per lifecycle call, chosen by the parameter `fault`.
// With `fault: none` each is a working component (a first-order lag plant x' = (u - x) / tau, a
// P controller, an IAE objective, a random search), so a study with them runs and its results
// can be checked; with a fault it throws `message` (or a non-standard exception, or returns NaN,
// or sleeps, or crashes, or hangs) at the named call, from tick/ask `at` on.
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <random>
#include <stdexcept>
#include <thread>

#include "simtune/simtune.hpp"

namespace {

using simtune::Parameters;
using simtune::Schema;

// A throw that no `catch (const std::exception&)` sees.
struct NotAStdException {
  const char* what;
};

void add_fault_parameters(Schema& s, std::vector<std::string> faults) {
  faults.insert(faults.begin(), "none");
  s.choice("fault", "none", faults, "the call that fails");
  s.integer("at", 0, "first tick (plant/controller) or ask (optimizer) at which the fault fires")
      .with_bounds(0, std::nullopt);
  s.string("message", std::string("injected fault"), "text of the thrown exception");
  s.boolean("non_std", false, "throw a type not derived from std::exception");
  s.real("sleep", 0.005, "seconds per call for the slow_* faults")
      .with_unit("s")
      .with_bounds(0.0, 10.0);
}

class Fault {
 public:
  explicit Fault(const Parameters& p)
      : which_(p.string("fault")),
        at_(p.integer("at")),
        message_(p.string("message")),
        non_std_(p.boolean("non_std")),
        sleep_(p.real("sleep")) {}
  [[nodiscard]] bool is(const char* call) const { return which_ == call; }
  // Throws if `call` is the faulty one (calls made once per episode or trial).
  void maybe_throw(const char* call) const {
    if (which_ != call) return;
    if (non_std_) throw NotAStdException{message_.c_str()};
    throw std::runtime_error(message_);
  }
  // Throws if `call` is the faulty one and its `count` (tick or ask) has reached `at`.
  void maybe_throw(const char* call, std::int64_t count) const {
    if (count >= at_) maybe_throw(call);
  }
  [[nodiscard]] bool fires(const char* call, std::int64_t count) const {
    return which_ == call && count >= at_;
  }
  void maybe_sleep(const char* call, std::int64_t count) const {
    if (fires(call, count)) std::this_thread::sleep_for(std::chrono::duration<double>(sleep_));
  }

 private:
  std::string which_;
  std::int64_t at_;
  std::string message_;
  bool non_std_;
  double sleep_;
};

// fault.plant: x' = (u - x) / tau on one channel "x", reference 1 from t = 0, explicit Euler at
// 20 substeps per control period.
class FaultyPlant final : public simtune::Plant {
 public:
  static Schema schema() {
    Schema s;
    s.real("tau", 0.2, "time constant").with_unit("s").with_bounds(1e-3, 1e3);
    s.real("duration", 0.5, "episode length").with_unit("s").with_bounds(1e-3, 1e3);
    s.real("control_rate", 100.0, "control rate").with_unit("Hz").with_bounds(1.0, 1e4);
    s.path("reference_file", std::string(),
           "a file holding the reference as one number (a referenced input, like a scenario); "
           "empty: reference 1");
    add_fault_parameters(
        s, {"constructor", "reset", "observe", "step", "episode_stats", "nan_state", "slow_step"});
    return s;
  }
  explicit FaultyPlant(const Parameters& p) : fault_(p), tau_(p.real("tau")) {
    fault_.maybe_throw("constructor");
    if (const std::string& file = p.string("reference_file"); !file.empty()) {
      std::ifstream in(file);
      if (!(in >> reference_))
        throw simtune::ParameterError("reference_file", "no number in " + file);
    }
    info_.name = "fault.plant";
    info_.channels.push_back({"x", 10.0, -100.0, 100.0, 1e300});
    info_.control_period = 1.0 / p.real("control_rate");
    info_.duration = p.real("duration");
  }
  const simtune::PlantInfo& info() const override { return info_; }
  void reset(std::uint64_t) override {
    fault_.maybe_throw("reset");
    x_ = 0;
    tick_ = 0;
  }
  void observe(simtune::Observation& o) const override {
    fault_.maybe_throw("observe", tick_);
    o.time = static_cast<double>(tick_) * info_.control_period;
    o.q[0] = fault_.fires("nan_state", tick_) ? std::nan("") : x_;
    o.qd[0] = 0;
    o.q_ref[0] = reference_;
    o.qd_ref[0] = 0;
  }
  simtune::StepStatus step(std::span<const double> u) override {
    fault_.maybe_throw("step", tick_);
    fault_.maybe_sleep("slow_step", tick_);
    const double h = info_.control_period / 20;
    for (int i = 0; i < 20; ++i) x_ += h * (u[0] - x_) / tau_;
    ++tick_;
    return {};
  }
  nlohmann::json episode_stats() const override {
    fault_.maybe_throw("episode_stats");
    return {{"ticks", tick_}};
  }

 private:
  Fault fault_;
  double tau_;
  double reference_ = 1.0;
  simtune::PlantInfo info_;
  double x_ = 0;
  std::int64_t tick_ = 0;
};

// fault.controller: u = kp (q_ref - q).
class FaultyController final : public simtune::Controller, public simtune::Calibratable {
 public:
  static Schema schema() {
    Schema s;
    s.real("kp", 2.0, "proportional gain").make_tunable();
    add_fault_parameters(s, {"constructor", "bind", "reset", "update", "telemetry", "calibrate",
                             "nan_effort", "slow_update", "crash", "hang"});
    return s;
  }
  explicit FaultyController(const Parameters& p) : fault_(p), params_(p), kp_(p.real("kp")) {
    fault_.maybe_throw("constructor");
  }
  void bind(const simtune::PlantInfo&, std::span<const std::size_t> channels) override {
    fault_.maybe_throw("bind");
    channels_.assign(channels.begin(), channels.end());
  }
  void reset() override {
    fault_.maybe_throw("reset");
    tick_ = 0;
  }
  void update(const simtune::Observation& o, std::span<double> effort) override {
    fault_.maybe_throw("update", tick_);
    fault_.maybe_sleep("slow_update", tick_);
    // What no in-process handler can contain; only --isolate can (isolated_executor.hpp).
    if (fault_.fires("crash", tick_)) std::raise(SIGSEGV);
    while (fault_.fires("hang", tick_)) std::this_thread::sleep_for(std::chrono::seconds(1));
    const bool nan = fault_.fires("nan_effort", tick_);
    for (std::size_t c : channels_) effort[c] = nan ? std::nan("") : kp_ * (o.q_ref[c] - o.q[c]);
    ++tick_;
  }
  std::vector<std::string> telemetry_names() const override { return {"fault.kp"}; }
  void telemetry(std::span<double> out) const override {
    fault_.maybe_throw("telemetry", tick_);
    out[0] = kp_;
  }
  simtune::Calibratable* calibratable() override { return this; }
  bool needs_calibration() const override { return fault_.is("calibrate"); }
  nlohmann::json run_experiment(std::size_t, simtune::Experiment& experiment) override {
    // Two experiment episodes first, as a real calibration would run, then the fault.
    auto plant = experiment.make_plant();
    plant->reset(experiment.seed());
    plant->reset(experiment.seed());
    fault_.maybe_throw("calibrate");
    return nlohmann::json::object();
  }
  simtune::Calibration conclude(std::span<const nlohmann::json>) override { return {params_, {}}; }

 private:
  Fault fault_;
  Parameters params_;
  double kp_;
  std::vector<std::size_t> channels_;
  std::int64_t tick_ = 0;
};

// fault.objective: integral of |q - q_ref| (rectangle rule).
class FaultyObjective final : public simtune::Objective {
 public:
  static Schema schema() {
    Schema s;
    add_fault_parameters(s, {"constructor", "evaluate", "nan_cost", "inf_cost"});
    return s;
  }
  explicit FaultyObjective(const Parameters& p) : fault_(p) { fault_.maybe_throw("constructor"); }
  simtune::Score evaluate(const simtune::Trace& t) const override {
    fault_.maybe_throw("evaluate");
    simtune::Score s;
    for (std::size_t c = 0; c < t.channels.size(); ++c)
      for (std::size_t k = 0; k < t.size(); ++k)
        s.cost += t.control_period * std::abs(t.q[c][k] - t.q_ref[c][k]);
    if (fault_.is("nan_cost")) s.cost = std::nan("");
    if (fault_.is("inf_cost")) s.cost = INFINITY;
    s.metrics["iae"] = s.cost;
    return s;
  }

 private:
  Fault fault_;
};

// fault.optimizer: uniform random search, initial guesses first.
class FaultyOptimizer final : public simtune::Optimizer {
 public:
  static Schema schema() {
    Schema s;
    add_fault_parameters(s, {"constructor", "begin", "ask", "tell"});
    return s;
  }
  explicit FaultyOptimizer(const Parameters& p) : fault_(p) { fault_.maybe_throw("constructor"); }
  void begin(const simtune::SearchSpace& space, std::size_t, std::uint64_t seed) override {
    fault_.maybe_throw("begin");
    space_ = space;
    rng_.seed(seed);
    asked_ = 0;
    told_ = 0;
  }
  std::vector<double> ask() override {
    fault_.maybe_throw("ask", static_cast<std::int64_t>(asked_));
    if (asked_ < space_.initial_guesses.size()) return space_.initial_guesses[asked_++];
    ++asked_;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<double> x(space_.size());
    for (auto& v : x) v = u(rng_);
    return x;
  }
  void tell(std::span<const double>, const simtune::Outcome&) override {
    fault_.maybe_throw("tell", static_cast<std::int64_t>(told_++));
  }

 private:
  Fault fault_;
  simtune::SearchSpace space_;
  std::mt19937_64 rng_;
  std::size_t asked_ = 0;
  std::size_t told_ = 0;
};

}  // namespace

SIMTUNE_REGISTER_PLANT(FaultyPlant, "fault.plant", "1.0.0", "First-order lag with injected faults");
SIMTUNE_REGISTER_CONTROLLER(FaultyController, "fault.controller", "1.0.0",
                            "P controller with injected faults");
SIMTUNE_REGISTER_OBJECTIVE(FaultyObjective, "fault.objective", "1.0.0", "IAE with injected faults");
SIMTUNE_REGISTER_OPTIMIZER(FaultyOptimizer, "fault.optimizer", "1.0.0",
                           "Random search with injected faults");
SIMTUNE_PLUGIN_LIBRARY("faulty_plugins")
