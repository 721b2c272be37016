include(GoogleTest)

add_executable(test_pid test_pid_law.cpp)
target_link_libraries(test_pid PRIVATE simtune_pid_impl simtune_testing simtune::build_options
  GTest::gtest_main)
gtest_discover_tests(test_pid PROPERTIES LABELS "unit")

# Closed-loop tests on the linear processes of the lti_process plugin, when it is part of the
# build (SIMTUNE_ONLY_PLUGINS may leave it out).
if(TARGET simtune_lti_process_impl)
  add_executable(test_pid_on_lti test_pid_step_response.cpp test_ziegler_nichols.cpp
    test_measurement_floor.cpp)
  target_link_libraries(test_pid_on_lti PRIVATE simtune_pid_impl simtune_lti_process_impl
    simtune_testing simtune::build_options GTest::gtest_main)
  gtest_discover_tests(test_pid_on_lti PROPERTIES LABELS "physics")
endif()

# Ziegler-Nichols on the study's plant, when its plugin is part of the build. About 35 s in
# Release (six joints, ~20 trials each); not built under the sanitizers to keep CI time bounded.
if(TARGET simtune_mobile_manipulator_impl AND NOT SIMTUNE_SANITIZE)
  add_executable(test_pid_simbody test_zn_simbody.cpp)
  target_link_libraries(test_pid_simbody PRIVATE simtune_pid_impl simtune_mobile_manipulator_impl
    simtune_testing simtune::build_options GTest::gtest_main)
  target_compile_definitions(test_pid_simbody PRIVATE SIMTUNE_SOURCE_ROOT="${SIMTUNE_SOURCE_ROOT}")
  gtest_discover_tests(test_pid_simbody PROPERTIES LABELS "integration" DISCOVERY_TIMEOUT 60)
endif()
