# Plugin libraries that the loader must refuse, one per load error of the registry, built out of
# tree against the installed SDK like any third-party plugin. run_external_test.cmake loads them
# and checks that each refusal is the message docs/plugin-guide.md shows.
cmake_minimum_required(VERSION 3.25)
project(simtune_broken_plugins LANGUAGES CXX)

find_package(simtune REQUIRED)

foreach(case future_abi layout_mismatch null_manifest missing_table incomplete_entry
             throwing_schema undefined_symbol)
  simtune_add_plugin(NAME broken_${case} SOURCES ${case}.cpp NO_INSTALL)
endforeach()

# A shared library named like a plugin but without the manifest function.
add_library(simtune_broken_no_manifest MODULE no_manifest.cpp)
set_target_properties(simtune_broken_no_manifest PROPERTIES PREFIX "" OUTPUT_NAME
  simtune_broken_no_manifest LIBRARY_OUTPUT_DIRECTORY ${SIMTUNE_PLUGIN_DIR})
