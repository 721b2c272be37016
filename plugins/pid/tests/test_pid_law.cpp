// The discrete PID law term by term, and the `pid` controller's parameter handling.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "closed_loop.hpp"
#include "pid_controller.hpp"
#include "pid_law.hpp"
#include "simtune/error.hpp"

namespace simtune::pid {
namespace {

using testing::make_parameters;
using testing::Settings;

constexpr double kH = 0.01;

pid_law::LawSettings base() {
  pid_law::LawSettings s;
  s.period = kH;
  return s;
}

TEST(PidLaw, ProportionalAndForwardEulerIntegral) {
  pid_law::PidLaw law(base());
  const pid_law::ChannelSignals s{0.0, 0.0, 1.0, 0.0};  // e = 1
  // I_k = h ki e (k times) is applied at tick k: the integral reacts one tick later.
  for (int k = 0; k < 5; ++k) {
    const auto t = law.step(s, 3.0, 2.0, 0.0);
    EXPECT_DOUBLE_EQ(t.p, 3.0);
    EXPECT_NEAR(t.i, 2.0 * kH * k, 1e-15);
    EXPECT_NEAR(t.u, 3.0 + 2.0 * kH * k, 1e-15);
  }
}

TEST(PidLaw, DerivativeOnErrorKicksOnSetPointStepsAndOnMeasurementDoesNot) {
  for (auto on : {pid_law::DerivativeOn::kError, pid_law::DerivativeOn::kMeasurement}) {
    auto settings = base();
    settings.derivative_on = on;
    pid_law::PidLaw law(settings);
    law.step({0.0, 0.0, 0.0, 0.0}, 0.0, 0.0, 1.0);
    const auto t = law.step({0.0, 0.0, 1.0, 0.0}, 0.0, 0.0, 1.0);  // reference jumps by 1
    EXPECT_DOUBLE_EQ(t.d, on == pid_law::DerivativeOn::kError ? 1.0 / kH : 0.0);
    const auto m = law.step({0.5, 0.0, 1.0, 0.0}, 0.0, 0.0, 1.0);  // measurement moves by 0.5
    EXPECT_DOUBLE_EQ(m.d, -0.5 / kH);
  }
}

TEST(PidLaw, FirstOrderDerivativeFilterIsBackwardEuler) {
  auto settings = base();
  settings.filter_time = 0.04;
  const double a = 0.04 / (0.04 + kH);
  pid_law::PidLaw law(settings);
  law.step({0.0, 0.0, 0.0, 0.0}, 0.0, 0.0, 1.0);
  double expected = (1 - a) * (1.0 / kH);  // the error steps from 0 to 1
  EXPECT_NEAR(law.step({0.0, 0.0, 1.0, 0.0}, 0.0, 0.0, 1.0).d, expected, 1e-12);
  for (int k = 0; k < 5; ++k) {
    expected *= a;  // the error stays: the filter decays geometrically
    EXPECT_NEAR(law.step({0.0, 0.0, 1.0, 0.0}, 0.0, 0.0, 1.0).d, expected, 1e-12);
  }
}

TEST(PidLaw, BumplessResetHasNoDerivativeSpikeOnTheFirstTick) {
  auto settings = base();
  pid_law::PidLaw bumpless(settings);
  EXPECT_EQ(bumpless.step({5.0, 0.0, 0.0, 0.0}, 0.0, 0.0, 1.0).d, 0.0);
  settings.derivative_kick_free = false;
  pid_law::PidLaw textbook(settings);
  EXPECT_DOUBLE_EQ(textbook.step({5.0, 0.0, 0.0, 0.0}, 0.0, 0.0, 1.0).d, -5.0 / kH);
  settings.integral_initial = 0.7;
  pid_law::PidLaw started(settings);
  EXPECT_DOUBLE_EQ(started.step({0.0, 0.0, 0.0, 0.0}, 0.0, 1.0, 0.0).i, 0.7);
  started.step({0.0, 0.0, 1.0, 0.0}, 0.0, 1.0, 0.0);
  started.reset();
  EXPECT_DOUBLE_EQ(started.integral(), 0.7);
}

TEST(PidLaw, MeasuredRateSource) {
  auto settings = base();
  settings.derivative_source = pid_law::DerivativeSource::kMeasuredRate;
  pid_law::PidLaw law(settings);
  EXPECT_DOUBLE_EQ(law.step({0.0, 2.0, 0.0, 0.5}, 0.0, 0.0, 3.0).d, 3.0 * (0.5 - 2.0));
  settings.derivative_on = pid_law::DerivativeOn::kMeasurement;
  pid_law::PidLaw on_measurement(settings);
  EXPECT_DOUBLE_EQ(on_measurement.step({0.0, 2.0, 0.0, 0.5}, 0.0, 0.0, 3.0).d, -6.0);
}

TEST(PidLaw, OutputAndIntegralLimitsAndFeedForward) {
  auto settings = base();
  settings.output_limit = 2.0;
  settings.integral_limit = 0.05;
  settings.feed_forward_constant = 0.25;
  settings.feed_forward_velocity = 2.0;
  pid_law::PidLaw law(settings);
  const auto t = law.step({0.0, 0.0, 0.1, 0.5}, 1.0, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(t.feed_forward, 0.25 + 2.0 * 0.5);
  EXPECT_DOUBLE_EQ(t.u, 0.1 + 1.25);
  EXPECT_DOUBLE_EQ(law.step({0.0, 0.0, 10.0, 0.0}, 1.0, 0.0, 0.0).u, 2.0);
  pid_law::PidLaw integrating(settings);
  for (int k = 0; k < 200; ++k) integrating.step({0.0, 0.0, 1.0, 0.0}, 0.0, 1.0, 0.0);
  EXPECT_DOUBLE_EQ(integrating.integral(), 0.05);
}

TEST(PidLaw, AntiWindupUnderSaturation) {
  // Constant error 1 with output limit 1 and kp = 2: saturated from the first tick.
  auto run = [](pid_law::AntiWindup aw) {
    auto settings = base();
    settings.output_limit = 1.0;
    settings.anti_windup = aw;
    settings.tracking_time = 0.1;
    pid_law::PidLaw law(settings);
    for (int k = 0; k < 100; ++k) law.step({0.0, 0.0, 1.0, 0.0}, 2.0, 1.0, 0.0);
    return law.integral();
  };
  EXPECT_NEAR(run(pid_law::AntiWindup::kNone), 100 * kH, 1e-12);  // winds up without bound
  EXPECT_EQ(run(pid_law::AntiWindup::kClamping), 0.0);  // never integrates while pushing out
  // Back-calculation settles where h ki e + (h/Tt)(u - v) = 0: I = Tt ki e + (limit - kp e).
  EXPECT_NEAR(run(pid_law::AntiWindup::kBackCalculation), 0.1 * 1.0 + (1.0 - 2.0), 1e-3);
}

TEST(PidController, DefaultsAreAPlainPidSaturatedAtTheEffortLimit) {
  PidController pid(
      make_parameters(PidController::schema(), {{"kp", std::vector<double>{2.0, 3.0}}}));
  PlantInfo info;
  info.control_period = kH;
  info.channels = {{"a", 10.0}, {"b", 5.0}, {"c", 1.0}};
  const std::vector<std::size_t> owned{0, 2};
  pid.bind(info, owned);
  pid.reset();
  Observation obs;
  obs.resize(info);
  obs.q_ref = {1.0, 1.0, 1.0};
  std::vector<double> effort(3, std::numeric_limits<double>::quiet_NaN());
  pid.update(obs, effort);
  EXPECT_DOUBLE_EQ(effort[0], 2.0);
  EXPECT_TRUE(std::isnan(effort[1])) << "wrote a channel it does not own";
  EXPECT_DOUBLE_EQ(effort[2], 1.0);  // 3.0 saturated at the effort limit of c
  const auto names = pid.telemetry_names();
  ASSERT_EQ(names.size(), 10u);
  EXPECT_EQ(names[0], "a.e");
  EXPECT_EQ(names[1], "a.p");
  EXPECT_EQ(names[9], "c.u");
  std::vector<double> values(names.size());
  pid.telemetry(values);
  EXPECT_DOUBLE_EQ(values[1], 2.0);
  EXPECT_DOUBLE_EQ(values[9], 1.0);
  EXPECT_DOUBLE_EQ(pid.linear_gains("c")->kp, 3.0);
  EXPECT_FALSE(pid.linear_gains("b").has_value());
  EXPECT_FALSE(pid.needs_calibration());
}

TEST(PidController, BadCombinationsNameTheirKey) {
  PlantInfo info;
  info.channels = {{"a", 10.0}, {"b", 5.0}};
  const std::vector<std::size_t> owned{0, 1};
  auto key_of = [&](const Settings& s) -> std::string {
    try {
      PidController pid(make_parameters(PidController::schema(), s));
      pid.bind(info, owned);
    } catch (const ParameterError& e) {
      return e.key();
    }
    return "";
  };
  EXPECT_EQ(key_of({{"kp", std::vector<double>{1.0, 2.0, 3.0}}}), "kp");
  EXPECT_EQ(key_of({{"derivative.n", 10.0}, {"derivative.time_constant", 0.1}}), "derivative.n");
  EXPECT_EQ(key_of({{"derivative.n", 10.0}}), "derivative.n");  // N needs kp > 0
  EXPECT_EQ(key_of({{"kp", 1.0},
                    {"tuning.method", std::string("ziegler_nichols")},
                    {"tuning.gain_start", 1e9}}),
            "");  // checked in calibrate(), not here
}

TEST(PidController, FilterAsNAndAutomaticTrackingTime) {
  PidController pid(make_parameters(PidController::schema(),
                                    {{"kp", 2.0},
                                     {"ki", 4.0},
                                     {"kd", 0.5},
                                     {"derivative.n", 10.0},
                                     {"antiwindup.method", std::string("back_calculation")}}));
  PlantInfo info;
  info.control_period = kH;
  info.channels = {{"a", 10.0}};
  const std::size_t channel = 0;
  pid.bind(info, std::span<const std::size_t>(&channel, 1));
  // Not observable through the interface directly: check through the filter response instead.
  Observation obs;
  obs.resize(info);
  std::vector<double> effort(1);
  pid.update(obs, effort);
  obs.q_ref[0] = 1.0;
  pid.update(obs, effort);
  const double tf = 0.5 / (2.0 * 10.0);  // Td / N
  const double a = tf / (tf + kH);
  std::vector<double> values(pid.telemetry_names().size());
  pid.telemetry(values);
  EXPECT_NEAR(values[3], 0.5 * (1 - a) / kH, 1e-12);
}

}  // namespace
}  // namespace simtune::pid
