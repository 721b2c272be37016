# MuJoCo, an optional peer of bench_plant (bench/plant/mujoco_peer.hpp): Debian's libmujoco-dev
# (2.2.2 on Debian 12, installed by scripts/setup.sh). Nothing is downloaded; without it
# bench_plant is built without `--mujoco` and the peer's test is not built.
# Found by header and library, not by the package's mujocoConfig.cmake: Debian's lists
# /usr/include/libqhull_r/ among its include folders, which no installed package provides, and
# CMake refuses a target that uses it. Defines the imported target simtune::mujoco and sets
# SIMTUNE_HAVE_MUJOCO.
set(SIMTUNE_HAVE_MUJOCO OFF)
find_path(SIMTUNE_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(SIMTUNE_MUJOCO_LIBRARY mujoco)
if(NOT SIMTUNE_MUJOCO_INCLUDE_DIR OR NOT SIMTUNE_MUJOCO_LIBRARY)
  message(STATUS "simtune: MuJoCo not found: bench_plant is built without its MuJoCo peer "
                 "(install libmujoco-dev)")
  return()
endif()
# mjVERSION_HEADER is 100 * major + 10 * minor + patch (222 for 2.2.2); the peer uses 2.2's API.
file(STRINGS "${SIMTUNE_MUJOCO_INCLUDE_DIR}/mujoco/mujoco.h" _simtune_mujoco_version
     REGEX "^#define mjVERSION_HEADER [0-9]+")
string(REGEX MATCH "[0-9]+$" _simtune_mujoco_version "${_simtune_mujoco_version}")
if(NOT _simtune_mujoco_version OR _simtune_mujoco_version LESS 220 OR
   NOT _simtune_mujoco_version LESS 300)
  message(STATUS "simtune: MuJoCo header version '${_simtune_mujoco_version}' is not 2.2 to 2.x: "
                 "bench_plant is built without its MuJoCo peer")
  return()
endif()
if(NOT TARGET simtune::mujoco)
  add_library(simtune::mujoco UNKNOWN IMPORTED)
  set_target_properties(simtune::mujoco PROPERTIES
    IMPORTED_LOCATION "${SIMTUNE_MUJOCO_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${SIMTUNE_MUJOCO_INCLUDE_DIR}")
endif()
set(SIMTUNE_HAVE_MUJOCO ON)
message(STATUS "simtune: MuJoCo (header version ${_simtune_mujoco_version}) found: "
               "bench_plant --mujoco is built")
