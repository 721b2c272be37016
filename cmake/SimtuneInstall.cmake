# Install rules and the CMake package that plugin authors use with find_package(simtune).
#
# `cmake --install <build dir> --prefix <prefix>` lays out:
#   bin/simtune                             the CLI (its rule is in core/app/CMakeLists.txt)
#   bin/bench_optimizers                    optimisers on Problem plugins, third-party ones too
#                                           (rule in bench/optimizers/CMakeLists.txt; with
#                                           SIMTUNE_BUILD_BENCH, the default)
#   lib/libsimtune.so*                      libsimtune, exported as simtune::core
#   lib/simtune/plugins/simtune_*.so        the first-party plugins (rule in simtune_add_plugin)
#   include/simtune/*.hpp                   the public headers only (core/src stays private)
#   lib/cmake/simtune/                      simtuneConfig.cmake, the version file, the exported
#                                           targets and SimtunePlugin.cmake (simtune_add_plugin)
#   share/simtune/models/                   robots, scenarios and suites
#   share/simtune/simtune_report.py         (rule in core/report/CMakeLists.txt)
# Included at the end of the top-level CMakeLists.txt, after every target exists.
include(CMakePackageConfigHelpers)

set(SIMTUNE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/simtune)

# The ABI version plugins are checked against, read from the header that defines it, so that the
# package can report it (simtune_ABI_VERSION) without a second source of truth.
file(STRINGS ${PROJECT_SOURCE_DIR}/core/include/simtune/version.hpp simtune_abi_line
     REGEX "^#define SIMTUNE_ABI_VERSION ")
string(REGEX REPLACE "^#define SIMTUNE_ABI_VERSION ([0-9]+)u?.*$" "\\1" SIMTUNE_ABI_VERSION_NUMBER
                     "${simtune_abi_line}")
if(NOT SIMTUNE_ABI_VERSION_NUMBER MATCHES "^[0-9]+$")
  message(FATAL_ERROR "cannot read SIMTUNE_ABI_VERSION from core/include/simtune/version.hpp")
endif()

# libsimtune as simtune::core for consumers. The public headers use C++20 (std::span), so the
# requirement travels with the target. A sanitized libsimtune references the sanitizer runtimes,
# so programs that link it must link them too (plugins, being modules, would load without).
set_target_properties(simtune_core PROPERTIES EXPORT_NAME core)
set_property(TARGET simtune_core APPEND PROPERTY INTERFACE_COMPILE_FEATURES cxx_std_20)
if(SIMTUNE_SANITIZE)
  set_property(TARGET simtune_core APPEND PROPERTY INTERFACE_LINK_OPTIONS
               "$<INSTALL_INTERFACE:-fsanitize=address,undefined>")
endif()

install(TARGETS simtune_core EXPORT simtuneTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# Only the public headers: core/include/simtune/*.hpp (registry, spec, study, ... in core/src are
# internals and are not installed).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/core/include/simtune
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp")

install(EXPORT simtuneTargets NAMESPACE simtune:: FILE simtuneTargets.cmake
        DESTINATION ${SIMTUNE_INSTALL_CMAKEDIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/simtuneConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/simtuneConfig.cmake
  INSTALL_DESTINATION ${SIMTUNE_INSTALL_CMAKEDIR}
  PATH_VARS CMAKE_INSTALL_BINDIR CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_DATADIR)
# 0.x releases may break the API in a minor release; the ABI check in the loader is the final word.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/simtuneConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES
  ${PROJECT_BINARY_DIR}/cmake/simtuneConfig.cmake
  ${PROJECT_BINARY_DIR}/cmake/simtuneConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/SimtunePlugin.cmake
  DESTINATION ${SIMTUNE_INSTALL_CMAKEDIR})

install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/simtune/models)
