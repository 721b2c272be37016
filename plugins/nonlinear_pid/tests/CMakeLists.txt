include(GoogleTest)

add_executable(test_nonlinear_pid test_nonlinear_pid.cpp)
target_link_libraries(test_nonlinear_pid PRIVATE simtune_nonlinear_pid_impl simtune_pid_impl
  simtune_lti_process_impl simtune::build_options GTest::gtest_main)
gtest_discover_tests(test_nonlinear_pid PROPERTIES LABELS "unit")
