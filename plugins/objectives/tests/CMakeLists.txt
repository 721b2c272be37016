include(GoogleTest)
add_executable(objectives_tests
  metrics_test.cpp
  quadratic_cost_test.cpp
  integral_error_cost_test.cpp
  even_samples_test.cpp)
target_link_libraries(objectives_tests PRIVATE simtune_objectives_impl simtune_testing
                      simtune::build_options GTest::gtest_main)
gtest_discover_tests(objectives_tests PROPERTIES LABELS "unit")
