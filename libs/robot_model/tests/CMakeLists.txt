include(GoogleTest)
add_executable(test_robot_model test_robot_model.cpp)
target_link_libraries(test_robot_model PRIVATE simtune_robot_model simtune_testing simtune::build_options
  GTest::gtest_main)
target_compile_definitions(test_robot_model PRIVATE SIMTUNE_SOURCE_ROOT="${SIMTUNE_SOURCE_ROOT}")
gtest_discover_tests(test_robot_model PROPERTIES LABELS "unit")
