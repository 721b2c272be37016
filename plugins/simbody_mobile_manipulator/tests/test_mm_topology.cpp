// The NDEBUG pitfall: Simbody's CacheEntryInfo layout depends on NDEBUG, so code compiled with a
// different NDEBUG than the Simbody library (Debian's binary package has asserts on, the Release
// build of scripts/setup.sh has them off) crashes in realizeTopology(). This test is compiled with
// the flags the build gives every Simbody user, checks they match the library found, builds the
// full plant and realises every stage.
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace simtune::mobile_manipulator {
namespace {

TEST(MobileManipulatorTopology, PlantBuiltWithProjectFlagsRealizesEveryStage) {
#if defined(NDEBUG)
  EXPECT_EQ(SIMTUNE_SIMBODY_NDEBUG, 1) << "compiled with NDEBUG against an assert-enabled Simbody";
#else
  EXPECT_EQ(SIMTUNE_SIMBODY_NDEBUG, 0) << "compiled without NDEBUG against a Release Simbody";
#endif
  const auto params =
      testing::plant_parameters({{"model", testing::model_path("robots/mir100_ur5_bh282.urdf")},
                                 {"scenario", testing::model_path("scenarios/grab_and_go.yaml")}});
  MobileManipulatorPlant plant(params);
  // Ground, the base and one body per arm joint (fixed links merged), through Acceleration.
  EXPECT_EQ(plant.simulation().realize_default_state(), 1 + 1 + 6);
  EXPECT_EQ(plant.info().channels.size(), 6u);
  // And an episode step goes through every stage of the integrator as well.
  const std::vector<double> effort(6, 0.0);
  EXPECT_TRUE(plant.step(effort).ok());
}

}  // namespace
}  // namespace simtune::mobile_manipulator
