include(GoogleTest)
add_executable(test_problems_synthetic test_synthetic_functions.cpp)
target_link_libraries(test_problems_synthetic PRIVATE simtune_problems_synthetic_impl
                      simtune::build_options GTest::gtest_main)
gtest_discover_tests(test_problems_synthetic PROPERTIES LABELS "unit")
