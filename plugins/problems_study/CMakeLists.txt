# The study-stage Problem: a spec's tuning task behind the Problem interface, for
# bench_optimizers. It uses libsimtune's public study API (simtune/study_api.hpp) only.
add_library(simtune_problems_study_impl STATIC study_stage_problem.cpp)
set_target_properties(simtune_problems_study_impl PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(simtune_problems_study_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(simtune_problems_study_impl PUBLIC simtune::core
                      nlohmann_json::nlohmann_json PRIVATE simtune::build_options)

simtune_add_plugin(NAME problems_study SOURCES plugin.cpp LIBRARIES simtune_problems_study_impl)

if(SIMTUNE_BUILD_TESTS)
  include(GoogleTest)
  add_executable(test_problems_study tests/test_study_stage_problem.cpp)
  target_link_libraries(test_problems_study PRIVATE simtune_problems_study_impl
                        simtune::build_options GTest::gtest_main)
  # The problem and the study find the first-party plugins here.
  gtest_discover_tests(test_problems_study PROPERTIES LABELS "integration"
                       ENVIRONMENT "SIMTUNE_PLUGIN_PATH=${SIMTUNE_PLUGIN_DIR}")
  add_dependencies(test_problems_study simtune_plugin_lti_process simtune_plugin_pid
                   simtune_plugin_nonlinear_pid simtune_plugin_objectives
                   simtune_plugin_baseline_optimizers)
endif()
