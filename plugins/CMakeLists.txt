# One folder per plugin library; each folder's CMakeLists.txt calls simtune_add_plugin().
file(GLOB plugin_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT plugin_dirs)
foreach(dir ${plugin_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
