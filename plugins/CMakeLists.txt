# One folder per plugin library; each folder's CMakeLists.txt calls simtune_add_plugin().
# SIMTUNE_ONLY_PLUGINS (a list of folder names, or "none") restricts the build to some plugins,
# e.g. for a fast core-only build; empty means every plugin.
set(SIMTUNE_ONLY_PLUGINS "" CACHE STRING "Build only these plugin folders (empty: all)")
file(GLOB plugin_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT plugin_dirs)
foreach(dir ${plugin_dirs})
  get_filename_component(plugin_folder ${dir} NAME)
  if(SIMTUNE_ONLY_PLUGINS AND NOT plugin_folder IN_LIST SIMTUNE_ONLY_PLUGINS)
    continue()
  endif()
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
