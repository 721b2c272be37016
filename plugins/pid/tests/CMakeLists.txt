include(GoogleTest)

add_executable(test_pid test_pid_law.cpp test_pid_step_response.cpp test_ziegler_nichols.cpp)
target_link_libraries(test_pid PRIVATE simtune_pid_impl simtune_lti_process_impl
  simtune::build_options GTest::gtest_main)
gtest_discover_tests(test_pid PROPERTIES LABELS "physics")
