// example.gravity_pd on a joint that carries a constant load torque, I q'' = u - tau_g - b q',
// integrated here with semi-implicit Euler at the control period. Known answers: a PD alone
// stands off by tau_g / kp; with the estimate the error vanishes and the estimate equals tau_g.
#include <gtest/gtest.h>

#include <cmath>
#include <simtune/error.hpp>
#include <simtune/parameters.hpp>

#include "gravity_estimating_pd.hpp"

namespace {

constexpr double kInertia = 1.0;  // kg*m^2
constexpr double kDamping = 1.0;  // N*m*s/rad
constexpr double kLoad = 20.0;    // N*m, e.g. gravity on a link held horizontal
constexpr double kPeriod = 1e-3;  // s
constexpr double kEffortLimit = 1000.0;

simtune::PlantInfo one_joint() {
  simtune::PlantInfo info;
  info.name = "loaded_joint";
  info.channels.push_back({"shoulder", kEffortLimit, -10.0, 10.0, 100.0});
  info.control_period = kPeriod;
  return info;
}

simtune::Parameters params(simtune::Parameters given) {
  return simtune::complete(example::GravityEstimatingPd::schema(), std::move(given));
}

simtune::Parameters gains(double kp, double kd, bool estimate) {
  simtune::Parameters given;
  given.set("kp", std::vector<double>{kp});
  given.set("kd", std::vector<double>{kd});
  given.set("gravity.enabled", estimate);
  return given;
}

// Runs `seconds` of a set-point hold at q_ref = 0 and returns the final position.
double hold(example::GravityEstimatingPd& pd, double seconds) {
  const auto info = one_joint();
  const std::size_t owned[] = {0};
  pd.bind(info, owned);
  pd.reset();
  simtune::Observation obs;
  obs.resize(info);
  std::vector<double> effort(1, 0.0);
  double q = 0, qd = 0;
  const auto ticks = static_cast<long>(std::lround(seconds / kPeriod));
  for (long k = 0; k < ticks; ++k) {
    obs.time = static_cast<double>(k) * kPeriod;
    obs.q[0] = q;
    obs.qd[0] = qd;
    pd.update(obs, effort);
    const double u = std::clamp(effort[0], -kEffortLimit, kEffortLimit);
    qd += kPeriod * (u - kLoad - kDamping * qd) / kInertia;
    q += kPeriod * qd;
  }
  return q;
}

TEST(GravityEstimatingPd, PlainPdStandsOffByLoadOverKp) {
  example::GravityEstimatingPd pd(params(gains(100.0, 10.0, false)));
  const double q = hold(pd, 10.0);
  EXPECT_NEAR(q, -kLoad / 100.0, 1e-6);
  EXPECT_EQ(pd.gravity_estimate(0), 0.0);
}

TEST(GravityEstimatingPd, EstimateCancelsTheLoadAndTheError) {
  // Closed loop s^3 + 11 s^2 + 120 s + 200 (T = 0.5 s): slowest pole near -1.95 1/s, so 20 s
  // leave e^-39 of the initial error.
  example::GravityEstimatingPd pd(params(gains(100.0, 10.0, true)));
  const double q = hold(pd, 20.0);
  EXPECT_NEAR(q, 0.0, 1e-6);
  EXPECT_NEAR(pd.gravity_estimate(0), kLoad, 1e-4);
}

TEST(GravityEstimatingPd, ClampedEstimateLeavesTheRestToThePd) {
  auto given = gains(100.0, 10.0, true);
  given.set("gravity.limit", 0.01);  // |estimate| <= 10 N*m of the 20 N*m load
  example::GravityEstimatingPd pd(params(given));
  const double q = hold(pd, 20.0);
  EXPECT_NEAR(pd.gravity_estimate(0), 10.0, 1e-12);
  EXPECT_NEAR(q, -(kLoad - 10.0) / 100.0, 1e-6);
}

TEST(GravityEstimatingPd, ResetForgetsTheEstimate) {
  example::GravityEstimatingPd pd(params(gains(100.0, 10.0, true)));
  (void)hold(pd, 5.0);
  EXPECT_GT(pd.gravity_estimate(0), 1.0);
  pd.reset();
  EXPECT_EQ(pd.gravity_estimate(0), 0.0);
}

TEST(GravityEstimatingPd, WritesOnlyItsOwnChannels) {
  simtune::PlantInfo info = one_joint();
  info.channels.push_back({"elbow", 10.0, -1.0, 1.0, 1.0});
  example::GravityEstimatingPd pd(params(gains(2.0, 0.0, false)));
  const std::size_t owned[] = {1};
  pd.bind(info, owned);
  simtune::Observation obs;
  obs.resize(info);
  obs.q_ref[1] = 0.5;
  std::vector<double> effort = {-7.0, 0.0};
  pd.update(obs, effort);
  EXPECT_EQ(effort[0], -7.0);
  EXPECT_DOUBLE_EQ(effort[1], 1.0);
  EXPECT_EQ(pd.telemetry_names(), std::vector<std::string>{"elbow.gravity_estimate"});
}

TEST(GravityEstimatingPd, RelativeGainsMultiplyTheBaseline) {
  auto given = gains(2.0, 0.5, false);
  given.set("relative", true);
  given.set("init.kp", std::vector<double>{50.0});
  given.set("init.kd", std::vector<double>{4.0});
  example::GravityEstimatingPd pd(params(given));
  const auto info = one_joint();
  const std::size_t owned[] = {0};
  pd.bind(info, owned);
  const auto g = pd.linear_gains("shoulder");
  ASSERT_TRUE(g.has_value());
  EXPECT_DOUBLE_EQ(g->kp, 100.0);
  EXPECT_DOUBLE_EQ(g->kd, 2.0);
  EXPECT_EQ(g->ki, 0.0);
  EXPECT_FALSE(pd.linear_gains("elbow").has_value());
}

TEST(GravityEstimatingPd, EquivalentPidGainsWithTheEstimate) {
  auto given = gains(100.0, 10.0, true);
  given.set("gravity.time_constant", 0.5);
  example::GravityEstimatingPd pd(params(given));
  const auto info = one_joint();
  const std::size_t owned[] = {0};
  pd.bind(info, owned);
  const auto g = pd.linear_gains("shoulder");
  ASSERT_TRUE(g.has_value());
  EXPECT_DOUBLE_EQ(g->kp, 100.0 + 10.0 / 0.5);
  EXPECT_DOUBLE_EQ(g->ki, 100.0 / 0.5);
  EXPECT_DOUBLE_EQ(g->kd, 10.0);
}

TEST(GravityEstimatingPd, RelativeGainsAcceptABaselineSetAsOneNumber) {
  // A tune stage with seed_from_baseline sets init.kp and init.kd to single numbers.
  auto given = gains(2.0, 0.5, false);
  given.set("relative", true);
  given.set("init.kp", 50.0);
  given.set("init.kd", 4.0);
  example::GravityEstimatingPd pd(params(given));
  const auto info = one_joint();
  const std::size_t owned[] = {0};
  pd.bind(info, owned);
  EXPECT_DOUBLE_EQ(pd.linear_gains("shoulder")->kp, 100.0);
}

TEST(GravityEstimatingPd, RelativeWithoutBaselineIsAParameterErrorAtBind) {
  auto given = gains(2.0, 0.5, false);
  given.set("relative", true);
  example::GravityEstimatingPd pd(params(given));
  const auto info = one_joint();
  const std::size_t owned[] = {0};
  try {
    pd.bind(info, owned);
    FAIL() << "expected a ParameterError";
  } catch (const simtune::ParameterError& e) {
    EXPECT_EQ(e.key(), "init.kp");
    EXPECT_NE(std::string(e.what()).find("'shoulder'"), std::string::npos) << e.what();
  }
}

TEST(GravityEstimatingPd, ListOfTheWrongLengthIsAParameterErrorAtBind) {
  auto given = gains(100.0, 10.0, false);
  given.set("kp", std::vector<double>{100.0, 200.0, 300.0});  // three values, one joint
  example::GravityEstimatingPd pd(params(given));
  const auto info = one_joint();
  const std::size_t owned[] = {0};
  try {
    pd.bind(info, owned);
    FAIL() << "expected a ParameterError";
  } catch (const simtune::ParameterError& e) {
    EXPECT_EQ(e.key(), "kp");
  }
}

TEST(GravityEstimatingPd, TooFastEstimateIsRefusedAtBind) {
  auto given = gains(100.0, 10.0, true);
  given.set("gravity.time_constant", 0.005);  // 5 control periods
  example::GravityEstimatingPd pd(params(given));
  const auto info = one_joint();
  const std::size_t owned[] = {0};
  try {
    pd.bind(info, owned);
    FAIL() << "expected a ParameterError";
  } catch (const simtune::ParameterError& e) {
    EXPECT_EQ(e.key(), "gravity.time_constant");
  }
}

}  // namespace
