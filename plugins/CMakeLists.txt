# One folder per plugin library, laid out alike: CMakeLists.txt (the implementation library and
# simtune_add_plugin()), src/, and tests/ with its own CMakeLists.txt. A plugin folder never links
# or includes another plugin folder: code that two plugins share lives in libs/.
#
# SIMTUNE_ONLY_PLUGINS (a list of folder names, or "none") restricts the build to some plugins,
# e.g. for a fast core-only build; empty means every plugin. Every plugin builds on its own.
set(SIMTUNE_ONLY_PLUGINS "" CACHE STRING "Build only these plugin folders (empty: all)")
file(GLOB plugin_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT plugin_dirs)
set(selected_plugin_dirs "")
foreach(dir ${plugin_dirs})
  get_filename_component(plugin_folder ${dir} NAME)
  if(SIMTUNE_ONLY_PLUGINS AND NOT plugin_folder IN_LIST SIMTUNE_ONLY_PLUGINS)
    continue()
  endif()
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
    list(APPEND selected_plugin_dirs ${dir})
  endif()
endforeach()

# The tests after every selected plugin, so that a test which needs a second plugin (a controller
# on the lti_process plant, say) can ask `if(TARGET ...)` whatever the folders' order.
if(SIMTUNE_BUILD_TESTS)
  foreach(dir ${selected_plugin_dirs})
    get_property(added DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
    if(EXISTS ${dir}/tests/CMakeLists.txt AND NOT ${dir}/tests IN_LIST added)
      add_subdirectory(${dir}/tests)
    endif()
  endforeach()
endif()
