# A template for a simtune plugin library in its own repository. It needs only an installed
# simtune (cmake --install): configure it with -DCMAKE_PREFIX_PATH=<simtune prefix>.
#
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/opt/simtune -DCMAKE_BUILD_TYPE=Release
#   cmake --build build
#   SIMTUNE_PLUGIN_PATH=$PWD/build/plugins simtune plugins
cmake_minimum_required(VERSION 3.25)
project(simtune_example_plugins VERSION 1.0.0 LANGUAGES CXX)

find_package(simtune 0.1 REQUIRED)

# The classes live in a static library so that the plugin module and the unit tests share them.
# Hidden visibility keeps them out of the plugin's dynamic symbol table: only the manifest
# function is exported.
add_library(example_plugins_impl STATIC
  src/effort_weighted_ise.cpp
  src/gravity_estimating_pd.cpp)
set_target_properties(example_plugins_impl PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(example_plugins_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(example_plugins_impl PUBLIC simtune::core)
target_compile_options(example_plugins_impl PRIVATE -Wall -Wextra -Wpedantic)

# Builds plugins/simtune_example_plugins.so and installs it into lib/simtune/plugins.
simtune_add_plugin(NAME example_plugins SOURCES src/plugin.cpp LIBRARIES example_plugins_impl)

option(EXAMPLE_BUILD_TESTS "Build the unit tests (needs GoogleTest)" ON)
if(EXAMPLE_BUILD_TESTS)
  find_package(GTest)
  if(GTest_FOUND)
    enable_testing()
    add_executable(example_plugin_tests
      tests/test_effort_weighted_ise.cpp
      tests/test_gravity_estimating_pd.cpp)
    target_link_libraries(example_plugin_tests PRIVATE example_plugins_impl GTest::gtest_main)
    target_compile_options(example_plugin_tests PRIVATE -Wall -Wextra -Wpedantic)
    add_test(NAME example_plugin_tests COMMAND example_plugin_tests)
  else()
    message(STATUS "GoogleTest not found: the example's unit tests are not built")
  endif()
endif()
