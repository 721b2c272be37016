# simbody_mobile_manipulator: the study's plant (UR5 + MiR100 + BH282 + drill) on Simbody (the
# Release build of scripts/setup.sh, cmake/SimtuneSimbody.cmake), urdfdom, FCL and
# Boost.Odeint. The implementation is a static library shared by the plugin module, the physics
# tests and bench/plant.
# The URDF reader and the multibody system live in libs/robot_model (the model-based controllers
# build their own model of the robot with them).
find_package(fcl REQUIRED CONFIG)

add_library(simtune_mobile_manipulator_impl STATIC
  src/actuator_model.cpp
  src/base_trajectory.cpp
  src/collision_monitor.cpp
  src/imu_model.cpp
  src/joint_reference.cpp
  src/mobile_manipulator_plant.cpp
  src/scenario.cpp
  src/sensor_model.cpp
  src/simbody_simulation.cpp)
add_library(simtune::mobile_manipulator_impl ALIAS simtune_mobile_manipulator_impl)
set_target_properties(simtune_mobile_manipulator_impl PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(simtune_mobile_manipulator_impl PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(simtune_mobile_manipulator_impl
  PUBLIC simtune::core simtune::build_options simtune::robot_model Eigen3::Eigen
  PRIVATE fcl)
# Simbody with the NDEBUG setting of the library found (PUBLIC: tests and bench include it too).
simtune_use_simbody(simtune_mobile_manipulator_impl)
# Simbody 3.7's headers are not valid C++20 (ambiguous reversed operator== on its index types):
# the translation unit that includes them is C++17 (multibody_model.cpp, in libs/robot_model, is
# too); the rest of the plugin is C++20 and sees Simbody only through simbody_simulation.hpp.
set_source_files_properties(src/simbody_simulation.cpp
  PROPERTIES COMPILE_OPTIONS "-std=c++17")

simtune_add_plugin(NAME simbody_mobile_manipulator
  SOURCES src/plugin.cpp
  LIBRARIES simtune_mobile_manipulator_impl
  USES_SIMBODY)

if(SIMTUNE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
