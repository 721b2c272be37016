include(GoogleTest)

# On a double integrator of lti_process, when that plugin is part of the build.
if(TARGET simtune_lti_process_impl)
  add_executable(test_dob_pid test_dob_pid.cpp)
  target_link_libraries(test_dob_pid PRIVATE simtune_dob_pid_impl simtune_lti_process_impl
    simtune_testing simtune::build_options GTest::gtest_main)
  gtest_discover_tests(test_dob_pid PROPERTIES LABELS "unit")
endif()
