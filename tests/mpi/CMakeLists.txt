# The MPI trial executor end to end: 2-rank runs and benches against single-process ones, a worker
# that dies mid-trial and one that hangs. Built when the MPI executor is (cmake/SimtuneMpi.cmake)
# and mpirun exists; each test starts `mpirun --oversubscribe -np 2` on loopback.
if(NOT SIMTUNE_HAVE_MPI OR NOT SIMTUNE_MPIEXEC)
  return()
endif()
include(GoogleTest)

set(MPI_TEST_PLUGIN_DIR ${PROJECT_BINARY_DIR}/tests/mpi/plugins)
simtune_add_plugin(NAME test_mpi_fragile SOURCES fragile_controller.cpp
  OUTPUT_DIR ${MPI_TEST_PLUGIN_DIR} NO_INSTALL)

add_executable(mpi_tests mpi_test.cpp)
target_link_libraries(mpi_tests PRIVATE simtune::build_options GTest::gtest_main
  nlohmann_json::nlohmann_json)
target_include_directories(mpi_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(mpi_tests PRIVATE
  SIMTUNE_BINARY="$<TARGET_FILE:simtune>"
  SIMTUNE_MPIEXEC="${SIMTUNE_MPIEXEC}"
  TEST_PLUGIN_DIR="${PROJECT_BINARY_DIR}/tests/plugins/good"
  SIMTUNE_SOURCE_ROOT="${PROJECT_SOURCE_DIR}"
  MPI_TEST_PLUGIN_DIR="${MPI_TEST_PLUGIN_DIR}")
add_dependencies(mpi_tests simtune simtune_plugin_test_plugins simtune_plugin_test_mpi_fragile)

# RUN_SERIAL: several ranks each, on a 2-core machine; running them beside other tests only
# makes every test slower.
gtest_discover_tests(mpi_tests PROPERTIES LABELS "integration" RUN_SERIAL TRUE TIMEOUT 300
  DISCOVERY_TIMEOUT 60)
