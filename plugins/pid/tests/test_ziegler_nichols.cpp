// Ziegler-Nichols experiments on lti.process presets against the analytic ultimate points, and the
// tuner's contract (fresh plants, parameters, report, failures that say what to enable).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>
#include <numbers>
#include <unsupported/Eigen/MatrixFunctions>

#include "closed_loop.hpp"
#include "lti_process.hpp"
#include "pid_controller.hpp"
#include "simtune/error.hpp"
#include "state_space.hpp"
#include "zn_rules.hpp"

namespace simtune::pid {
namespace {

using testing::FactoryExperiment;
using testing::make_parameters;
using testing::Settings;
constexpr double kPi = std::numbers::pi;

struct Ultimate {
  double ku, tu;
};

// The phase crossover of G(jw) found by bisection on the analytic phase (which must fall through
// -pi once on [w_lo, w_hi]); Ku = 1/|G(j wu)|, Tu = 2 pi / wu.
Ultimate analytic_ultimate(const std::function<double(double)>& phase,
                           const std::function<double(double)>& magnitude, double w_lo,
                           double w_hi) {
  for (int i = 0; i < 200; ++i) {
    const double w = 0.5 * (w_lo + w_hi);
    (phase(w) > -kPi ? w_lo : w_hi) = w;
  }
  const double w = 0.5 * (w_lo + w_hi);
  return {1.0 / magnitude(w), 2 * kPi / w};
}

Calibration tune(const Settings& plant_settings, const Settings& pid_settings) {
  const auto plant_params = make_parameters(lti_process::LtiProcess::schema(), plant_settings);
  FactoryExperiment experiment(
      [plant_params] { return std::make_unique<lti_process::LtiProcess>(plant_params); }, 11);
  Settings s{{"tuning.method", std::string("ziegler_nichols")}};
  s.insert(s.end(), pid_settings.begin(), pid_settings.end());
  PidController pid(make_parameters(PidController::schema(), s));
  lti_process::LtiProcess plant(plant_params);
  const std::size_t channel = 0;
  pid.bind(plant.info(), std::span<const std::size_t>(&channel, 1));
  EXPECT_TRUE(pid.needs_calibration());
  auto result = pid.calibrate(experiment);
  // One fresh plant for the experiment, and one more for its numerics check (ultimate gain on a
  // plant with numerics to refine).
  const bool checked = result.report.at("joints").at(0).contains("numerics_check");
  EXPECT_EQ(experiment.plants_made(), checked ? 2 : 1);
  return result;
}

double reported(const Calibration& c, const char* key) {
  return c.report.at("joints").at(0).at(key).get<double>();
}

TEST(ZieglerNichols, UltimateGainOnThirdOrderLagIsEightAndTwoPiOverRootThree) {
  // 1/(s+1)^3: phase -3 atan(w) = -pi at w = sqrt(3); |G| = 1/8. The ZOH at h = 2 ms adds a phase
  // lag of w h / 2 = 1.7 mrad, which moves Ku by -0.3 % and Tu by +0.13 % (docs/controllers.md).
  const auto c =
      tune({{"preset.name", std::string("lag")}, {"control_period", 0.002}, {"duration", 60.0}},
           {{"tuning.rule", std::string("classic")}});
  const double ku = reported(c, "Ku"), tu = reported(c, "Tu");
  EXPECT_NEAR(ku, 8.0, 0.01 * 8.0);
  EXPECT_NEAR(tu, 2 * kPi / std::sqrt(3.0), 0.01 * 2 * kPi / std::sqrt(3.0));
  // Classic rule applied to the measured point, and tuning switched off in the result.
  EXPECT_NEAR(c.parameters.reals("kp").at(0), 0.6 * ku, 1e-12);
  EXPECT_NEAR(c.parameters.reals("ki").at(0), 1.2 * ku / tu, 1e-9);
  EXPECT_NEAR(c.parameters.reals("kd").at(0), 0.075 * ku * tu, 1e-9);
  EXPECT_EQ(c.parameters.string("tuning.method"), "none");
  EXPECT_EQ(c.report.at("joints").at(0).at("joint"), "y");
  EXPECT_FALSE(c.report.at("joints").at(0).at("trace").at("t").empty());
  EXPECT_GE(c.report.at("joints").at(0).at("trials").size(), 3u);
  std::printf("lag3 ultimate: Ku = %.6f (8), Tu = %.6f (%.6f)\n", ku, tu, 2 * kPi / std::sqrt(3.0));
}

struct PresetCase {
  const char* name;
  Settings plant;
  Ultimate expected;
};

std::vector<PresetCase> preset_cases() {
  std::vector<PresetCase> cases;
  // 1/(s+1)^4: -4 atan(w) = -pi at w = 1, |G| = 1/4.
  cases.push_back({"lag4",
                   {{"preset.name", std::string("lag")},
                    {"preset.order", std::int64_t{4}},
                    {"control_period", 0.005},
                    {"duration", 100.0}},
                   {4.0, 2 * kPi}});
  // 1/(s+1)^8: w = tan(pi/8), Ku = 1/cos^8(pi/8).
  cases.push_back({"lag8",
                   {{"preset.name", std::string("lag")},
                    {"preset.order", std::int64_t{8}},
                    {"control_period", 0.01},
                    {"duration", 250.0}},
                   {1.0 / std::pow(std::cos(kPi / 8), 8), 2 * kPi / std::tan(kPi / 8)}});
  // 1/(s(s+1)^2): -pi/2 - 2 atan(w) = -pi at w = 1, |G| = 1/2.
  cases.push_back({"integrating",
                   {{"preset.name", std::string("integrating")},
                    {"control_period", 0.002},
                    {"duration", 100.0}},
                   {2.0, 2 * kPi}});
  // e^{-s}/(1+s)^2: -w - 2 atan(w) = -pi.
  cases.push_back({"lag2_dead_time",
                   {{"preset.name", std::string("lag2_dead_time")},
                    {"control_period", 0.002},
                    {"duration", 100.0}},
                   analytic_ultimate([](double w) { return -w - 2 * std::atan(w); },
                                     [](double w) { return 1.0 / (1 + w * w); }, 0.1, 3.0)});
  // (1 - 0.5 s)/(1+s)^3: -atan(0.5 w) - 3 atan(w) = -pi.
  cases.push_back(
      {"nonminimum_phase",
       {{"preset.name", std::string("nonminimum_phase")},
        {"control_period", 0.002},
        {"duration", 100.0}},
       analytic_ultimate(
           [](double w) { return -std::atan(0.5 * w) - 3 * std::atan(w); },
           [](double w) { return std::sqrt(1 + 0.25 * w * w) / std::pow(1 + w * w, 1.5); }, 0.1,
           1.7)});
  // 4/((1+s)(s^2+0.4 s+4)): -atan(w) - atan2(0.4 w, 4 - w^2) = -pi.
  cases.push_back(
      {"oscillatory",
       {{"preset.name", std::string("oscillatory")}, {"control_period", 0.002}, {"duration", 60.0}},
       analytic_ultimate(
           [](double w) { return -std::atan(w) - std::atan2(0.4 * w, 4 - w * w); },
           [](double w) { return 4.0 / (std::sqrt(1 + w * w) * std::hypot(4 - w * w, 0.4 * w)); },
           1.0, 4.0)});
  // e^{-s}/(1+s): -w - atan(w) = -pi.
  cases.push_back(
      {"lag_dead_time",
       {{"preset.name", std::string("lag_dead_time")},
        {"control_period", 0.002},
        {"duration", 60.0}},
       analytic_ultimate([](double w) { return -w - std::atan(w); },
                         [](double w) { return 1.0 / std::sqrt(1 + w * w); }, 0.1, 3.0)});
  // 1/((1+s)(1+s/2)(1+s/4)(1+s/8)).
  cases.push_back(
      {"multi_lag",
       {{"preset.name", std::string("multi_lag")}, {"control_period", 0.001}, {"duration", 30.0}},
       analytic_ultimate(
           [](double w) {
             return -std::atan(w) - std::atan(0.5 * w) - std::atan(0.25 * w) - std::atan(0.125 * w);
           },
           [](double w) {
             return 1.0 / std::sqrt((1 + w * w) * (1 + 0.25 * w * w) * (1 + w * w / 16) *
                                    (1 + w * w / 64));
           },
           0.1, 50.0)});
  return cases;
}

class UltimateGainOnPresets : public ::testing::TestWithParam<std::size_t> {};

TEST_P(UltimateGainOnPresets, MatchesTheAnalyticPhaseCrossover) {
  const auto cases = preset_cases();
  const auto& pc = cases.at(GetParam());
  Settings plant = pc.plant;
  plant.push_back({"integrator.method", std::string("exact_zoh")});
  const auto c = tune(plant, {{"tuning.rule", std::string("classic")}});
  const double ku = reported(c, "Ku"), tu = reported(c, "Tu");
  std::printf("%s ultimate: Ku = %.6f (analytic %.6f), Tu = %.6f (analytic %.6f)\n", pc.name, ku,
              pc.expected.ku, tu, pc.expected.tu);
  EXPECT_NEAR(ku, pc.expected.ku, 0.01 * pc.expected.ku) << pc.name;
  EXPECT_NEAR(tu, pc.expected.tu, 0.01 * pc.expected.tu) << pc.name;
}

INSTANTIATE_TEST_SUITE_P(Presets, UltimateGainOnPresets, ::testing::Range<std::size_t>(0, 8));

// The exact symmetric relay limit cycle of a continuous process (Astrom & Hagglund 1984): with
// u = +d on a half period tau, x(tau) = Phi x0 + Gamma d = -x0 and y(0) = C x0 = 0 fix tau; the
// output amplitude is the largest |y| on the half period.
struct RelayCycle {
  double period, amplitude;
};
RelayCycle exact_relay_cycle(const lti_process::StateSpace& ss, double d) {
  const Eigen::Index n = ss.states();
  auto half_period_state = [&](double tau) {
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n + 1, n + 1);
    m.topLeftCorner(n, n) = ss.a * tau;
    m.topRightCorner(n, 1) = ss.b * tau;
    const Eigen::MatrixXd e = m.exp();
    const Eigen::MatrixXd phi = e.topLeftCorner(n, n);
    const Eigen::VectorXd gamma = e.topRightCorner(n, 1) * d;
    return Eigen::VectorXd(-(Eigen::MatrixXd::Identity(n, n) + phi).lu().solve(gamma));
  };
  // C x0 changes sign between these half periods for the lag presets.
  double lo = 0.5, hi = 4.0;
  const double s_lo = (ss.c * half_period_state(lo))(0, 0);
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double v = (ss.c * half_period_state(mid))(0, 0);
    ((v > 0) == (s_lo > 0) ? lo : hi) = mid;
  }
  const double tau = 0.5 * (lo + hi);
  const Eigen::VectorXd x0 = half_period_state(tau);
  double amplitude = 0;
  for (int k = 0; k <= 4000; ++k) {
    const double t = tau * k / 4000.0;
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n + 1, n + 1);
    m.topLeftCorner(n, n) = ss.a * t;
    m.topRightCorner(n, 1) = ss.b * t;
    const Eigen::MatrixXd e = m.exp();
    const Eigen::VectorXd x = e.topLeftCorner(n, n) * x0 + e.topRightCorner(n, 1) * d;
    amplitude = std::max(amplitude, std::abs((ss.c * x)(0, 0)));
  }
  return {2 * tau, amplitude};
}

TEST(ZieglerNichols, RelayOnThirdOrderLagIsWithinItsDescribingFunctionError) {
  const double d = 5.0;  // the default: 5 % of the actuator limit 100
  const auto cycle =
      exact_relay_cycle(lti_process::from_transfer_function({1.0}, {1.0, 3.0, 3.0, 1.0}), d);
  const double ku_df = 4 * d / (kPi * cycle.amplitude);
  const double df_error = std::abs(ku_df - 8.0) / 8.0;
  const auto c =
      tune({{"preset.name", std::string("lag")}, {"control_period", 0.002}, {"duration", 60.0}},
           {{"tuning.experiment", std::string("relay")}});
  const double ku = reported(c, "Ku"), tu = reported(c, "Tu");
  std::printf(
      "lag3 relay: Ku = %.6f (exact cycle DF %.6f, true 8), Tu = %.6f (exact cycle %.6f, "
      "true %.6f)\n",
      ku, ku_df, tu, cycle.period, 2 * kPi / std::sqrt(3.0));
  // The experiment reproduces the exact limit cycle up to the sampling (0.5 %) ...
  EXPECT_NEAR(tu, cycle.period, 0.005 * cycle.period);
  EXPECT_NEAR(ku, ku_df, 0.005 * ku_df);
  // ... so its error against the true ultimate point is the describing-function error plus that.
  EXPECT_LE(std::abs(ku - 8.0) / 8.0, df_error + 0.005);
  EXPECT_LE(df_error, 0.05);  // the bound stated in docs/controllers.md for 1/(s+1)^3
  EXPECT_NEAR(tu, 2 * kPi / std::sqrt(3.0), 0.05 * 2 * kPi / std::sqrt(3.0));
  EXPECT_EQ(c.report.at("joints").at(0).at("experiment"), "relay");
}

// Issue 16, item 16: a relay cycle that has not settled when tuning.max_duration runs out must be
// reported as such. G = 1/((s+1)(s^2+0.02s+1)) has a resonance of damping 0.01 at 1 rad/s that
// the relay keeps exciting: its beat with the relay cycle keeps the periods and amplitudes
// changing by more than 1 % for far longer than 25 s.
TEST(ZieglerNichols, RelayCycleThatHasNotSettledIsReportedWithAWarning) {
  const auto c = tune({{"preset.name", std::string("none")},
                       {"num", std::vector<double>{1.0}},
                       {"den", std::vector<double>{1.0, 1.02, 1.02, 1.0}},
                       {"control_period", 0.002},
                       {"duration", 60.0}},
                      {{"tuning.experiment", std::string("relay")}, {"tuning.max_duration", 25.0}});
  const auto& relay = c.report.at("joints").at(0).at("relay");
  EXPECT_FALSE(relay.at("converged").get<bool>()) << relay.dump();
  EXPECT_GE(relay.at("periods").get<int>(), 5);  // enough periods: it is unsettled, not absent
  ASSERT_TRUE(c.report.contains("warnings")) << c.report.dump();
  const std::string warning = c.report.at("warnings").at(0).get<std::string>();
  EXPECT_NE(warning.find("had not settled"), std::string::npos) << warning;
  EXPECT_NE(warning.find("lengthen tuning.max_duration"), std::string::npos) << warning;
  // The converged relay on 1/(s+1)^3 warns of nothing.
  const auto settled =
      tune({{"preset.name", std::string("lag")}, {"control_period", 0.002}, {"duration", 60.0}},
           {{"tuning.experiment", std::string("relay")}});
  EXPECT_TRUE(settled.report.at("joints").at(0).at("relay").at("converged").get<bool>());
  EXPECT_FALSE(settled.report.contains("warnings")) << settled.report.dump();
}

// A load step inside the experiment's window disturbs the measured oscillation (Ku on 1/(s+1)^3
// comes out about 1 % low with a 0.5 step at 25 s). tuning.end_before_events ends every trial at
// the event, so the result is exactly that of an undisturbed plant with trials of that length.
TEST(ZieglerNichols, EndBeforeEventsKeepsALoadStepOutOfTheExperiment) {
  for (const char* experiment : {"ultimate_gain", "relay"}) {
    const Settings base{
        {"preset.name", std::string("lag")}, {"control_period", 0.002}, {"duration", 60.0}};
    Settings loaded = base;
    loaded.push_back({"load.time", 25.0});
    loaded.push_back({"load.size", std::vector<double>{0.5}});
    const auto ended =
        tune(loaded, {{"tuning.experiment", std::string(experiment)},
                      {"tuning.end_before_events", std::vector<std::string>{"load_step"}}});
    const auto undisturbed =
        tune(base, {{"tuning.experiment", std::string(experiment)}, {"tuning.max_duration", 25.0}});
    EXPECT_EQ(reported(ended, "Ku"), reported(undisturbed, "Ku")) << experiment;
    EXPECT_EQ(reported(ended, "Tu"), reported(undisturbed, "Tu")) << experiment;
    EXPECT_NEAR(reported(ended, "Ku"), 8.0, 0.05 * 8.0) << experiment;
  }
}

// derivative.n sets Tf = kd / (kp N) from the gains, which a tuning controller has only after
// calibration: binding it with kp = 0 must not be refused, and the tuned controller keeps N.
TEST(ZieglerNichols, DerivativeFilterByNWorksWithTunedGains) {
  const auto c =
      tune({{"preset.name", std::string("lag")}, {"control_period", 0.002}, {"duration", 60.0}},
           {{"derivative.n", std::vector<double>{10.0}}});
  EXPECT_NEAR(reported(c, "Ku"), 8.0, 0.01 * 8.0);
  EXPECT_EQ(c.parameters.reals("derivative.n").at(0), 10.0);
  PidController tuned(c.parameters);
  lti_process::LtiProcess plant(make_parameters(
      lti_process::LtiProcess::schema(),
      {{"preset.name", std::string("lag")}, {"control_period", 0.002}, {"duration", 60.0}}));
  const std::size_t channel = 0;
  EXPECT_NO_THROW(tuned.bind(plant.info(), std::span<const std::size_t>(&channel, 1)));
}

TEST(ZieglerNichols, EndBeforeAnUnknownEventIsAClearError) {
  try {
    tune({{"preset.name", std::string("lag")}, {"duration", 30.0}},
         {{"tuning.end_before_events", std::vector<std::string>{"base_stop"}}});
    ADD_FAILURE() << "expected ParameterError";
  } catch (const ParameterError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'base_stop'"), std::string::npos) << what;
    EXPECT_NE(what.find("'setpoint_step'"), std::string::npos) << what;
  }
}

TEST(ZieglerNichols, FirstOrderLagHasNoUltimateGainAndTheErrorSaysWhatToEnable) {
  // 1/(s+1) only reaches -180 degrees through the sample-and-hold at the Nyquist frequency: the
  // "oscillation" is 2 control periods long and says nothing about the process.
  for (const char* experiment : {"ultimate_gain", "relay"}) {
    try {
      tune({{"preset.name", std::string("lag")},
            {"preset.order", std::int64_t{1}},
            {"integrator.method", std::string("exact_zoh")},
            {"duration", 30.0}},
           {{"tuning.experiment", std::string(experiment)}});
      ADD_FAILURE() << experiment << ": expected RuntimeFailure";
    } catch (const RuntimeFailure& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("sensor.delay_ticks"), std::string::npos) << what;
      EXPECT_NE(what.find("actuator.lag"), std::string::npos) << what;
      EXPECT_NE(what.find("joint 'y'"), std::string::npos) << what;
    }
  }
}

// Issue 16, item 16: the relay on a negative-gain process ran to tuning.max_duration and blamed
// a missing lag; on an open-loop unstable one it suggested widening tuning.gain_max, which the
// relay does not use.
std::string relay_error(const Settings& plant) {
  try {
    tune(plant, {{"tuning.experiment", std::string("relay")}});
  } catch (const RuntimeFailure& e) {
    return e.what();
  }
  ADD_FAILURE() << "the relay experiment succeeded";
  return "";
}

TEST(ZieglerNichols, RelayOnANegativeGainProcessNamesTheSign) {
  const std::string what = relay_error({{"num", std::vector<double>{-1.0}},
                                        {"den", std::vector<double>{1.0, 3.0, 3.0, 1.0}},
                                        {"integrator.method", std::string("exact_zoh")},
                                        {"duration", 30.0}});
  EXPECT_NE(what.find("gain on this channel is negative"), std::string::npos) << what;
  EXPECT_EQ(what.find("lag"), std::string::npos) << what;
}

TEST(ZieglerNichols, RelayOnAnUnstableProcessCallsItUnstable) {
  // 1/((s - 1)(s + 1)^2): a pole at +1.
  const std::string what = relay_error({{"num", std::vector<double>{1.0}},
                                        {"den", std::vector<double>{1.0, 1.0, -1.0, -1.0}},
                                        {"integrator.method", std::string("exact_zoh")},
                                        {"duration", 30.0}});
  EXPECT_NE(what.find("unstable"), std::string::npos) << what;
  EXPECT_EQ(what.find("gain_max"), std::string::npos) << what;
}

TEST(ZieglerNichols, NoOscillationInTheGainRangeIsAClearError) {
  try {
    tune({{"preset.name", std::string("lag")},
          {"integrator.method", std::string("exact_zoh")},
          {"control_period", 0.01},
          {"duration", 60.0}},
         {{"tuning.gain_min", 0.01}, {"tuning.gain_start", 0.5}, {"tuning.gain_max", 4.0}});
    ADD_FAILURE() << "expected RuntimeFailure";
  } catch (const RuntimeFailure& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no sustained oscillation"), std::string::npos) << what;
    EXPECT_NE(what.find("tuning.gain_max"), std::string::npos) << what;
  }
}

// The ultimate point of the sampled loop K G_zoh(z), G_zoh(z) = C (zI - Phi)^{-1} Gamma: the first
// frequency below Nyquist where G_zoh(e^{jwh}) crosses the negative real axis.
Ultimate sampled_ultimate(const lti_process::StateSpace& ss, double h) {
  const Eigen::Index n = ss.states();
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n + 1, n + 1);
  m.topLeftCorner(n, n) = ss.a * h;
  m.topRightCorner(n, 1) = ss.b * h;
  const Eigen::MatrixXd e = m.exp();
  const Eigen::MatrixXcd phi = e.topLeftCorner(n, n).cast<std::complex<double>>();
  const Eigen::VectorXcd gamma = e.topRightCorner(n, 1).cast<std::complex<double>>();
  const Eigen::RowVectorXcd c = ss.c.cast<std::complex<double>>();
  auto g = [&](double w) {
    const std::complex<double> z = std::exp(std::complex<double>(0, w * h));
    return (c * (z * Eigen::MatrixXcd::Identity(n, n) - phi).lu().solve(gamma))(0);
  };
  double lo = 1e-3, hi = 0;
  for (double w = lo; w < kPi / h; w *= 1.01) {
    if (g(w).imag() > 0 && g(w).real() < 0) {
      hi = w;
      break;
    }
    lo = w;
  }
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid).imag() > 0 ? hi : lo) = mid;
  }
  const double w = 0.5 * (lo + hi);
  return {1.0 / std::abs(g(w)), 2 * kPi / w};
}

TEST(ZieglerNichols, SecondOrderLagOscillatesThroughTheSampleAndHoldAtTheSampledUltimatePoint) {
  // 1/(s+1)^2 never reaches -180 degrees in continuous time; the ZOH's lag of w h / 2 makes the
  // sampled loop oscillate at w ~ 2/sqrt(h). The experiment finds that point of the sampled loop.
  const double h = 0.01;
  const auto expected =
      sampled_ultimate(lti_process::from_transfer_function({1.0}, {1.0, 2.0, 1.0}), h);
  const auto c = tune({{"preset.name", std::string("lag")},
                       {"preset.order", std::int64_t{2}},
                       {"control_period", h},
                       {"integrator.method", std::string("exact_zoh")},
                       {"duration", 30.0}},
                      {});
  const double ku = reported(c, "Ku"), tu = reported(c, "Tu");
  std::printf("lag2 sampled (h = %.3f): Ku = %.4f (analytic %.4f), Tu = %.5f (analytic %.5f)\n", h,
              ku, expected.ku, tu, expected.tu);
  EXPECT_NEAR(ku, expected.ku, 0.01 * expected.ku);
  EXPECT_NEAR(tu, expected.tu, 0.01 * expected.tu);
}

TEST(ZieglerNichols, ThirdOrderLagMatchesTheSampledUltimatePointClosely) {
  // The headline case again, against the sampled-data value (which is what a ZOH loop has).
  const double h = 0.01;
  const auto expected =
      sampled_ultimate(lti_process::from_transfer_function({1.0}, {1.0, 3.0, 3.0, 1.0}), h);
  const auto c = tune({{"preset.name", std::string("lag")},
                       {"control_period", h},
                       {"integrator.method", std::string("exact_zoh")},
                       {"duration", 60.0}},
                      {});
  const double ku = reported(c, "Ku"), tu = reported(c, "Tu");
  std::printf("lag3 sampled (h = %.3f): Ku = %.5f (analytic %.5f), Tu = %.5f (analytic %.5f)\n", h,
              ku, expected.ku, tu, expected.tu);
  EXPECT_NEAR(ku, expected.ku, 0.001 * expected.ku);
  EXPECT_NEAR(tu, expected.tu, 0.001 * expected.tu);
}

TEST(ZieglerNichols, RulesFollowTheTable) {
  const double ku = 10, tu = 2;
  auto g = gains_from_ultimate(ultimate_rule("classic"), ku, tu);
  EXPECT_DOUBLE_EQ(g.kp, 6.0);
  EXPECT_DOUBLE_EQ(g.ki, 1.2 * ku / tu);
  EXPECT_DOUBLE_EQ(g.kd, 0.075 * ku * tu);
  g = gains_from_ultimate(ultimate_rule("pi"), ku, tu);
  EXPECT_DOUBLE_EQ(g.kp, 4.5);
  EXPECT_NEAR(g.ki, 0.54 * ku / tu, 1e-12);
  EXPECT_EQ(g.kd, 0.0);
  g = gains_from_ultimate(ultimate_rule("p"), ku, tu);
  EXPECT_DOUBLE_EQ(g.kp, 5.0);
  EXPECT_EQ(g.ki, 0.0);
  g = gains_from_ultimate(ultimate_rule("pessen"), ku, tu);
  EXPECT_NEAR(g.ki, 1.75 * ku / tu, 1e-12);
  EXPECT_NEAR(g.kd, 0.105 * ku * tu, 1e-12);
  g = gains_from_ultimate(ultimate_rule("some_overshoot"), ku, tu);
  EXPECT_NEAR(g.kd, ku * tu / 9, 1e-12);
  g = gains_from_ultimate(ultimate_rule("no_overshoot"), ku, tu);
  EXPECT_NEAR(g.kp, 0.2 * ku, 1e-12);
  EXPECT_NEAR(g.ki, 0.4 * ku / tu, 1e-12);
  g = gains_from_ultimate(ultimate_rule("tyreus_luyben"), ku, tu);
  EXPECT_NEAR(g.kp, ku / 2.2, 1e-12);
  EXPECT_NEAR(g.ki, ku / 2.2 / (2.2 * tu), 1e-12);
  EXPECT_NEAR(g.kd, ku / 2.2 * tu / 6.3, 1e-12);
  EXPECT_THROW(ultimate_rule("magic"), std::invalid_argument);
}

}  // namespace
}  // namespace simtune::pid
