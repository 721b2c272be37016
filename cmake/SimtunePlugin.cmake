# simtune_add_plugin(NAME <name> SOURCES <src>... [LIBRARIES <lib>...] [USES_SIMBODY]
#                    [OUTPUT_DIR <dir>] [NO_INSTALL])
#
# Builds a plugin library simtune_<name>.so into the plugin folder, with hidden visibility and the
# ABI definitions. USES_SIMBODY compiles the plugin with the NDEBUG setting of the Simbody simtune
# was built with: a different NDEBUG changes Simbody's CacheEntryInfo layout, which crashes in
# realizeTopology() (docs/architecture.md, "Simbody and NDEBUG").
function(simtune_add_plugin)
  cmake_parse_arguments(ARG "USES_SIMBODY;NO_INSTALL" "NAME;OUTPUT_DIR" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_NAME OR NOT ARG_SOURCES)
    message(FATAL_ERROR "simtune_add_plugin needs NAME and SOURCES")
  endif()
  set(target simtune_plugin_${ARG_NAME})
  if(NOT ARG_OUTPUT_DIR)
    set(ARG_OUTPUT_DIR ${SIMTUNE_PLUGIN_DIR})
  endif()
  add_library(${target} MODULE ${ARG_SOURCES})
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME simtune_${ARG_NAME}
    PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIR}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_link_libraries(${target} PRIVATE simtune::core simtune::build_options ${ARG_LIBRARIES})
  if(ARG_USES_SIMBODY)
    simtune_match_simbody_ndebug(${target} PRIVATE)
  endif()
  if(NOT ARG_NO_INSTALL)
    install(TARGETS ${target} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/simtune/plugins)
  endif()
endfunction()

# Compile a target that includes Simbody headers with the NDEBUG setting of the Simbody library:
# SIMTUNE_SIMBODY_NDEBUG is 1 for the Release build scripts/setup.sh makes, 0 for Debian's binary
# package (asserts on). `scope` is PRIVATE or PUBLIC.
function(simtune_match_simbody_ndebug target scope)
  if(NOT DEFINED SIMTUNE_SIMBODY_NDEBUG)
    message(FATAL_ERROR "simtune_match_simbody_ndebug: SIMTUNE_SIMBODY_NDEBUG is not set")
  endif()
  target_compile_definitions(${target} ${scope} SIMTUNE_SIMBODY_NDEBUG=${SIMTUNE_SIMBODY_NDEBUG})
  if(SIMTUNE_SIMBODY_NDEBUG)
    target_compile_definitions(${target} ${scope} NDEBUG)
  else()
    target_compile_options(${target} ${scope} -UNDEBUG)
  endif()
endfunction()
