// computed_torque on the study's plant (UR5 on the MiR100, 3.5 kg drill, grab_and_go) with ideal
// drives and sensors (no torque lag, no friction, no sensor delay, no quantisation, true
// velocities, an IMU without delay or noise) and the exact model: the feedback only cleans up the
// numerics of the zero-order hold, so the arm follows its reference within 1e-4 rad on every
// joint; and the base feed-forward cuts the peak error after base_stop by at least 10x against the
// same controller without it. A controller that asks for a signal the plant records only as ground
// truth, or does not have, is refused at bind time naming both.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "closed_loop.hpp"
#include "computed_torque.hpp"
#include "expect_throws.hpp"
#include "mobile_manipulator_plant.hpp"
#include "simtune/error.hpp"

namespace simtune::computed_torque {
namespace {

using testing::make_parameters;

std::string scientific(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3e", v);
  return text;
}
using testing::Settings;

std::string model_path(const std::string& relative) {
  return std::string(SIMTUNE_SOURCE_ROOT) + "/models/" + relative;
}

std::unique_ptr<mobile_manipulator::MobileManipulatorPlant> ideal_plant(
    const std::string& scenario) {
  return std::make_unique<mobile_manipulator::MobileManipulatorPlant>(
      make_parameters(mobile_manipulator::MobileManipulatorPlant::schema(),
                      {{"model", model_path("robots/mir100_ur5_bh282.urdf")},
                       {"scenario", model_path("scenarios/" + scenario)},
                       {"actuator.lag", 0.0},
                       {"sensor.delay_ticks", std::int64_t{0}},
                       {"sensor.quantisation", 0.0},
                       {"sensor.velocity", std::string("true")},
                       {"imu.delay_ticks", std::int64_t{0}},
                       {"friction.viscous", std::vector<double>{0.0}},
                       {"friction.coulomb", std::vector<double>{0.0}},
                       {"collision.rate", 0.0}}));
}

Settings exact_model(bool feed_forward) {
  return {{"model", model_path("robots/mir100_ur5_bh282.urdf")},
          {"omega", std::vector<double>{30.0}},
          {"zeta", std::vector<double>{1.0}},
          {"base_feed_forward", feed_forward}};
}

// Largest |q_true - q_ref| over all joints in [from, to] s of an episode of `seconds`.
struct Tracking {
  double whole = 0, after_stop = 0;
};
Tracking track(mobile_manipulator::MobileManipulatorPlant& plant, ComputedTorque& controller,
               double seconds, double stop_time) {
  const auto& info = plant.info();
  std::vector<std::size_t> all(info.channels.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  controller.bind(info, all);
  controller.reset();
  plant.reset(1);
  Observation obs;
  std::vector<double> effort(all.size(), 0.0);
  Tracking t;
  const auto ticks = static_cast<std::size_t>(std::llround(seconds / info.control_period));
  for (std::size_t k = 0; k <= ticks; ++k) {
    plant.observe(obs);
    for (std::size_t c = 0; c < all.size(); ++c) {
      const double e = std::abs(plant.true_positions()[c] - obs.q_ref[c]);
      t.whole = std::max(t.whole, e);
      if (obs.time >= stop_time && obs.time <= stop_time + 1.0)
        t.after_stop = std::max(t.after_stop, e);
    }
    controller.update(obs, effort);
    if (!plant.step(effort).ok()) {
      ADD_FAILURE() << "the plant stopped at t = " << obs.time;
      break;
    }
  }
  return t;
}

double base_stop_time(const PlantInfo& info) {
  for (const auto& e : info.events)
    if (e.label == "base_stop") return e.time;
  ADD_FAILURE() << "no base_stop event";
  return 0;
}

TEST(ComputedTorque, ExactModelAndIdealDrivesTrackGrabAndGoWithin1e4) {
  auto plant = ideal_plant("grab_and_go.yaml");
  ComputedTorque ct(make_parameters(ComputedTorque::schema(), exact_model(true)));
  const Tracking t = track(*plant, ct, plant->info().duration, base_stop_time(plant->info()));
  RecordProperty("max_error_rad", scientific(t.whole));
  EXPECT_LT(t.whole, 1e-4);
}

TEST(ComputedTorque, BaseFeedForwardCutsThePeakErrorAfterBaseStopTenfold) {
  auto plant = ideal_plant("hard_stop.yaml");
  const double stop = base_stop_time(plant->info());
  ComputedTorque with(make_parameters(ComputedTorque::schema(), exact_model(true)));
  ComputedTorque without(make_parameters(ComputedTorque::schema(), exact_model(false)));
  const Tracking a = track(*plant, with, plant->info().duration, stop);
  const Tracking b = track(*plant, without, plant->info().duration, stop);
  RecordProperty("peak_after_stop_with", scientific(a.after_stop));
  RecordProperty("peak_after_stop_without", scientific(b.after_stop));
  EXPECT_GT(b.after_stop, 1e-4);  // the stop does disturb the arm without the feed-forward
  EXPECT_GT(b.after_stop, 10 * a.after_stop);
}

TEST(ComputedTorque, RefusesSignalsThePlantDoesNotMeasureNamingSignalAndPlant) {
  ComputedTorque ct(make_parameters(ComputedTorque::schema(), exact_model(true)));
  auto plant = ideal_plant("static_hold.yaml");
  PlantInfo info = plant->info();
  // The same plant if its IMU were ground truth only.
  for (auto it = info.extra_names.begin(); it != info.extra_names.end();) {
    if (it->rfind("imu.", 0) == 0) {
      info.truth_names.push_back(*it);
      it = info.extra_names.erase(it);
    } else {
      ++it;
    }
  }
  const std::vector<std::size_t> all = {0, 1, 2, 3, 4, 5};
  const auto e = ::simtune::testing::thrown<ParameterError>([&] { ct.bind(info, all); }, "");
  ASSERT_TRUE(e) << "a truth-only signal was accepted";
  EXPECT_EQ(e->key(), "base_feed_forward");
  const std::string what = e->what();
  EXPECT_NE(what.find("imu.accel_x"), std::string::npos) << what;
  EXPECT_NE(what.find("simbody.mobile_manipulator"), std::string::npos) << what;
  EXPECT_NE(what.find("ground truth"), std::string::npos) << what;
  info.truth_names.clear();
  SIMTUNE_EXPECT_THROWS_MESSAGE(ct.bind(info, all), ParameterError, "does not have");
  // Without the feed-forward no IMU is needed.
  ComputedTorque plain(make_parameters(ComputedTorque::schema(), exact_model(false)));
  EXPECT_NO_THROW(plain.bind(info, all));
}

}  // namespace
}  // namespace simtune::computed_torque
