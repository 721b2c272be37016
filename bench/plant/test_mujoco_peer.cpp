// The Simbody plant and its MuJoCo peer (the same URDF, drives, sensors and RK4; MuJoCo's own
// kinematics, composite-rigid-body mass matrix with armature and Newton-Euler bias) follow the
// same trajectory on the whole grab_and_go episode, base motion, payload and torque lag included:
// an independent engine checks the plant's equations of motion to round-off.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mujoco_peer.hpp"
#include "pd_controller.hpp"

namespace simtune::mobile_manipulator {
namespace {

Parameters episode_parameters(double collision_rate) {
  Parameters given;
  given.set("model", std::string(SIMTUNE_SOURCE_ROOT) + "/models/robots/mir100_ur5_bh282.urdf");
  given.set("scenario", std::string(SIMTUNE_SOURCE_ROOT) + "/models/scenarios/grab_and_go.yaml");
  given.set("collision.rate", collision_rate);
  // Without the encoder's rounding: with it, a round-off difference that straddles a quantum
  // (6e-6 rad) gives the two controllers different measurements and the runs part by ~1e-6 rad.
  given.set("sensor.quantisation", 0.0);
  return complete(MobileManipulatorPlant::schema(), given);
}

struct Trajectories {
  double largest_difference = 0;  // [rad] between the engines' true joint angles, any tick
  double largest_excursion = 0;   // [rad] of the Simbody plant's joints from their start
  std::size_t ticks = 0;
};

template <typename PlantT>
void tick(PlantT& plant, const PdController& pd, Observation& obs, std::vector<double>& effort) {
  plant.observe(obs);
  pd.update(obs, effort);
  ASSERT_TRUE(plant.step(effort).ok());
}

Trajectories run_both(MobileManipulatorPlant& simbody, MujocoPeerPlant& mujoco) {
  const PdController pd;
  Observation a, b;
  a.resize(simbody.info());
  b.resize(simbody.info());
  std::vector<double> ea(simbody.info().channels.size()), eb(ea.size());
  simbody.reset(3);
  mujoco.reset(3);
  const std::vector<double> start = simbody.true_positions();
  Trajectories out;
  out.ticks = static_cast<std::size_t>(
      std::llround(simbody.info().duration / simbody.info().control_period));
  for (std::size_t k = 0; k < out.ticks; ++k) {
    tick(simbody, pd, a, ea);
    tick(mujoco, pd, b, eb);
    for (std::size_t j = 0; j < ea.size(); ++j) {
      out.largest_difference =
          std::max(out.largest_difference,
                   std::abs(simbody.true_positions()[j] - mujoco.true_positions()[j]));
      out.largest_excursion =
          std::max(out.largest_excursion, std::abs(simbody.true_positions()[j] - start[j]));
    }
  }
  return out;
}

TEST(MujocoPeer, FusesTheFixedLinksAsThePlantMergesThem) {
  const Parameters params = episode_parameters(0.0);
  const MobileManipulatorPlant simbody(params);
  const MujocoPeerPlant mujoco(simbody, params);
  // World, the base and six arm links (hand and payload fused into wrist_3's body); the plant's
  // merged Simbody system has the same bodies with Ground.
  EXPECT_EQ(mujoco.arm().body_count(), 8);
  EXPECT_EQ(mujoco.arm().channel_count(), 6u);
}

TEST(MujocoPeer, FollowsThePlantsTrajectoryToRoundOffOverTheWholeEpisode) {
  const Parameters params = episode_parameters(100.0);
  MobileManipulatorPlant simbody(params);
  MujocoPeerPlant mujoco(simbody, params);
  const Trajectories t = run_both(simbody, mujoco);
  EXPECT_EQ(t.ticks, 25000u);
  // The arm really moves (the pull-in alone is 1.6 rad on the shoulder lift) ...
  EXPECT_GT(t.largest_excursion, 1.0);
  // ... and the engines agree to round-off (measured: 9e-16 rad).
  EXPECT_LT(t.largest_difference, 1e-12);
  // The same clearance monitor on the same poses.
  EXPECT_NEAR(simbody.episode_stats()["min_clearance_m"].get<double>(),
              mujoco.episode_stats()["min_clearance_m"].get<double>(), 1e-9);
}

TEST(MujocoPeer, RefusesWhatItDoesNotModel) {
  Parameters params = episode_parameters(0.0);
  params.set("integrator.method", std::string("dopri5"));
  const MobileManipulatorPlant simbody(params);
  EXPECT_THROW(MujocoPeerPlant(simbody, params), ParameterError);
}

}  // namespace
}  // namespace simtune::mobile_manipulator
