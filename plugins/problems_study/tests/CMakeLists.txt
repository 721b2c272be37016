# The tests run a real study (lti.process, pid, nonlinear_pid, iae_cost, random_search): built
# only when those plugins are part of the build, so that SIMTUNE_ONLY_PLUGINS=problems_study
# builds this plugin on its own.
set(problems_study_test_plugins lti_process pid nonlinear_pid objectives baseline_optimizers)
foreach(plugin ${problems_study_test_plugins})
  if(NOT TARGET simtune_plugin_${plugin})
    message(STATUS "simtune: test_problems_study not built (plugin ${plugin} is not)")
    return()
  endif()
endforeach()
include(GoogleTest)
add_executable(test_problems_study test_study_stage_problem.cpp)
target_link_libraries(test_problems_study PRIVATE simtune_problems_study_impl simtune_testing
                      simtune::build_options GTest::gtest_main)
# The problem and the study find the first-party plugins here.
gtest_discover_tests(test_problems_study PROPERTIES LABELS "integration"
                     ENVIRONMENT "SIMTUNE_PLUGIN_PATH=${SIMTUNE_PLUGIN_DIR}")
foreach(plugin ${problems_study_test_plugins})
  add_dependencies(test_problems_study simtune_plugin_${plugin})
endforeach()
