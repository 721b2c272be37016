// Known-answer tests of simtune/metrics.hpp: closed-form integrals, the analytic second-order step
// response, and signals whose peaks, RMS and saturated fraction follow from trigonometry.
#include "simtune/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "expect_throws.hpp"
#include "simtune/error.hpp"
#include "synthetic_trace.hpp"

namespace simtune {
namespace {

using testing::ChannelSignals;
using testing::synthetic_trace;

constexpr double kPi = std::numbers::pi;

// Unit-step response of w^2 / (s^2 + 2 zeta w s + w^2), zeta < 1 (any control textbook).
double second_order_step(double zeta, double omega, double t) {
  if (t <= 0) return 0;
  const double root = std::sqrt(1 - zeta * zeta);
  return 1 - std::exp(-zeta * omega * t) / root * std::sin(omega * root * t + std::acos(zeta));
}

// Root of f on [lo, hi] (f(lo), f(hi) of opposite signs) by bisection.
template <class F>
double bisect(F f, double lo, double hi) {
  const bool lo_negative = f(lo) < 0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if ((f(mid) < 0) == lo_negative)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(IntegralErrors, ExponentialDecayMatchesClosedForm) {
  // e(t) = q_ref - q = exp(-t): IAE = 1 - e^-T, ISE = (1 - e^-2T)/2, ITAE = 1 - (1 + T) e^-T.
  const double T = 30;
  const Trace trace = synthetic_trace(
      {{"j", [](double t) { return 1 - std::exp(-t); }, [](double) { return 1.0; }}}, 1e-3, T);
  EXPECT_NEAR(integral_absolute_error(trace, 0), 1 - std::exp(-T), 1e-6);
  EXPECT_NEAR(integral_squared_error(trace, 0), 0.5 * (1 - std::exp(-2 * T)), 1e-6);
  EXPECT_NEAR(integral_time_absolute_error(trace, 0), 1 - (1 + T) * std::exp(-T), 1e-6);
  EXPECT_NEAR(max_absolute_error(trace, 0), 1.0, 1e-12);
}

TEST(IntegralErrors, SignOfErrorDoesNotMatterAndSumsAreTotals) {
  const Trace trace = synthetic_trace(
      {{"up", [](double t) { return 1 - std::exp(-t); }, [](double) { return 1.0; }},
       {"down", [](double t) { return 1 + std::exp(-t); }, [](double) { return 1.0; }}},
      1e-3, 30);
  const auto m = standard_metrics(trace, MetricOptions{});
  EXPECT_NEAR(m.at("iae.up"), 1.0, 1e-6);
  EXPECT_NEAR(m.at("iae.down"), 1.0, 1e-6);
  EXPECT_NEAR(m.at("iae"), 2.0, 2e-6);
  EXPECT_NEAR(m.at("ise"), 1.0, 2e-6);
  EXPECT_NEAR(m.at("itae"), 2.0, 2e-6);
}

TEST(IntegralErrors, TrapezoidIsExactForLinearSignals) {
  EXPECT_DOUBLE_EQ(integrate_trapezoid({0, 1, 3}, {0, 1, 3}), 4.5);
  EXPECT_DOUBLE_EQ(integrate_trapezoid({0}, {5}), 0.0);
}

struct SecondOrderCase {
  double from, to;
};

class SecondOrderStep : public ::testing::TestWithParam<SecondOrderCase> {};

TEST_P(SecondOrderStep, OvershootRiseAndSettlingMatchAnalyticResponse) {
  const double zeta = 0.5, omega = 2.0, t_step = 1.0;
  const auto [from, to] = GetParam();
  const Trace trace = synthetic_trace(
      {{"j",
        [&](double t) { return from + (to - from) * second_order_step(zeta, omega, t - t_step); },
        [&](double t) { return t >= t_step ? to : from; }}},
      1e-3, 12.0);
  const MetricOptions options;
  const auto steps = detect_steps(trace, 0, options);
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_DOUBLE_EQ(steps[0].from, from);
  EXPECT_DOUBLE_EQ(steps[0].to, to);
  EXPECT_NEAR(trace.time[steps[0].start], t_step, 1e-9);
  EXPECT_EQ(steps[0].end, trace.size());

  const StepResponse r = analyse_step(trace, steps[0], options);
  // Textbook: overshoot exp(-pi zeta / sqrt(1 - zeta^2)) = 16.30 % for zeta = 0.5.
  const double expected_overshoot = std::exp(-kPi * zeta / std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(expected_overshoot, 0.1630, 5e-5);
  EXPECT_NEAR(r.overshoot, expected_overshoot, 1e-5);

  // Rise and settling times from the analytic response, found by bisection.
  auto y = [&](double t) { return second_order_step(zeta, omega, t); };
  const double t_peak = kPi / (omega * std::sqrt(1 - zeta * zeta));
  const double t10 = bisect([&](double t) { return y(t) - 0.1; }, 0, t_peak);
  const double t90 = bisect([&](double t) { return y(t) - 0.9; }, 0, t_peak);
  EXPECT_TRUE(r.rose);
  EXPECT_NEAR(r.rise_time, t90 - t10, 1e-5);
  // The last exit from the 2 % band: scan back from where the envelope is inside the band.
  const double envelope_inside = std::log(1 / (0.02 * std::sqrt(1 - zeta * zeta))) / (zeta * omega);
  double t_out = envelope_inside;
  while (std::abs(y(t_out) - 1) <= 0.02) t_out -= 1e-5;
  const double boundary = y(t_out) > 1 ? 1.02 : 0.98;
  const double t_settle = bisect([&](double t) { return y(t) - boundary; }, t_out, t_out + 1e-5);
  EXPECT_TRUE(r.settled);
  EXPECT_NEAR(r.settling_time, t_settle, 1e-5);
  EXPECT_LT(r.settling_time, 4.0 / (zeta * omega) + 0.1);  // the textbook 4 / (zeta w) estimate

  const auto m = standard_metrics(trace, options);
  EXPECT_EQ(m.at("steps.j"), 1.0);
  EXPECT_EQ(m.at("unsettled_steps.j"), 0.0);
  EXPECT_NEAR(m.at("overshoot.j"), expected_overshoot, 1e-5);
  EXPECT_NEAR(m.at("rise_time.j"), t90 - t10, 1e-5);
  EXPECT_NEAR(m.at("settling_time.j"), t_settle, 1e-5);
}

std::string case_name(const ::testing::TestParamInfo<SecondOrderCase>& info) {
  static const char* const kNames[] = {"UnitUp", "OffsetUp", "OffsetDown"};
  return kNames[info.index];
}

INSTANTIATE_TEST_SUITE_P(UpDownAndOffset, SecondOrderStep,
                         ::testing::Values(SecondOrderCase{0.0, 1.0}, SecondOrderCase{0.2, 0.7},
                                           SecondOrderCase{0.7, -0.3}),
                         case_name);

TEST(StepResponse, SettlingBandIsConfigurable) {
  // First-order response 1 - exp(-t / tau): settles into band b at tau * ln(1 / b).
  const double tau = 0.5;
  const Trace trace =
      synthetic_trace({{"j", [&](double t) { return t >= 1 ? 1 - std::exp(-(t - 1) / tau) : 0.0; },
                        [](double t) { return t >= 1 ? 1.0 : 0.0; }}},
                      1e-3, 8);
  MetricOptions options;
  for (double band : {0.02, 0.05}) {
    options.settling_band = band;
    const auto steps = detect_steps(trace, 0, options);
    ASSERT_EQ(steps.size(), 1u);
    const auto r = analyse_step(trace, steps[0], options);
    EXPECT_NEAR(r.settling_time, tau * std::log(1 / band), 1e-5);
    EXPECT_NEAR(r.rise_time, tau * std::log(9.0), 1e-5);  // ln(0.9/0.1)
    EXPECT_EQ(r.overshoot, 0.0);
  }
}

TEST(StepResponse, TwoStepsSplitTheTraceIntoWindows) {
  const Trace trace = synthetic_trace({{"j",
                                        [](double t) {
                                          if (t < 1) return 0.0;
                                          if (t < 6) return second_order_step(0.5, 2, t - 1);
                                          return second_order_step(0.5, 2, 5) *
                                                 (1 - second_order_step(0.5, 2, t - 6));
                                        },
                                        [](double t) { return t >= 1 && t < 6 ? 1.0 : 0.0; }}},
                                      1e-3, 12);
  const auto steps = detect_steps(trace, 0, MetricOptions{});
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[0].end, steps[1].start);
  EXPECT_NEAR(trace.time[steps[1].start], 6.0, 1e-9);
  EXPECT_DOUBLE_EQ(steps[1].from, 1.0);
  EXPECT_DOUBLE_EQ(steps[1].to, 0.0);
  // The step down starts from y(5) ~ 1, so its overshoot is close to the textbook value too.
  const auto r = analyse_step(trace, steps[1], MetricOptions{});
  EXPECT_NEAR(r.overshoot, 0.1630, 2e-3);
}

TEST(StepResponse, RampReferenceIsOneStepFromItsStart) {
  // Perfect tracking of a 0.1 s ramp from 0 to 1 starting at t = 1: the response enters the 2 %
  // band when the ramp reaches 0.98 (0.098 s) and rises 10-90 % in 0.08 s.
  auto ramp = [](double t) { return std::clamp((t - 1.0) / 0.1, 0.0, 1.0); };
  const Trace trace = synthetic_trace({{"j", ramp, ramp}}, 1e-3, 3);
  const auto steps = detect_steps(trace, 0, MetricOptions{});
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_NEAR(trace.time[steps[0].start], 1.001, 1e-9);  // the first sample off the old level
  const auto r = analyse_step(trace, steps[0], MetricOptions{});
  EXPECT_EQ(r.overshoot, 0.0);
  EXPECT_NEAR(r.rise_time, 0.08, 1e-6);
  EXPECT_NEAR(r.settling_time, 0.098 - 0.001, 1e-6);
}

TEST(StepResponse, UnsettledStepIsCensoredAtTheWindowEnd) {
  // tau = 10 s but only 4 s after the step: neither risen to 90 % nor settled.
  const Trace trace =
      synthetic_trace({{"j", [](double t) { return t >= 1 ? 1 - std::exp(-(t - 1) / 10) : 0.0; },
                        [](double t) { return t >= 1 ? 1.0 : 0.0; }}},
                      1e-3, 5);
  const auto steps = detect_steps(trace, 0, MetricOptions{});
  ASSERT_EQ(steps.size(), 1u);
  const auto r = analyse_step(trace, steps[0], MetricOptions{});
  EXPECT_FALSE(r.rose);
  EXPECT_FALSE(r.settled);
  EXPECT_NEAR(r.settling_time, 4.0, 1e-9);
  EXPECT_NEAR(r.rise_time, 4.0 - 10 * std::log(1 / 0.9), 1e-5);  // from the 10 % crossing
  EXPECT_EQ(standard_metrics(trace, MetricOptions{}).at("unsettled_steps.j"), 1.0);
}

TEST(StepResponse, SmallChangesAndConstantReferencesAreNotSteps) {
  const Trace trace = synthetic_trace(
      {{"flat", [](double) { return 0.3; }, [](double) { return 0.3; }},
       {"wiggle", [](double) { return 0.0; }, [](double t) { return t > 1 ? 1e-4 : 0.0; }}},
      1e-3, 2);
  const auto m = standard_metrics(trace, MetricOptions{});
  EXPECT_EQ(m.at("steps.flat"), 0.0);
  EXPECT_EQ(m.at("steps.wiggle"), 0.0);
  EXPECT_EQ(m.count("overshoot.flat"), 0u);
  EXPECT_EQ(m.count("settling_time.wiggle"), 0u);
}

TEST(StepResponse, EventsCanStartSteps) {
  // A reference that ramps slowly between events: with event detection the windows are the
  // intervals between events.
  Trace trace =
      synthetic_trace({{"j", [](double t) { return t; }, [](double t) { return t; }}}, 1e-3, 4);
  trace.events = {{1.0, "a"}, {3.0, "b"}};
  MetricOptions options;
  options.step_detection = StepDetection::kEvents;
  const auto steps = detect_steps(trace, 0, options);
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_NEAR(steps[0].from, 0.999, 1e-9);
  EXPECT_NEAR(steps[0].to, 2.999, 1e-9);
  EXPECT_NEAR(steps[1].to, 4.0, 1e-9);
  options.event_labels = {"b"};
  EXPECT_EQ(detect_steps(trace, 0, options).size(), 1u);
}

TEST(PeakErrorAfterEvents, TakesTheWindowMaximumPerLabel) {
  // e(t) = 0.1 sin(t): after t = 1 for 0.5 s the peak is 0.1 sin(1.5); after t = 3 for 1 s it is
  // |0.1 sin(4)| (|sin| dips through zero at pi and grows again).
  Trace trace = synthetic_trace(
      {{"j", [](double t) { return -0.1 * std::sin(t); }, [](double) { return 0.0; }}}, 1e-3, 6);
  trace.events = {{1.0, "base_stop"}, {3.0, "turn"}, {5.0, ""}};
  MetricOptions options;
  options.event_window = 0.5;
  auto peaks = peak_error_after_events(trace, 0, options);
  ASSERT_EQ(peaks.size(), 2u);
  EXPECT_NEAR(peaks.at("base_stop"), 0.1 * std::sin(1.5), 1e-9);
  options.event_window = 1.0;
  peaks = peak_error_after_events(trace, 0, options);
  EXPECT_NEAR(peaks.at("turn"), 0.1 * std::abs(std::sin(4.0)), 1e-9);
  const auto m = standard_metrics(trace, options);
  EXPECT_NEAR(m.at("peak_error_after.base_stop.j"), 0.1, 1e-6);  // sin peaks at pi/2 in [1, 2]
  EXPECT_NEAR(m.at("peak_error_after_events.j"), 0.1, 1e-6);
  options.event_labels = {"turn"};
  EXPECT_EQ(peak_error_after_events(trace, 0, options).size(), 1u);
  trace.events.clear();
  EXPECT_EQ(standard_metrics(trace, options).count("peak_error_after_events.j"), 0u);
}

TEST(Effort, PeakRmsAndSaturatedFractionOfSinusoids) {
  // u = 40 sin(2 pi t) over 3 whole periods: peak 40, RMS 40 / sqrt 2. The second channel is
  // 2 sin clipped at its limit 1: saturated where |sin| >= 0.9995 / 2, a fraction
  // 1 - (2 / pi) asin(0.49975) of the time.
  const double dt = 1e-4;
  Trace trace = synthetic_trace(
      {{"a", [](double) { return 0.0; }, [](double) { return 0.0; },
        [](double t) { return 40 * std::sin(2 * kPi * t); }, 150},
       {"b", [](double) { return 0.0; }, [](double) { return 0.0; },
        [](double t) { return std::clamp(2 * std::sin(2 * kPi * t), -1.0, 1.0); }, 1.0}},
      dt, 3 - dt);
  MetricOptions options;
  options.saturation_eps = 5e-4;
  EXPECT_NEAR(peak_effort(trace, 0), 40, 1e-6);
  EXPECT_NEAR(rms_effort(trace, 0), 40 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(*saturated_fraction(trace, 0, options), 0.0, 1e-12);
  EXPECT_NEAR(*saturated_fraction(trace, 1, options), 1 - 2 / kPi * std::asin(0.49975), 1e-3);
  const auto m = standard_metrics(trace, options);
  EXPECT_NEAR(m.at("peak_effort_ratio"), 1.0, 1e-12);
  trace.effort_limit[1] = 0;  // no limit: no saturation metric
  EXPECT_FALSE(saturated_fraction(trace, 1, options).has_value());
}

TEST(Clearance, MinimumOfTheNamedExtra) {
  Trace trace = synthetic_trace({{"j", [](double) { return 0.0; }, [](double) { return 0.0; }}},
                                1e-3, 2 * kPi);
  EXPECT_EQ(standard_metrics(trace, MetricOptions{}).count("min_clearance"), 0u);
  testing::add_extra(trace, "clearance", [](double t) { return 0.5 + 0.3 * std::cos(t); });
  EXPECT_NEAR(standard_metrics(trace, MetricOptions{}).at("min_clearance"), 0.2, 1e-6);
  MetricOptions options;
  options.clearance_name = "gap";
  EXPECT_FALSE(min_clearance(trace, options).has_value());
}

TEST(TraceShape, InconsistentArraysAreClearErrors) {
  Trace trace =
      synthetic_trace({{"j", [](double) { return 0.0; }, [](double) { return 0.0; }}}, 1e-3, 1);
  trace.q[0].pop_back();
  SIMTUNE_EXPECT_THROWS_MESSAGE((void)standard_metrics(trace, MetricOptions{}), RuntimeFailure,
                                "j\\.q");
  EXPECT_TRUE(standard_metrics(Trace{}, MetricOptions{}).empty());
}

}  // namespace
}  // namespace simtune
