# Cross-cutting tests: registry and ABI, spec errors, the episode loop, studies, the CLI.
include(GoogleTest)

set(TEST_PLUGIN_ROOT ${PROJECT_BINARY_DIR}/tests/plugins)
simtune_add_plugin(NAME test_plugins SOURCES plugins/test_plugins.cpp
  OUTPUT_DIR ${TEST_PLUGIN_ROOT}/good NO_INSTALL)
simtune_add_plugin(NAME wrong_abi SOURCES plugins/wrong_abi_plugin.cpp
  OUTPUT_DIR ${TEST_PLUGIN_ROOT}/wrong_abi NO_INSTALL)
simtune_add_plugin(NAME duplicate SOURCES plugins/duplicate_plugin.cpp
  OUTPUT_DIR ${TEST_PLUGIN_ROOT}/duplicate NO_INSTALL)
add_library(simtune_not_a_plugin MODULE plugins/no_manifest_library.cpp)
set_target_properties(simtune_not_a_plugin PROPERTIES PREFIX "" OUTPUT_NAME simtune_not_a_plugin
  LIBRARY_OUTPUT_DIRECTORY ${TEST_PLUGIN_ROOT}/no_manifest)
target_link_libraries(simtune_not_a_plugin PRIVATE simtune::build_options)

file(GLOB core_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(core_tests ${core_test_sources})
target_link_libraries(core_tests PRIVATE simtune::core simtune_testing simtune::build_options
  GTest::gtest_main
  yaml-cpp SQLite::SQLite3)
target_include_directories(core_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
target_compile_definitions(core_tests PRIVATE
  TEST_PLUGIN_ROOT="${TEST_PLUGIN_ROOT}"
  SIMTUNE_BINARY="$<TARGET_FILE:simtune>"
  SIMTUNE_FIRST_PARTY_PLUGIN_DIR="${SIMTUNE_PLUGIN_DIR}"
  SIMTUNE_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
add_dependencies(core_tests simtune simtune_plugin_test_plugins simtune_plugin_wrong_abi
  simtune_plugin_duplicate simtune_not_a_plugin)
gtest_discover_tests(core_tests PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 60)

# Further test areas, each in its own folder (fuzz, hostile trials, faulty plugins, the
# out-of-tree plugin, MPI).
file(GLOB test_areas LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT test_areas)
foreach(dir ${test_areas})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Every C++ source and header of the project follows .clang-format (checked, not rewritten).
find_program(CLANG_FORMAT_EXECUTABLE NAMES clang-format clang-format-14)
if(CLANG_FORMAT_EXECUTABLE)
  file(GLOB_RECURSE formatted_sources CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/core/*.cpp ${PROJECT_SOURCE_DIR}/core/*.hpp
    ${PROJECT_SOURCE_DIR}/libs/*.cpp ${PROJECT_SOURCE_DIR}/libs/*.hpp
    ${PROJECT_SOURCE_DIR}/plugins/*.cpp ${PROJECT_SOURCE_DIR}/plugins/*.hpp
    ${PROJECT_SOURCE_DIR}/tests/*.cpp ${PROJECT_SOURCE_DIR}/tests/*.hpp
    ${PROJECT_SOURCE_DIR}/bench/*.cpp ${PROJECT_SOURCE_DIR}/bench/*.hpp
    ${PROJECT_SOURCE_DIR}/docs/*.cpp ${PROJECT_SOURCE_DIR}/docs/*.hpp)
  add_test(NAME clang_format
    COMMAND ${CLANG_FORMAT_EXECUTABLE} --dry-run -Werror --style=file ${formatted_sources}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(clang_format PROPERTIES LABELS "unit")
endif()
