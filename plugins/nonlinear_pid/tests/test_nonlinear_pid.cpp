// nonlinear_pid: the gain shapes at known points, telemetry, relative gains and parameter errors.
// Equivalence with `pid` is in test_nonlinear_pid_vs_pid.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "expect_throws.hpp"
#include "make_parameters.hpp"
#include "nonlinear_pid.hpp"
#include "simtune/error.hpp"

namespace simtune::nonlinear_pid {
namespace {

using testing::make_parameters;
using testing::Settings;

PlantInfo one_joint(double limit = 100.0) {
  PlantInfo info;
  info.control_period = 1e-3;
  info.channels = {{"shoulder_pan", limit}};
  return info;
}

NonlinearPid bound(const Settings& s, const PlantInfo& info) {
  NonlinearPid c(make_parameters(NonlinearPid::schema(), s));
  const std::size_t channel = 0;
  c.bind(info, std::span<const std::size_t>(&channel, 1));
  c.reset();
  return c;
}

TEST(GainSchedule, ShapesAtSamplePoints) {
  GainShape g;
  g.kp_min = 2.0;
  g.kp_max = 10.0;
  g.tau_p = 4.0;
  g.kd_max = 3.0;
  g.tau_d = 5.0;
  EXPECT_DOUBLE_EQ(kp_of(g, 0.0), 2.0);
  // sech(x) = 1/2 at x = ln(2 + sqrt 3): halfway between kp_min and kp_max, for either sign.
  const double half = std::log(2.0 + std::sqrt(3.0)) / g.tau_p;
  EXPECT_NEAR(kp_of(g, half), 6.0, 1e-12);
  EXPECT_NEAR(kp_of(g, -half), 6.0, 1e-12);
  EXPECT_NEAR(kp_of(g, 0.3), 10.0 - 8.0 / std::cosh(1.2), 1e-12);
  EXPECT_DOUBLE_EQ(kp_of(g, 1e6), 10.0);  // cosh overflows: sech -> 0 without NaN
  EXPECT_DOUBLE_EQ(kd_of(g, 0.0), 3.0);
  const double kd_half = std::sqrt(std::log(2.0) / g.tau_d);
  EXPECT_NEAR(kd_of(g, kd_half), 1.5, 1e-12);
  EXPECT_NEAR(kd_of(g, -0.2), 3.0 * std::exp(-0.2), 1e-12);
  EXPECT_DOUBLE_EQ(kd_of(g, 1e3), 0.0);
}

TEST(NonlinearPid, TelemetryShowsTheScheduledGainsAndTerms) {
  auto c = bound({{"kp_min", 2.0},
                  {"kp_max", 10.0},
                  {"tau_p", 4.0},
                  {"kd_max", 3.0},
                  {"tau_d", 5.0},
                  {"ki", 0.5}},
                 one_joint());
  const auto names = c.telemetry_names();
  const std::vector<std::string> expected{"shoulder_pan.e", "shoulder_pan.kp", "shoulder_pan.kd",
                                          "shoulder_pan.p", "shoulder_pan.i",  "shoulder_pan.d",
                                          "shoulder_pan.u"};
  EXPECT_EQ(names, expected);
  Observation obs;
  obs.resize(one_joint());
  std::vector<double> effort(1), t(names.size());
  obs.q_ref[0] = 0.3;
  c.update(obs, effort);
  c.telemetry(t);
  GainShape g{2.0, 10.0, 4.0, 3.0, 5.0, 0.5};
  EXPECT_DOUBLE_EQ(t[0], 0.3);
  EXPECT_DOUBLE_EQ(t[1], kp_of(g, 0.3));
  EXPECT_DOUBLE_EQ(t[2], kd_of(g, 0.3));
  EXPECT_DOUBLE_EQ(t[3], kp_of(g, 0.3) * 0.3);
  EXPECT_DOUBLE_EQ(t[6], effort[0]);
  EXPECT_DOUBLE_EQ(c.linear_gains("shoulder_pan")->kp, 2.0);
  EXPECT_DOUBLE_EQ(c.linear_gains("shoulder_pan")->kd, 3.0);
  EXPECT_DOUBLE_EQ(c.linear_gains("shoulder_pan")->ki, 0.5);
}

TEST(NonlinearPid, RelativeGainsMultiplyTheInitialLinearGains) {
  const Settings zn{{"init.kp", 100.0}, {"init.ki", 40.0}, {"init.kd", 5.0}, {"relative", true}};
  Settings s{{"kp_min", 0.5}, {"kp_max", 2.0}, {"kd_max", 1.5}};
  s.insert(s.end(), zn.begin(), zn.end());
  auto c = bound(s, one_joint());
  const auto& g = c.shapes().at(0);
  EXPECT_DOUBLE_EQ(g.kp_min, 50.0);
  EXPECT_DOUBLE_EQ(g.kp_max, 200.0);
  EXPECT_DOUBLE_EQ(g.kd_max, 7.5);
  EXPECT_DOUBLE_EQ(g.ki, 40.0);  // ki not given: init.ki
  s.push_back({"ki", 3.0});
  EXPECT_DOUBLE_EQ(bound(s, one_joint()).shapes().at(0).ki, 3.0);  // ki is always absolute
  // Absolute mode ignores the initial gains except for ki's default.
  auto absolute =
      bound({{"kp_min", 0.5}, {"kp_max", 2.0}, {"init.kp", 100.0}, {"init.ki", 7.0}}, one_joint());
  EXPECT_DOUBLE_EQ(absolute.shapes().at(0).kp_min, 0.5);
  EXPECT_DOUBLE_EQ(absolute.shapes().at(0).ki, 7.0);
}

TEST(NonlinearPid, ParameterErrorsNameTheKey) {
  const auto order = testing::thrown<ParameterError>(
      [] {
        NonlinearPid(make_parameters(NonlinearPid::schema(), {{"kp_min", 3.0}, {"kp_max", 2.0}}));
      },
      "kp_min");
  ASSERT_TRUE(order);
  EXPECT_EQ(order->key(), "kp_min");
  const auto relative = testing::thrown<ParameterError>(
      [] {
        bound({{"relative", true}}, one_joint());
      },
      "relative gains need init\\.kp > 0 for joint 'shoulder_pan'");
  ASSERT_TRUE(relative);
  EXPECT_EQ(relative->key(), "init.kp");
}

TEST(NonlinearPid, SchemaMarksTheFiveShapeParametersTunable) {
  const auto schema = NonlinearPid::schema();
  for (const char* name : {"kp_min", "kp_max", "tau_p", "kd_max", "tau_d"}) {
    const auto* spec = schema.find(name);
    ASSERT_NE(spec, nullptr) << name;
    EXPECT_TRUE(spec->tunable) << name;
  }
  EXPECT_EQ(schema.find("kp_min")->relative_to, "kp");
  EXPECT_EQ(schema.find("kp_max")->relative_to, "kp");
  EXPECT_EQ(schema.find("kd_max")->relative_to, "kd");
  EXPECT_EQ(schema.find("tau_p")->scale, Scale::kLog);
  EXPECT_EQ(schema.find("tau_d")->scale, Scale::kLog);
  EXPECT_FALSE(schema.find("ki")->tunable);
  ASSERT_NE(schema.find("init.kp"), nullptr);
  ASSERT_NE(schema.find("antiwindup.method"), nullptr);  // the shared law parameters
}

}  // namespace
}  // namespace simtune::nonlinear_pid
