# Every dependency comes from a Debian package installed by scripts/setup.sh; nothing is
# downloaded at build time. A missing package stops configuration with the package to install.
macro(simtune_require pkg debian)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR "simtune needs ${pkg}: install the Debian package '${debian}' "
                        "(scripts/setup.sh installs every dependency)")
  endif()
endmacro()

find_package(Threads REQUIRED)
simtune_require(yaml-cpp libyaml-cpp-dev)
simtune_require(nlohmann_json nlohmann-json3-dev)
simtune_require(spdlog libspdlog-dev)
simtune_require(fmt libfmt-dev)
simtune_require(CLI11 libcli11-dev)
simtune_require(SQLite3 libsqlite3-dev)
simtune_require(Boost libboost-filesystem-dev COMPONENTS filesystem)
simtune_require(Eigen3 libeigen3-dev NO_MODULE)
if(SIMTUNE_BUILD_TESTS)
  simtune_require(GTest libgtest-dev)
endif()
include(SimtuneSimbody)
