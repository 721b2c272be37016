// lti.process against closed-form open-loop responses, and its delay line, lag, saturation,
// sensor path, reference schedule and MIMO handling.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "closed_loop.hpp"
#include "expect_throws.hpp"
#include "lti_process.hpp"
#include "presets.hpp"
#include "simtune/error.hpp"
#include "state_space.hpp"

namespace simtune::lti_process {
namespace {

using testing::make_parameters;
using testing::Settings;

LtiProcess make_process(const Settings& s) {
  return LtiProcess(make_parameters(LtiProcess::schema(), s));
}

// The plant's ground truth now (PlantInfo::truth_names: <y>.true..., then <y>.applied...).
std::vector<double> truth_of(const LtiProcess& plant) {
  std::vector<double> truth(plant.info().truth_names.size());
  plant.observe_truth(truth);
  return truth;
}

// Applies a constant input u from t = 0 and returns y at each tick (true output).
std::vector<double> open_loop(LtiProcess& plant, double u, std::size_t ticks) {
  plant.reset(1);
  std::vector<double> y;
  std::vector<double> effort(plant.info().channels.size(), u);
  for (std::size_t k = 0; k < ticks; ++k) {
    y.push_back(truth_of(plant)[0]);
    EXPECT_TRUE(plant.step(effort).ok());
  }
  return y;
}

std::complex<double> polyval(const Polynomial& p, std::complex<double> s) {
  std::complex<double> v = 0;
  for (double c : p) v = v * s + c;
  return v;
}

TEST(StateSpace, CanonicalRealisationHasTheTransferFunctionsFrequencyResponse) {
  const Polynomial num{2.0, -1.0, 3.0}, den{1.0, 4.0, 6.0, 4.0, 1.0};
  const auto ss = from_transfer_function(num, den);
  for (double w : {0.01, 0.3, 1.0, 2.5, 40.0}) {
    const std::complex<double> s(0, w);
    const Eigen::MatrixXcd resolvent =
        (s * Eigen::MatrixXcd::Identity(4, 4) - ss.a.cast<std::complex<double>>()).inverse();
    const std::complex<double> g =
        (ss.c.cast<std::complex<double>>() * resolvent * ss.b.cast<std::complex<double>>())(0, 0) +
        ss.d(0, 0);
    const std::complex<double> expected = polyval(num, s) / polyval(den, s);
    EXPECT_NEAR(std::abs(g - expected), 0.0, 1e-12 * std::abs(expected)) << "w = " << w;
  }
}

TEST(StateSpace, BiproperTransferFunctionHasFeedThrough) {
  const auto ss = from_transfer_function({3.0, 1.0}, {1.0, 2.0});  // (3s+1)/(s+2) = 3 - 5/(s+2)
  EXPECT_DOUBLE_EQ(ss.d(0, 0), 3.0);
  EXPECT_DOUBLE_EQ(ss.c(0, 0), -5.0);
  EXPECT_THROW(from_transfer_function({1.0, 0.0, 0.0}, {1.0, 1.0}), std::invalid_argument);
}

class IntegratorMethods : public ::testing::TestWithParam<const char*> {};

TEST_P(IntegratorMethods, ThirdOrderLagStepResponseMatchesClosedForm) {
  auto plant = make_process({{"preset.name", std::string("lag")},
                             {"integrator.method", std::string(GetParam())},
                             {"integrator.rtol", 1e-11},
                             {"integrator.atol", 1e-13}});
  const auto y = open_loop(plant, 1.0, 1001);
  for (std::size_t k = 0; k < y.size(); k += 50) {
    const double t = 0.01 * static_cast<double>(k);
    const double expected = 1.0 - std::exp(-t) * (1.0 + t + 0.5 * t * t);  // 1/(s+1)^3, unit step
    EXPECT_NEAR(y[k], expected, 1e-8) << "t = " << t;
  }
}

TEST_P(IntegratorMethods, ActuatorLagAddsAPole) {
  auto plant = make_process({{"preset.name", std::string("lag")},
                             {"preset.order", std::int64_t{1}},
                             {"actuator.lag", 0.5},
                             {"integrator.method", std::string(GetParam())},
                             {"integrator.rtol", 1e-11},
                             {"integrator.atol", 1e-13}});
  const auto y = open_loop(plant, 1.0, 501);
  const double tau = 0.5;
  for (std::size_t k = 0; k < y.size(); k += 25) {
    const double t = 0.01 * static_cast<double>(k);
    const double expected = 1.0 - (std::exp(-t) - tau * std::exp(-t / tau)) / (1.0 - tau);
    EXPECT_NEAR(y[k], expected, 1e-8) << "t = " << t;
  }
}

INSTANTIATE_TEST_SUITE_P(Lti, IntegratorMethods, ::testing::Values("bdf", "adams", "exact_zoh"));

TEST(LtiProcess, DeadTimeDelaysTheInputByWholeSamples) {
  auto delayed = make_process({{"preset.name", std::string("lag2_dead_time")},
                               {"preset.dead_time", 0.5},
                               {"integrator.method", std::string("exact_zoh")}});
  auto lag2 = make_process({{"preset.name", std::string("lag")},
                            {"preset.order", std::int64_t{2}},
                            {"integrator.method", std::string("exact_zoh")}});
  EXPECT_EQ(delayed.input_delay_ticks().at(0), 50);
  const auto a = open_loop(lag2, 1.0, 300);
  const auto b = open_loop(delayed, 1.0, 300);
  for (std::size_t k = 0; k < 50; ++k) EXPECT_EQ(b[k], 0.0);
  for (std::size_t k = 50; k < 300; ++k) EXPECT_NEAR(b[k], a[k - 50], 1e-14);
}

// Issue 16, item 16: num/den were ignored unless preset.name: none was given too (the default
// 1/(s+1)^3 ran); den: [0, 1, 1] was accepted.
TEST(LtiProcess, WrittenTransferFunctionSelectsItself) {
  auto plant = make_process({{"num", std::vector<double>{2.0}},
                             {"den", std::vector<double>{1.0, 1.0}},
                             {"integrator.method", std::string("exact_zoh")}});
  const auto y = open_loop(plant, 1.0, 101);
  EXPECT_NEAR(y[100], 2.0 * (1.0 - std::exp(-1.0)), 1e-9);  // 2/(s+1): y(1) = 2 (1 - 1/e)
}

TEST(LtiProcess, WrittenModelWithAnExplicitPresetIsAnError) {
  const auto e = ::simtune::testing::thrown<ParameterError>(
      [&] {
        make_process({{"preset.name", std::string("lag")},
                      {"num", std::vector<double>{1.0}},
                      {"den", std::vector<double>{1.0, 1.0}}});
      },
      "");
  ASSERT_TRUE(e) << "two models were accepted";
  EXPECT_EQ(e->key(), "num");
  EXPECT_NE(std::string(e->what()).find("preset.name 'lag'"), std::string::npos) << e->what();
}

TEST(LtiProcess, LeadingZeroOfTheDenominatorIsAnError) {
  const auto e = ::simtune::testing::thrown<ParameterError>(
      [&] {
        make_process(
            {{"num", std::vector<double>{1.0}}, {"den", std::vector<double>{0.0, 1.0, 1.0}}});
      },
      "");
  ASSERT_TRUE(e) << "den: [0, 1, 1] was accepted";
  EXPECT_EQ(e->key(), "den");
  EXPECT_NE(std::string(e->what()).find("leading zeros"), std::string::npos) << e->what();
}

TEST(LtiProcess, DeadTimeThatIsNotAMultipleOfThePeriodIsRejected) {
  const auto e = testing::thrown<ParameterError>(
      [] {
        make_process({{"dead_time", 0.015}});
      },
      "multiple of control_period");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->key(), "dead_time");
}

TEST(LtiProcess, SaturatesTheInputAndReportsTheAppliedEffort) {
  auto plant =
      make_process({{"actuator.limit", 2.0}, {"integrator.method", std::string("exact_zoh")}});
  plant.reset(0);
  std::vector<double> effort{50.0};
  ASSERT_TRUE(plant.step(effort).ok());
  // The applied input and the true output are ground truth: a controller does not see them.
  EXPECT_TRUE(plant.info().extra_names.empty());
  EXPECT_EQ(plant.info().truth_names.at(1), "y.applied");
  EXPECT_DOUBLE_EQ(truth_of(plant)[1], 2.0);
  effort[0] = -50.0;
  ASSERT_TRUE(plant.step(effort).ok());
  EXPECT_DOUBLE_EQ(truth_of(plant)[1], -2.0);
  effort[0] = std::nan("");
  EXPECT_EQ(plant.step(effort).code, StepCode::kNonFinite);
}

TEST(LtiProcess, SensorDelayAndNoiseAreOnTheMeasurementOnly) {
  auto clean = make_process({{"integrator.method", std::string("exact_zoh")}});
  auto sensed = make_process({{"integrator.method", std::string("exact_zoh")},
                              {"sensor.delay_ticks", std::int64_t{3}},
                              {"noise.std", 0.01}});
  std::vector<double> effort{1.0};
  Observation a, b;
  std::vector<double> truth, measured;
  clean.reset(5);
  sensed.reset(5);
  for (int k = 0; k < 2000; ++k) {
    clean.observe(a);
    sensed.observe(b);
    EXPECT_EQ(truth_of(clean)[0], truth_of(sensed)[0]);  // the process itself is the same
    truth.push_back(a.q[0]);
    measured.push_back(b.q[0]);
    ASSERT_TRUE(clean.step(effort).ok());
    ASSERT_TRUE(sensed.step(effort).ok());
  }
  double sum = 0, sum2 = 0;
  for (std::size_t k = 3; k < truth.size(); ++k) {
    const double n = measured[k] - truth[k - 3];
    sum += n;
    sum2 += n * n;
  }
  const double count = static_cast<double>(truth.size() - 3);
  EXPECT_NEAR(sum / count, 0.0, 0.002);
  EXPECT_NEAR(std::sqrt(sum2 / count), 0.01, 0.001);
  // The same seed gives the same noise; another seed does not.
  Observation c;
  sensed.reset(5);
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(sensed.step(effort).ok());
  sensed.observe(c);
  EXPECT_EQ(c.q[0], measured[10]);
  sensed.reset(6);
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(sensed.step(effort).ok());
  sensed.observe(c);
  EXPECT_NE(c.q[0], measured[10]);
}

TEST(LtiProcess, ReferenceScheduleLoadStepAndEvents) {
  auto plant = make_process({{"reference.initial", 0.5},
                             {"reference.step_time", 2.0},
                             {"reference.step_size", 1.5},
                             {"load.time", 3.0},
                             {"load.size", -0.25},
                             {"integrator.method", std::string("exact_zoh")}});
  const auto& info = plant.info();
  ASSERT_EQ(info.channels.size(), 1u);
  EXPECT_EQ(info.channels[0].name, "y");
  EXPECT_DOUBLE_EQ(info.channels[0].effort_limit, 100.0);
  ASSERT_EQ(info.events.size(), 2u);
  EXPECT_EQ(info.events[0].label, "setpoint_step");
  EXPECT_DOUBLE_EQ(info.events[0].time, 2.0);
  EXPECT_EQ(info.events[1].label, "load_step");
  plant.reset(0);
  Observation obs;
  std::vector<double> zero{0.0};
  double y_before_load = 0;
  for (int k = 0; k < 400; ++k) {
    plant.observe(obs);
    EXPECT_DOUBLE_EQ(obs.q_ref[0], obs.time < 2.0 - 1e-12 ? 0.5 : 2.0) << obs.time;
    if (k == 300) y_before_load = truth_of(plant)[0];
    ASSERT_TRUE(plant.step(zero).ok());
  }
  plant.observe(obs);
  EXPECT_EQ(y_before_load, 0.0);
  EXPECT_LT(truth_of(plant)[0], -1e-3);  // the load drives the output
}

TEST(LtiProcess, StateSpaceMimoMatchesItsModes) {
  // Two decoupled first-order modes with cross-coupled outputs: y1 = x1 + x2, y2 = x2.
  auto plant = make_process({{"preset.name", std::string("none")},
                             {"A", std::vector<double>{-1.0, 0.0, 0.0, -4.0}},
                             {"B", std::vector<double>{1.0, 0.0, 0.0, 4.0}},
                             {"C", std::vector<double>{1.0, 1.0, 0.0, 1.0}},
                             {"inputs", std::int64_t{2}},
                             {"integrator.rtol", 1e-11},
                             {"integrator.atol", 1e-13}});
  ASSERT_EQ(plant.info().channels.size(), 2u);
  EXPECT_EQ(plant.info().channels[1].name, "y2");
  plant.reset(0);
  Observation obs;
  std::vector<double> effort{1.0, 2.0};
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(plant.step(effort).ok());
  plant.observe(obs);
  const double t = 1.0;
  const double x1 = 1.0 - std::exp(-t), x2 = 2.0 * (1.0 - std::exp(-4 * t));
  EXPECT_NEAR(obs.q[0], x1 + x2, 1e-8);
  EXPECT_NEAR(obs.q[1], x2, 1e-8);
  EXPECT_THROW(
      make_process({{"preset.name", std::string("none")}, {"A", std::vector<double>{1.0, 2.0}}}),
      ParameterError);
}

TEST(LtiProcess, PresetsHaveTheirFormulas) {
  for (const auto& name : preset_names()) {
    PresetSettings settings;
    const auto m = preset_model(name, settings);
    EXPECT_FALSE(m.formula.empty()) << name;
  }
  // (1 - 0.5 s)/(1 + s)^3 at s = j: (1 - 0.5j)/(1 + j)^3.
  const auto nmp = preset_model("nonminimum_phase", PresetSettings{});
  const std::complex<double> j(0, 1);
  const auto g = polyval(nmp.num, j) / polyval(nmp.den, j);
  const auto expected = (1.0 - 0.5 * j) / std::pow(1.0 + j, 3);
  EXPECT_NEAR(std::abs(g - expected), 0.0, 1e-14);
  EXPECT_THROW(preset_model("nope", PresetSettings{}), std::invalid_argument);
}

}  // namespace
}  // namespace simtune::lti_process
