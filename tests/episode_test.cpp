// The episode loop on a damped oscillator against its closed-form solution, and every way an
// episode can fail, each as a failed outcome with its reason.
#include "episode/episode.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace simtune {
namespace {

struct Rig {
  std::unique_ptr<Registry> registry = testing::test_registry();
  Instance<Plant> plant;
  ControllerSet controllers;

  Rig(Parameters plant_given, Parameters pd_given) {
    const auto& pr = registry->find(SIMTUNE_KIND_PLANT, "test.oscillator");
    plant = registry->create<Plant>(pr, complete(pr.schema, std::move(plant_given)));
    const auto& cr = registry->find(SIMTUNE_KIND_CONTROLLER, "test.pd");
    controllers.add(
        "test.pd", registry->create<Controller>(cr, complete(cr.schema, std::move(pd_given))), {0});
    controllers.bind(plant->info());
  }
};

Parameters params(std::initializer_list<std::pair<const char*, Value>> values) {
  Parameters p;
  for (const auto& [k, v] : values) p.set(k, v);
  return p;
}

// x(t) for m x'' + c x' + k x = F, x(0) = x0, x'(0) = 0 (underdamped).
double analytic(double t, double m, double c, double k, double x0, double force) {
  const double wn = std::sqrt(k / m), zeta = c / (2 * std::sqrt(k * m));
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  const double xs = force / k;
  return xs + (x0 - xs) * std::exp(-zeta * wn * t) *
                  (std::cos(wd * t) + zeta * wn / wd * std::sin(wd * t));
}

TEST(Episode, FreeAndForcedOscillatorMatchClosedForm) {
  for (double force : {0.0, 2.5}) {
    Rig rig(params({{"duration", 5.0}}), params({{"bias", force}}));
    Trace trace;
    EpisodeOptions opts;
    prepare_trace(trace, rig.plant->info(), rig.controllers, opts);
    const auto result = run_episode(*rig.plant, rig.controllers, opts, 1, &trace);
    ASSERT_TRUE(result.ok) << result.message;
    ASSERT_EQ(trace.size(), 501u);  // t = 0, 0.01, ..., 5.0
    EXPECT_NEAR(trace.time.back(), 5.0, 1e-9);
    double worst = 0;
    for (std::size_t k = 0; k < trace.size(); ++k) {
      worst = std::max(
          worst, std::abs(trace.q[0][k] - analytic(trace.time[k], 1.0, 0.4, 4.0, 1.0, force)));
      EXPECT_DOUBLE_EQ(trace.effort[0][k], force);
    }
    EXPECT_LT(worst, 1e-9) << "force " << force;
  }
}

TEST(Episode, RecordsEveryKthSampleAndExtras) {
  Rig rig(params({{"duration", 1.0}, {"damping", 0.0}}), params({}));
  Trace trace;
  EpisodeOptions opts;
  opts.record_every = 10;
  prepare_trace(trace, rig.plant->info(), rig.controllers, opts);
  ASSERT_TRUE(run_episode(*rig.plant, rig.controllers, opts, 1, &trace).ok);
  ASSERT_EQ(trace.size(), 11u);
  EXPECT_NEAR(trace.time[1], 0.1, 1e-12);
  // Undamped and unforced: the energy extra is conserved.
  const std::size_t e = trace.extra_index("energy");
  ASSERT_LT(e, trace.extra_names.size());
  for (double v : trace.extras[e]) EXPECT_NEAR(v, 2.0, 1e-9);
}

TEST(Episode, UnstableGainsEndAsDivergedNotCrash) {
  Rig rig(params({{"duration", 50.0}, {"effort_limit", 1e9}}),
          params({{"kp", std::vector<double>{-50.0}}}));
  Trace trace;
  EpisodeOptions opts;
  prepare_trace(trace, rig.plant->info(), rig.controllers, opts);
  const auto r = run_episode(*rig.plant, rig.controllers, opts, 1, &trace);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.reason == FailureReason::kDiverged || r.reason == FailureReason::kSaturation ||
              r.reason == FailureReason::kNonFinite)
      << to_string(r.reason);
  EXPECT_LT(r.end_time, 50.0);
}

// The loop's own divergence guard, for plants without one: a position more than
// episode.divergence_margin (default pi) beyond the channel's limits (the oscillator's are +-1e3)
// ends the episode as diverged; the spring pulls the mass inwards, so only the start can be out.
TEST(Episode, DivergenceMarginDefaultsToPiBeyondTheLimits) {
  const auto start_at = [](double x0, const EpisodeOptions& opts) {
    Rig rig(params({{"duration", 0.05}, {"stiffness", 0.0}, {"damping", 0.0}, {"x0", x0}}),
            params({{"kp", std::vector<double>{0.0}}, {"kd", std::vector<double>{0.0}}}));
    return run_episode(*rig.plant, rig.controllers, opts, 1, nullptr);
  };
  const EpisodeOptions defaults;
  EXPECT_TRUE(start_at(1e3 + 3.14, defaults).ok);
  const auto out = start_at(1e3 + 3.15, defaults);
  EXPECT_EQ(out.reason, FailureReason::kDiverged) << out.message;
  EXPECT_NE(out.message.find("far outside its limits"), std::string::npos) << out.message;
  EXPECT_EQ(start_at(-1e3 - 3.15, defaults).reason, FailureReason::kDiverged);
  EpisodeOptions wider;
  wider.divergence_margin = 4.0;
  EXPECT_TRUE(start_at(1e3 + 3.15, wider).ok);
}

TEST(Episode, SaturationBeyondTheAllowedTimeFails) {
  Rig rig(params({{"duration", 5.0}, {"effort_limit", 1.0}}), params({{"bias", 5.0}}));
  EpisodeOptions opts;
  opts.max_saturation_time = 0.5;
  const auto r = run_episode(*rig.plant, rig.controllers, opts, 1, nullptr);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.reason, FailureReason::kSaturation);
  EXPECT_NEAR(r.end_time, 0.51, 0.011);
}

TEST(Episode, ThrowingAndNanControllersAreNamedFailures) {
  {
    Rig rig(params({}), params({{"throw_on_update", true}}));
    const auto r = run_episode(*rig.plant, rig.controllers, EpisodeOptions{}, 1, nullptr);
    EXPECT_EQ(r.reason, FailureReason::kControllerError);
    EXPECT_NE(r.message.find("injected fault"), std::string::npos) << r.message;
  }
  {
    Rig rig(params({}), params({{"nan_on_update", true}}));
    const auto r = run_episode(*rig.plant, rig.controllers, EpisodeOptions{}, 1, nullptr);
    EXPECT_EQ(r.reason, FailureReason::kControllerError);
    EXPECT_NE(r.message.find("'test.pd' produced a non-finite effort"), std::string::npos)
        << r.message;
  }
}

TEST(Episode, WallTimeBudgetIsEnforced) {
  Rig rig(params({{"duration", 100.0}, {"substeps", std::int64_t{2000}}}), params({}));
  EpisodeOptions opts;
  opts.trial_timeout = 0.05;
  const auto r = run_episode(*rig.plant, rig.controllers, opts, 1, nullptr);
  EXPECT_EQ(r.reason, FailureReason::kTimeout);
  EXPECT_LT(r.end_time, 100.0);
}

TEST(ControllerSet, UnassignedChannelIsAnError) {
  auto registry = testing::test_registry();
  const auto& pr = registry->find(SIMTUNE_KIND_PLANT, "test.oscillator");
  auto plant = registry->create<Plant>(pr, complete(pr.schema, {}));
  ControllerSet empty;
  EXPECT_THROW(empty.bind(plant->info()), RuntimeFailure);
}

}  // namespace
}  // namespace simtune
