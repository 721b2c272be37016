# Which Simbody the plant builds on. scripts/setup.sh builds Simbody 3.7 in Release from Debian's
# own source package into SIMTUNE_SIMBODY_PREFIX; when that build is there it is used, otherwise
# Debian's binary libsimbody-dev (built with asserts on, about 2x slower: docs/performance.md).
#
# Simbody's CacheEntryInfo layout depends on NDEBUG, so its users must be compiled with the same
# NDEBUG as the library (a mismatch crashes in realizeTopology()). SIMTUNE_SIMBODY_NDEBUG records
# which one was found; simtune_use_simbody() links a target and sets NDEBUG to match, and
# src/simbody_ndebug_check.hpp in the plant refuses to compile a mismatch.
set(SIMTUNE_SIMBODY_PREFIX "/opt/simtune/simbody-3.7-release" CACHE PATH
    "prefix of the Release Simbody built by scripts/setup.sh")
option(SIMTUNE_USE_DEBIAN_SIMBODY "use Debian's binary libsimbody-dev even if a Release build exists"
       OFF)

if(NOT SIMTUNE_USE_DEBIAN_SIMBODY AND EXISTS "${SIMTUNE_SIMBODY_PREFIX}/share/simtune/simbody-build.txt")
  # Force the prefix's package file even if an earlier configure cached Debian's in Simbody_DIR.
  set(Simbody_DIR "${SIMTUNE_SIMBODY_PREFIX}/lib/cmake/simbody" CACHE PATH
      "Simbody's package folder" FORCE)
  find_package(Simbody REQUIRED CONFIG PATHS "${SIMTUNE_SIMBODY_PREFIX}" NO_DEFAULT_PATH)
  set(SIMTUNE_SIMBODY_NDEBUG 1)
  # The installed plugin finds the Release Simbody without LD_LIBRARY_PATH.
  get_filename_component(_simtune_simbody_libdir "${Simbody_LIB_DIR}" ABSOLUTE)
  list(APPEND CMAKE_INSTALL_RPATH "${_simtune_simbody_libdir}")
  message(STATUS "simtune: Simbody ${Simbody_VERSION} Release build from ${SIMTUNE_SIMBODY_PREFIX}")
else()
  if(Simbody_DIR MATCHES "^${SIMTUNE_SIMBODY_PREFIX}")
    unset(Simbody_DIR CACHE)
  endif()
  simtune_require(Simbody libsimbody-dev CONFIG)
  set(SIMTUNE_SIMBODY_NDEBUG 0)
  if(NOT SIMTUNE_USE_DEBIAN_SIMBODY)
    message(WARNING "simtune: no Release Simbody in ${SIMTUNE_SIMBODY_PREFIX} (scripts/setup.sh "
                    "builds it); using Debian's libsimbody-dev, built with asserts on and about "
                    "2x slower")
  endif()
endif()

# Links `target` to Simbody (PUBLIC: its users include Simbody headers through it) with the
# matching NDEBUG setting.
function(simtune_use_simbody target)
  target_include_directories(${target} SYSTEM PUBLIC ${Simbody_INCLUDE_DIR})
  target_link_libraries(${target} PUBLIC ${Simbody_LIBRARIES})
  simtune_match_simbody_ndebug(${target} PUBLIC)
endfunction()
