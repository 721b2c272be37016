cmake_minimum_required(VERSION 3.25)
project(simtune VERSION 0.1.0 DESCRIPTION "Design, tune and benchmark robot controllers on Simbody"
        LANGUAGES C CXX)

option(SIMTUNE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SIMTUNE_BUILD_TESTS "Build the test suite" ON)
option(SIMTUNE_BUILD_BENCH "Build the benchmark programs" ON)
option(SIMTUNE_FUZZ "Build the libFuzzer targets (clang; tests/fuzz)" OFF)
option(SIMTUNE_MPI "Build the MPI trial executor when Boost.MPI is found" ON)

# Where everything lands in the build tree: binaries in bin/, first-party plugins in one folder
# that the simtune binary finds without flags (lib/simtune/plugins, mirroring the install layout).
set(SIMTUNE_BIN_DIR ${PROJECT_BINARY_DIR}/bin)
set(SIMTUNE_PLUGIN_DIR ${PROJECT_BINARY_DIR}/lib/simtune/plugins)
set(SIMTUNE_LIB_DIR ${PROJECT_BINARY_DIR}/lib)
set(SIMTUNE_SOURCE_ROOT ${PROJECT_SOURCE_DIR})

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(SimtuneOptions)
include(SimtuneDependencies)
include(SimtunePlugin)

if(SIMTUNE_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(core)
add_subdirectory(libs)
add_subdirectory(plugins)
add_subdirectory(python)
if(SIMTUNE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SIMTUNE_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# Install rules and the CMake package for plugin authors (find_package(simtune)).
include(SimtuneInstall OPTIONAL)
