// The Ziegler-Nichols experiments' measurement floor: the oscillation analysis fits only swings
// at or above it, a trial whose swings all stay below it is not classified but repeated with a
// larger step (or fails naming the joint, the swing and the floor), and raising the step leaves
// the ultimate point of a linear process where it is.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "closed_loop.hpp"
#include "expect_throws.hpp"
#include "lti_process.hpp"
#include "oscillation_analysis.hpp"
#include "pid_controller.hpp"
#include "simtune/error.hpp"

namespace simtune::pid {
namespace {

using testing::FactoryExperiment;
using testing::make_parameters;
using testing::Settings;
constexpr double kPi = std::numbers::pi;

// The extrema of x(t) = a e^{s t} cos(w t): at t_k = k pi / w, x = a e^{s t_k} (-1)^k (exact for
// the analysis, which fits ln|x_k - x_{k-1}| and t_k against k).
std::vector<Extremum> decaying_extrema(double a, double s, double w, int count) {
  std::vector<Extremum> out;
  for (int k = 0; k < count; ++k) {
    const double t = k * kPi / w;
    out.push_back({t, a * std::exp(s * t) * (k % 2 ? -1.0 : 1.0), k % 2 == 0});
  }
  return out;
}

TEST(MeasurementFloor, OnlySwingsAboveTheFloorAreFittedAndTheyGiveTheExactGrowth) {
  // The swing between extrema k-1 and k is (a/2) e^{s t_k} (1 + e^{-s pi/w}): it shrinks by
  // e^{s pi / w} per half period.
  const double a = 1.0, s = -0.3, w = 2.0;
  const auto extrema = decaying_extrema(a, s, w, 20);
  auto swing = [&](int k) { return 0.5 * std::abs(extrema[k].value - extrema[k - 1].value); };
  // A floor between the swings ending half-swings 9 and 10: the fit takes 3..9 (skip 2).
  const double floor = 0.5 * (swing(9) + swing(10));
  const auto e = analyse_extrema(extrema, 2, floor);
  ASSERT_TRUE(e.oscillating);
  EXPECT_EQ(e.used, 7u);  // k = 3..9
  EXPECT_NEAR(e.growth_per_period, 2 * s * kPi / w, 1e-12);
  EXPECT_NEAR(e.period, 2 * kPi / w, 1e-12);
  EXPECT_DOUBLE_EQ(e.swing_min, swing(9));
  EXPECT_GE(e.swing_min, floor);
  EXPECT_DOUBLE_EQ(e.swing_max, swing(1));
  EXPECT_FALSE(e.below_floor);
  EXPECT_FALSE(e.decayed_into_floor);
  // Without a floor every swing after the skipped ones is fitted, with the same exact answer.
  const auto all = analyse_extrema(extrema, 2);
  EXPECT_EQ(all.used, 17u);
  EXPECT_NEAR(all.growth_per_period, 2 * s * kPi / w, 1e-12);
}

TEST(MeasurementFloor, SwingsThatAllStayBelowTheFloorAreNotClassified) {
  const auto extrema = decaying_extrema(1e-6, 0.0, 10.0, 20);  // constant swings of 1e-6
  const auto e = analyse_extrema(extrema, 4, 1e-5);
  EXPECT_TRUE(e.below_floor);
  EXPECT_FALSE(e.oscillating);
  EXPECT_DOUBLE_EQ(e.swing_max, 1e-6);
  // The same record without a floor is a (constant-swing) oscillation.
  const auto unfloored = analyse_extrema(extrema, 4);
  EXPECT_TRUE(unfloored.oscillating);
  EXPECT_TRUE(unfloored.constant_swings);
}

TEST(MeasurementFloor, AnOscillationThatDecaysIntoTheFloorIsDampedNotUnclassified) {
  // Fast decay: only the first two swings after the skipped ones are above the floor.
  const double a = 1.0, s = -2.0, w = 2.0;
  const auto extrema = decaying_extrema(a, s, w, 12);
  auto swing = [&](int k) { return 0.5 * std::abs(extrema[k].value - extrema[k - 1].value); };
  const auto e = analyse_extrema(extrema, 1, 0.5 * (swing(3) + swing(4)));
  EXPECT_FALSE(e.below_floor);
  EXPECT_FALSE(e.oscillating);
  EXPECT_TRUE(e.decayed_into_floor);
}

// lti.process behind a plant that reports a position resolution the process does not have: the
// experiment must keep its swings above 10 of these quanta, whatever the process does.
class CoarseSensor final : public Plant {
 public:
  CoarseSensor(const Parameters& params, double resolution) : inner_(params) {
    info_ = inner_.info();
    for (auto& c : info_.channels) c.position_resolution = resolution;
  }
  [[nodiscard]] const PlantInfo& info() const override { return info_; }
  void reset(std::uint64_t seed) override { inner_.reset(seed); }
  void observe(Observation& out) const override { inner_.observe(out); }
  StepStatus step(std::span<const double> effort) override { return inner_.step(effort); }
  bool refine_numerics(int factor) override { return inner_.refine_numerics(factor); }

 private:
  lti_process::LtiProcess inner_;
  PlantInfo info_;
};

Calibration tune_behind(double resolution, const Settings& pid_settings) {
  const auto plant_params = make_parameters(
      lti_process::LtiProcess::schema(),
      {{"preset.name", std::string("lag")}, {"control_period", 0.002}, {"duration", 60.0}});
  FactoryExperiment experiment(
      [plant_params, resolution] {
        return std::make_unique<CoarseSensor>(plant_params, resolution);
      },
      11);
  Settings s{{"tuning.method", std::string("ziegler_nichols")}};
  s.insert(s.end(), pid_settings.begin(), pid_settings.end());
  PidController pid(make_parameters(PidController::schema(), s));
  CoarseSensor plant(plant_params, resolution);
  const std::size_t channel = 0;
  pid.bind(plant.info(), std::span<const std::size_t>(&channel, 1));
  return pid.calibrate(experiment);
}

TEST(MeasurementFloor, TrialsBelowTheFloorRaiseTheStepAndTheLinearUltimatePointStays) {
  // 1/(s+1)^3: Ku = 8, Tu = 2 pi / sqrt(3) (within the ZOH's 0.3 %). A resolution of 0.1 puts the
  // floor at 1, so every step is at least 3 floors. The search starts at Kp = 1, where the closed
  // loop's poles are -2 and -0.5 +- 0.866i: its swings (about 5 % of the step) stay below the
  // floor until the step has been doubled three times. A linear loop's ultimate point does not
  // depend on the step, so raising it must leave Ku and Tu where they are.
  const auto c = tune_behind(0.1, {{"tuning.rule", std::string("classic")},
                                   {"tuning.gain_start", std::vector<double>{1.0}}});
  const auto& joint = c.report.at("joints").at(0);
  EXPECT_DOUBLE_EQ(joint.at("floor").get<double>(), 1.0);
  EXPECT_EQ(joint.at("floor_source").get<std::string>(), "10 quanta of 0.1");
  EXPECT_NEAR(joint.at("Ku").get<double>(), 8.0, 0.01 * 8.0);
  EXPECT_NEAR(joint.at("Tu").get<double>(), 2 * kPi / std::sqrt(3.0),
              0.01 * 2 * kPi / std::sqrt(3.0));
  int below = 0, oscillating = 0;
  for (const auto& t : joint.at("trials")) {
    const std::string outcome = t.at("outcome");
    if (outcome == "oscillating") {
      ++oscillating;
      EXPECT_GE(t.at("swing_min").get<double>(), 1.0) << t.dump();
      EXPECT_GE(t.at("step").get<double>(), 3.0 - 1e-12) << t.dump();
    }
    if (t.at("below_floor").get<bool>()) {
      ++below;
      EXPECT_LT(t.at("swing_max").get<double>(), 1.0) << t.dump();
      EXPECT_NE(outcome.find("below the measurement floor"), std::string::npos) << outcome;
    }
  }
  EXPECT_GE(below, 1);
  EXPECT_GE(oscillating, 2);
  // The first trial's attempts doubled the step from the default excitation's (5 % of the limit
  // 100, over Kp = 1: larger than 3 floors).
  const auto& first = joint.at("trials").at(0);
  EXPECT_TRUE(first.at("below_floor").get<bool>());
  EXPECT_DOUBLE_EQ(first.at("step").get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(joint.at("trials").at(1).at("step").get<double>(), 10.0);
}

TEST(MeasurementFloor, AFloorNoStepCanReachFailsNamingTheJointTheSwingAndTheFloor) {
  // A floor of 10 x 100 = 1000 with an effort limit of 100: at Kp near 8 the most the limit
  // leaves is a step of about 6, whose swings stay far below the floor.
  const auto e = ::simtune::testing::thrown<RuntimeFailure>(
      [&] {
        tune_behind(100.0, {{"tuning.rule", std::string("classic")}});
      },
      "");
  ASSERT_TRUE(e) << "expected a RuntimeFailure";
  const std::string what = e->what();
  EXPECT_NE(what.find("joint 'y'"), std::string::npos) << what;
  EXPECT_NE(what.find("below the measurement floor"), std::string::npos) << what;
  EXPECT_NE(what.find("floor 1000: 10 quanta of 100"), std::string::npos) << what;
  EXPECT_NE(what.find("largest swing"), std::string::npos) << what;
}

TEST(MeasurementFloor, TheNumericsCheckOfAConvergedProcessMovesNothing) {
  // CVODE at rtol 1e-8 is converged: 32x tighter tolerances move Ku and Tu by far less than 1 %,
  // and the report says by how much.
  const auto c = tune_behind(0.0, {{"tuning.rule", std::string("classic")}});
  const auto& check = c.report.at("joints").at(0).at("numerics_check");
  ASSERT_TRUE(check.contains("Ku_change")) << check.dump();
  EXPECT_LT(std::abs(check.at("Ku_change").get<double>()), 1e-3);
  EXPECT_LT(std::abs(check.at("Tu_change").get<double>()), 1e-3);
  EXPECT_FALSE(c.report.contains("warnings"));
}

// The experiment's defaults (floor, step, Tu's extrapolation, the numerics check) were chosen on
// the study's robot. On the Astrom-Hagglund processes (models/suites/lti_astrom_hagglund.yaml,
// five of those with an ultimate point), which played no part in that choice, the check's finer
// numerics move Ku and Tu by far less than 1 % and no warning is raised.
TEST(MeasurementFloor, HeldOutProcessesAreConvergedAtTheDefaultNumerics) {
  struct Process {
    const char* name;
    Settings plant;
  };
  const std::vector<Process> processes = {
      {"lag4", {{"preset.name", std::string("lag")}, {"preset.order", std::int64_t{4}}}},
      {"lag2_dead_time_L1",
       {{"preset.name", std::string("lag2_dead_time")}, {"preset.dead_time", 1.0}}},
      {"multi_lag_a05", {{"preset.name", std::string("multi_lag")}, {"preset.alpha", 0.5}}},
      {"nonminimum_phase_a05",
       {{"preset.name", std::string("nonminimum_phase")}, {"preset.alpha", 0.5}}},
      {"integrating", {{"preset.name", std::string("integrating")}}},
  };
  for (const auto& process : processes) {
    Settings plant = process.plant;
    plant.emplace_back("control_period", 0.01);
    plant.emplace_back("duration", 200.0);
    const auto plant_params = make_parameters(lti_process::LtiProcess::schema(), plant);
    FactoryExperiment experiment(
        [plant_params] { return std::make_unique<lti_process::LtiProcess>(plant_params); }, 5);
    PidController pid(make_parameters(PidController::schema(),
                                      {{"tuning.method", std::string("ziegler_nichols")}}));
    lti_process::LtiProcess probe(plant_params);
    const std::size_t channel = 0;
    pid.bind(probe.info(), std::span<const std::size_t>(&channel, 1));
    const Calibration c = pid.calibrate(experiment);
    const auto& check = c.report.at("joints").at(0).at("numerics_check");
    ASSERT_TRUE(check.contains("Ku_change")) << process.name << ": " << check.dump();
    EXPECT_LT(std::abs(check.at("Ku_change").get<double>()), 0.01) << process.name;
    EXPECT_LT(std::abs(check.at("Tu_change").get<double>()), 0.01) << process.name;
    EXPECT_FALSE(c.report.contains("warnings")) << process.name << ": " << c.report.dump();
  }
}

}  // namespace
}  // namespace simtune::pid
