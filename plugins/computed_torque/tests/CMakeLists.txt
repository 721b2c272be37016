include(GoogleTest)

# The targets of docs/controllers.md on the study's plant, when the Simbody plant is part of the
# build (SIMTUNE_ONLY_PLUGINS may leave it out).
if(TARGET simtune_mobile_manipulator_impl)
  add_executable(test_computed_torque test_computed_torque.cpp)
  target_link_libraries(test_computed_torque PRIVATE simtune_computed_torque_impl
    simtune_mobile_manipulator_impl simtune_testing simtune::build_options GTest::gtest_main)
  target_compile_definitions(test_computed_torque PRIVATE
    SIMTUNE_SOURCE_ROOT="${SIMTUNE_SOURCE_ROOT}")
  gtest_discover_tests(test_computed_torque PROPERTIES LABELS "integration"
    DISCOVERY_TIMEOUT 60)
endif()
