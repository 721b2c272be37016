include(GoogleTest)

# On the study's plant, when the Simbody plant is part of the build.
if(TARGET simtune_mobile_manipulator_impl)
  add_executable(test_gravity_compensated_pid test_gravity_compensated_pid.cpp)
  target_link_libraries(test_gravity_compensated_pid PRIVATE
    simtune_gravity_compensated_pid_impl simtune_mobile_manipulator_impl simtune_testing
    simtune::build_options GTest::gtest_main)
  target_compile_definitions(test_gravity_compensated_pid PRIVATE
    SIMTUNE_SOURCE_ROOT="${SIMTUNE_SOURCE_ROOT}")
  gtest_discover_tests(test_gravity_compensated_pid PROPERTIES LABELS "integration"
    DISCOVERY_TIMEOUT 60)
endif()
