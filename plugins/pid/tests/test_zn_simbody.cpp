// Ziegler-Nichols on the study's plant (simbody.mobile_manipulator, UR5 + MiR100 + BH282 + 3.5 kg
// drill): every joint gets a finite Ku, Tu and gains, and the ZN-tuned PID keeps the grab-and-go
// episode stable. The plant's sensor delay, torque lag and sample-and-hold are what make the
// joints oscillate (docs/plant.md: a joint with no lag has no finite Ku).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "closed_loop.hpp"
#include "mobile_manipulator_plant.hpp"
#include "pid_controller.hpp"

namespace simtune::pid {
namespace {

using mobile_manipulator::MobileManipulatorPlant;
using testing::FactoryExperiment;
using testing::make_parameters;
using testing::run_closed_loop;

Parameters plant_parameters(std::int64_t substeps = 1) {
  const std::string models = std::string(SIMTUNE_SOURCE_ROOT) + "/models/";
  return make_parameters(MobileManipulatorPlant::schema(),
                         {{"model", models + "robots/mir100_ur5_bh282.urdf"},
                          {"scenario", models + "scenarios/grab_and_go.yaml"},
                          {"payload.mass", 3.5},
                          {"integrator.substeps", substeps}});
}

// The paper's experiment (bench/specs/paper.yaml: classic rule, 1.5 s trials) on the study's plant
// integrated with `substeps` RK4 steps per 1 ms tick.
Calibration paper_calibration(std::int64_t substeps) {
  const Parameters plant_params = plant_parameters(substeps);
  FactoryExperiment experiment(
      [plant_params] { return std::make_unique<MobileManipulatorPlant>(plant_params); }, 7);
  MobileManipulatorPlant plant(plant_params);
  PidController zn(
      make_parameters(PidController::schema(), {{"tuning.method", std::string("ziegler_nichols")},
                                                {"tuning.rule", std::string("classic")},
                                                {"tuning.max_duration", 1.5}}));
  std::vector<std::size_t> all{0, 1, 2, 3, 4, 5};
  zn.bind(plant.info(), all);
  return zn.calibrate(experiment);
}

TEST(ZieglerNicholsSimbody, SixJointsGetFiniteUltimatePointsAndGains) {
  const Parameters plant_params = plant_parameters();
  FactoryExperiment experiment(
      [plant_params] { return std::make_unique<MobileManipulatorPlant>(plant_params); }, 7);
  MobileManipulatorPlant plant(plant_params);
  const auto& info = plant.info();
  ASSERT_EQ(info.channels.size(), 6u);

  PidController zn(
      make_parameters(PidController::schema(), {{"tuning.method", std::string("ziegler_nichols")},
                                                {"tuning.rule", std::string("classic")},
                                                {"tuning.max_duration", 1.5}}));
  std::vector<std::size_t> all{0, 1, 2, 3, 4, 5};
  zn.bind(info, all);
  const Calibration calibration = zn.calibrate(experiment);
  EXPECT_EQ(experiment.plants_made(), 12);  // one per joint, and one for its numerics check
  const auto& joints = calibration.report.at("joints");
  ASSERT_EQ(joints.size(), 6u);
  for (std::size_t j = 0; j < 6; ++j) {
    const auto& r = joints[j];
    const double ku = r.at("Ku"), tu = r.at("Tu");
    std::printf(
        "%-14s Ku = %10.1f N*m/rad  Tu = %.4f s  kp = %9.1f  ki = %10.1f  kd = %7.2f  "
        "bias = %7.2f N*m  trials = %zu\n",
        r.at("joint").get<std::string>().c_str(), ku, tu, r.at("kp").get<double>(),
        r.at("ki").get<double>(), r.at("kd").get<double>(), r.at("bias").get<double>(),
        r.at("trials").size());
    if (std::getenv("SIMTUNE_TEST_VERBOSE"))
      for (const auto& t : r.at("trials")) std::printf("    %s\n", t.dump().c_str());
    EXPECT_EQ(r.at("joint"), info.channels[j].name);
    EXPECT_TRUE(std::isfinite(ku) && ku > 0) << j;
    EXPECT_TRUE(std::isfinite(tu) && tu > 8 * info.control_period) << j;
    for (const char* g : {"kp", "ki", "kd"})
      EXPECT_TRUE(std::isfinite(r.at(g).get<double>()) && r.at(g).get<double>() > 0) << j << g;
  }
}

// The baseline is the robot's, not the integrator's: the ultimate point found at the default
// numerics (RK4, one step per tick) equals the converged one (8 steps per tick, which agrees with
// 20 steps and with rkf78 at 1e-10 to the digits docs/controllers.md gives) within 1 % on every
// joint, and no trial classifies a swing below its measurement floor (10 encoder quanta, and the
// swing whose P effort equals the breakaway friction).
TEST(ZieglerNicholsSimbody, UltimatePointsAtTheDefaultNumericsAreTheConvergedOnes) {
  const Calibration coarse = paper_calibration(1);
  const Calibration fine = paper_calibration(8);
  const double quantum =
      MobileManipulatorPlant(plant_parameters()).info().channels[0].position_resolution;
  ASSERT_GT(quantum, 0.0);
  for (std::size_t j = 0; j < 6; ++j) {
    const auto& c = coarse.report.at("joints").at(j);
    const auto& f = fine.report.at("joints").at(j);
    const double ku = c.at("Ku"), tu = c.at("Tu"), ku_ref = f.at("Ku"), tu_ref = f.at("Tu");
    std::printf("%-14s Ku %9.1f / %9.1f (%+.3f %%)  Tu %.5f / %.5f s (%+.3f %%)\n",
                c.at("joint").get<std::string>().c_str(), ku, ku_ref, 100 * (ku / ku_ref - 1), tu,
                tu_ref, 100 * (tu / tu_ref - 1));
    EXPECT_NEAR(ku, ku_ref, 0.01 * ku_ref) << c.at("joint");
    EXPECT_NEAR(tu, tu_ref, 0.01 * tu_ref) << c.at("joint");
    // The run's own numerics check agrees, and so no warning is raised.
    EXPECT_LT(std::abs(c.at("numerics_check").at("Ku_change").get<double>()), 0.01);
    EXPECT_LT(std::abs(c.at("numerics_check").at("Tu_change").get<double>()), 0.01);
    for (const auto* calibration : {&c, &f}) {
      EXPECT_GE(calibration->at("floor").get<double>(), 10 * quantum * (1 - 1e-12));
      for (const auto& t : calibration->at("trials")) {
        const std::string outcome = t.at("outcome");
        if (outcome == "oscillating" || outcome.find("(growing)") != std::string::npos) {
          EXPECT_GE(t.at("swing_min").get<double>(), 10 * quantum) << t.dump();
          EXPECT_GE(t.at("swing_min").get<double>(), t.at("floor").get<double>()) << t.dump();
        }
      }
    }
  }
  EXPECT_FALSE(coarse.report.contains("warnings")) << coarse.report.at("warnings").dump();
}

// The study's baseline recipe (bench/specs/paper.yaml): classic ZN gains with conditional
// integration. Without anti-windup the integrators (Ki of 1e5-1e6) wind up while a joint sits at
// its torque limit and wrist_3 leaves its range about 1.2 s into the manoeuvre; with clamping the
// six loops stay bounded over the whole 25 s grab-and-go and the three load-bearing joints track
// within a few centiradians.
TEST(ZieglerNicholsSimbody, ZnTunedPidWithClampingTracksGrabAndGo) {
  const Parameters plant_params = plant_parameters();
  FactoryExperiment experiment(
      [plant_params] { return std::make_unique<MobileManipulatorPlant>(plant_params); }, 7);
  MobileManipulatorPlant plant(plant_params);
  const auto& info = plant.info();
  PidController zn(
      make_parameters(PidController::schema(), {{"tuning.method", std::string("ziegler_nichols")},
                                                {"tuning.rule", std::string("classic")},
                                                {"antiwindup.method", std::string("clamping")},
                                                {"tuning.max_duration", 1.5}}));
  std::vector<std::size_t> all{0, 1, 2, 3, 4, 5};
  zn.bind(info, all);
  const Calibration calibration = zn.calibrate(experiment);
  // The grab-and-go episode with the tuned gains.
  PidController tuned(calibration.parameters);
  EXPECT_FALSE(tuned.needs_calibration());
  const auto ticks = static_cast<std::size_t>(std::llround(info.duration / info.control_period));
  StepStatus status;
  const auto samples = run_closed_loop(plant, tuned, ticks, 7, &status);
  ASSERT_EQ(samples.size(), ticks) << "the episode stopped early: " << status.detail;
  // The ZN loops end in a small saturated limit cycle (docs/reproduction.md), so the error is
  // judged by its peak over the episode and its RMS over the final 2 s hold, not at one tick.
  const std::size_t hold_ticks = std::min<std::size_t>(ticks, 2000);
  std::vector<double> worst(6, 0.0), hold_sq(6, 0.0);
  for (std::size_t k = 0; k < samples.size(); ++k)
    for (std::size_t j = 0; j < 6; ++j) {
      const double e = samples[k].q_ref[j] - samples[k].q[j];
      worst[j] = std::max(worst[j], std::abs(e));
      if (k + hold_ticks >= samples.size()) hold_sq[j] += e * e;
    }
  for (std::size_t j = 0; j < 6; ++j) {
    const double hold_rms = std::sqrt(hold_sq[j] / static_cast<double>(hold_ticks));
    std::printf("%-14s peak |e| = %.4f rad, RMS e over the last 2 s = %.2e rad\n",
                info.channels[j].name.c_str(), worst[j], hold_rms);
    EXPECT_LT(worst[j], 0.2) << info.channels[j].name;
    // The load-bearing joints hold within a centiradian; the light wrists (28 N*m, little
    // inertia about their axes) keep a limit cycle of up to 0.1 rad that is bounded, not growing.
    EXPECT_LT(hold_rms, j < 3 ? 0.01 : 0.1) << info.channels[j].name;
  }
}

}  // namespace
}  // namespace simtune::pid
