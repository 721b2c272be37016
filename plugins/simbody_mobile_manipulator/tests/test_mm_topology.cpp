// The NDEBUG pitfall (DESIGN.md section 9): Debian's libsimbody is built with asserts on; code
// compiled with NDEBUG sees another CacheEntryInfo layout and crashes in realizeTopology(). This
// test builds the full plant with the project's flags and realises every stage.
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace simtune::mobile_manipulator {
namespace {

TEST(MobileManipulatorTopology, PlantBuiltWithProjectFlagsRealizesEveryStage) {
#if defined(NDEBUG)
  FAIL() << "this test must be compiled without NDEBUG";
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
