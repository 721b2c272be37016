include(GoogleTest)
add_executable(test_baseline_optimizers test_baseline_optimizers.cpp)
target_link_libraries(test_baseline_optimizers PRIVATE simtune_baseline_optimizers_impl
                      simtune::build_options GTest::gtest_main)
gtest_discover_tests(test_baseline_optimizers PROPERTIES LABELS "unit")
