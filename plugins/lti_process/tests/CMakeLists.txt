include(GoogleTest)

add_executable(test_lti_process test_lti_process.cpp)
target_link_libraries(test_lti_process PRIVATE simtune_lti_process_impl simtune_testing
  simtune::build_options
  GTest::gtest_main)
gtest_discover_tests(test_lti_process PROPERTIES LABELS "physics")

# Loads the plugin module next to libSimTKmath in one process.
find_library(SIMTUNE_SIMTKMATH NAMES SimTKmath)
if(SIMTUNE_SIMTKMATH)
  add_executable(test_lti_symbol_isolation test_symbol_isolation.cpp)
  find_library(SIMTUNE_SIMTKCOMMON NAMES SimTKcommon)
  target_link_libraries(test_lti_symbol_isolation PRIVATE simtune::core simtune::build_options
    GTest::gtest_main ${SIMTUNE_SIMTKMATH} ${SIMTUNE_SIMTKCOMMON} ${CMAKE_DL_LIBS})
  target_link_options(test_lti_symbol_isolation PRIVATE -Wl,--no-as-needed)
  target_compile_definitions(test_lti_symbol_isolation PRIVATE
    SIMTUNE_PLUGIN_DIR="${SIMTUNE_PLUGIN_DIR}")
  add_dependencies(test_lti_symbol_isolation simtune_plugin_lti_process)
  gtest_discover_tests(test_lti_symbol_isolation PROPERTIES LABELS "integration")
endif()
