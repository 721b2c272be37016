include(GoogleTest)

add_executable(test_nonlinear_pid test_nonlinear_pid.cpp)
target_link_libraries(test_nonlinear_pid PRIVATE simtune_nonlinear_pid_impl simtune_testing
  simtune::build_options GTest::gtest_main)
gtest_discover_tests(test_nonlinear_pid PROPERTIES LABELS "unit")

# Equivalence with `pid` in closed loop on an lti_process plant, when both plugins are part of
# the build (SIMTUNE_ONLY_PLUGINS may leave them out).
if(TARGET simtune_pid_impl AND TARGET simtune_lti_process_impl)
  add_executable(test_nonlinear_pid_vs_pid test_nonlinear_pid_vs_pid.cpp)
  target_link_libraries(test_nonlinear_pid_vs_pid PRIVATE simtune_nonlinear_pid_impl
    simtune_pid_impl simtune_lti_process_impl simtune_testing simtune::build_options
    GTest::gtest_main)
  gtest_discover_tests(test_nonlinear_pid_vs_pid PROPERTIES LABELS "unit")
endif()
