// Hostile trials: controller parameters far outside anything sensible, on the study's Simbody
// plant. Gains are drawn log-uniformly over six or more decades, time constants include zero and
// huge values, options are mixed at random, some combinations are invalid on purpose. Every trial
// must end — no crash, no hang (the episode loop enforces the spec's trial_timeout) — either with
// a finite cost or as a failure whose reason is one of the fixed FailureReason list, with a
// message. The counts per reason are printed for docs/reliability.md.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <random>
#include <string>

#include "plugin/registry.hpp"
#include "spec/spec.hpp"
#include "study/study.hpp"

namespace simtune {
namespace {

namespace fs = std::filesystem;

// Release: 1,000 trials. Under the sanitizers (every trial ~3x slower) fewer, so that CI stays in
// budget; SIMTUNE_HOSTILE_TRIALS in the environment overrides both for runs by hand.
std::size_t trial_count() {
  if (const char* env = std::getenv("SIMTUNE_HOSTILE_TRIALS")) return std::stoul(env);
  return SIMTUNE_HOSTILE_DEFAULT_TRIALS;
}

class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng_); }
  double log_uniform(double lo, double hi) { return std::exp(uniform(std::log(lo), std::log(hi))); }
  bool chance(double p) { return uniform(0, 1) < p; }
  // Zero with probability p_zero, else log-uniform over [lo, hi].
  double zero_or(double p_zero, double lo, double hi) {
    return chance(p_zero) ? 0.0 : log_uniform(lo, hi);
  }
  std::vector<double> per_joint(std::size_t n, double p_zero, double lo, double hi) {
    std::vector<double> v(n);
    for (auto& x : v) x = zero_or(p_zero, lo, hi);
    return v;
  }
  template <class T>
  const T& pick(const std::vector<T>& options) {
    return options[std::uniform_int_distribution<std::size_t>(0, options.size() - 1)(rng_)];
  }

 private:
  std::mt19937_64 rng_;
};

// The options both controllers share (libs/pid_law): derivative filter, output limit,
// anti-windup, integral bounds, feed-forward.
void draw_law(Draw& d, std::size_t n, Parameters& p) {
  p.set("derivative.on", d.pick<std::string>({"error", "measurement"}));
  p.set("derivative.source", d.pick<std::string>({"difference", "measured_rate"}));
  if (d.chance(0.5))
    p.set("derivative.time_constant", d.per_joint(n, 0.3, 1e-7, 1e4));
  else
    p.set("derivative.n", d.per_joint(n, 0.3, 1e-3, 1e4));
  if (d.chance(0.5)) p.set("output_limit", d.per_joint(n, 0.1, 1e-3, 1e6));
  p.set("antiwindup.method", d.pick<std::string>({"none", "clamping", "back_calculation"}));
  if (d.chance(0.5)) p.set("antiwindup.tracking_time", d.per_joint(n, 0.2, 1e-7, 1e5));
  if (d.chance(0.3)) p.set("integral.limit", d.per_joint(n, 0.2, 1e-3, 1e6));
  if (d.chance(0.2)) p.set("integral.initial", std::vector<double>(n, d.uniform(-1e3, 1e3)));
  if (d.chance(0.2)) p.set("feed_forward.velocity", d.per_joint(n, 0.3, 1e-3, 1e4));
  p.set("bumpless_reset", d.chance(0.5));
}

void draw_pid(Draw& d, std::size_t n, Parameters& p) {
  p.set("kp", d.per_joint(n, 0.05, 1e-2, 1e5));
  p.set("ki", d.per_joint(n, 0.3, 1e-3, 1e5));
  p.set("kd", d.per_joint(n, 0.2, 1e-4, 1e3));
  draw_law(d, n, p);
}

void draw_nonlinear_pid(Draw& d, std::size_t n, Parameters& p) {
  std::vector<double> lo = d.per_joint(n, 0.05, 1e-2, 1e5), hi = d.per_joint(n, 0.0, 1e-2, 1e5);
  // Mostly kp_min <= kp_max; one trial in ten keeps the draw as it is, which the plugin must
  // reject as invalid parameters rather than run.
  if (!d.chance(0.1))
    for (std::size_t j = 0; j < n; ++j)
      if (lo[j] > hi[j]) std::swap(lo[j], hi[j]);
  p.set("kp_min", lo);
  p.set("kp_max", hi);
  p.set("tau_p", d.per_joint(n, 0.2, 1e-3, 1e5));
  p.set("kd_max", d.per_joint(n, 0.2, 1e-4, 1e3));
  p.set("tau_d", d.per_joint(n, 0.2, 1e-3, 1e7));
  p.set("ki", d.per_joint(n, 0.3, 1e-3, 1e5));
  draw_law(d, n, p);
}

TEST(HostileTrials, WildParametersEndInAFiniteCostOrAListedFailure) {
  RegistryOptions ro;
  ro.plugin_paths = {SIMTUNE_HOSTILE_PLUGIN_DIR};
  ro.use_environment = false;
  ro.use_default_dirs = false;
  Registry registry(ro);
  registry.discover();
  const ValidatedSpec spec =
      validate_spec(load_spec(fs::path(SIMTUNE_HOSTILE_DIR) / "hostile_spec.yaml"), registry);
  ASSERT_GT(spec->episode.trial_timeout, 0) << "the test relies on the loop's wall-time budget";
  TrialFactory factory(spec, registry);
  const std::size_t n = factory.plant_info().channels.size();
  ASSERT_EQ(n, 6u);
  auto set_named = [&](const std::string& name) -> const ControllerSetSpec& {
    for (const auto& s : spec->controllers)
      if (s.name == name) return s;
    throw std::runtime_error("hostile_spec.yaml has no controller set " + name);
  };
  const ResolvedSet pid_set = factory.resolve(set_named("pid_all"));
  const ResolvedSet nlpid_set = factory.resolve(set_named("nonlinear_pid_all"));

  const std::size_t trials = trial_count();
  Draw draw(20261213);
  std::map<std::string, std::size_t> outcomes;  // "pid ok", "nonlinear_pid diverged", ...
  std::map<std::string, std::string> example;   // the first message of each kind of failure
  std::size_t finite = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < trials; ++i) {
    const bool linear = i % 2 == 0;
    ResolvedSet set = linear ? pid_set : nlpid_set;
    Parameters& p = set.members[0].params;
    if (linear)
      draw_pid(draw, n, p);
    else
      draw_nonlinear_pid(draw, n, p);
    // Values the schema itself refuses are the loader's business, not the episode's.
    bool schema_ok = true;
    for (const auto& ps : set.members[0].record->schema.params())
      if (p.has(ps.name) && !check_value(ps, p.entry(ps.name).value).empty()) schema_ok = false;
    ASSERT_TRUE(schema_ok) << "trial " << i << " drew a value outside the schema";

    const TrialResult r = factory.evaluate(set, 7, nullptr);
    const std::string who =
        std::string(linear ? "pid" : "nonlinear_pid") + " trial " + std::to_string(i) + ": ";
    if (r.outcome.ok) {
      ASSERT_TRUE(std::isfinite(r.outcome.cost)) << who << "ok with cost " << r.outcome.cost;
      ++finite;
      ++outcomes[std::string(linear ? "pid" : "nonlinear_pid") + " ok"];
    } else {
      const char* reason = to_string(r.outcome.reason);
      ASSERT_NE(r.outcome.reason, FailureReason::kNone) << who << r.outcome.message;
      ASSERT_TRUE(failure_reason_from_string(reason).has_value()) << who << reason;
      ASSERT_FALSE(r.outcome.message.empty()) << who << reason;
      const std::string kind = std::string(linear ? "pid " : "nonlinear_pid ") + reason;
      if (++outcomes[kind] == 1) example[kind] = r.outcome.message;
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "hostile trials: " << trials << " in " << wall << " s, " << finite
            << " with a finite cost\n";
  for (const auto& [what, count] : outcomes)
    std::cout << "  " << what << ": " << count
              << (example.count(what) ? " (e.g. " + example[what] + ")" : std::string()) << "\n";
  // Both controllers ran, and the draws were wild enough to reach both kinds of outcome.
  EXPECT_GT(outcomes["pid ok"] + outcomes["nonlinear_pid ok"], 0u);
  EXPECT_LT(finite, trials);
}

}  // namespace
}  // namespace simtune
