include(GoogleTest)

# One executable per concept; every test finds models/ through SIMTUNE_SOURCE_ROOT.
function(mobile_manipulator_test name label)
  add_executable(${name} ${name}.cpp test_support.cpp)
  target_link_libraries(${name} PRIVATE simtune_mobile_manipulator_impl simtune_testing
                        GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SIMTUNE_SOURCE_ROOT="${SIMTUNE_SOURCE_ROOT}")
  gtest_discover_tests(${name} PROPERTIES LABELS "${label}" DISCOVERY_TIMEOUT 60)
endfunction()

find_package(urdfdom REQUIRED CONFIG)
mobile_manipulator_test(test_mm_topology physics)
mobile_manipulator_test(test_mm_energy physics)
mobile_manipulator_test(test_mm_armature physics)
mobile_manipulator_test(test_mm_bias physics)
mobile_manipulator_test(test_mm_gravity_torques physics)
target_include_directories(test_mm_gravity_torques SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(test_mm_gravity_torques PRIVATE ${urdfdom_LIBRARIES})
mobile_manipulator_test(test_mm_pendulum physics)
mobile_manipulator_test(test_mm_scenario physics)
mobile_manipulator_test(test_mm_urdf physics)
mobile_manipulator_test(test_mm_plant physics)
# The controllers' model (libs/robot_model) against the plant's dynamics; its helper writes the
# plant's equations with Simbody, so it is C++17 (docs/architecture.md, "Simbody and C++20").
mobile_manipulator_test(test_mm_controller_model physics)
target_sources(test_mm_controller_model PRIVATE plant_frame_dynamics.cpp)
set_source_files_properties(plant_frame_dynamics.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
