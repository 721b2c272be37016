# Libraries that several plugins share (a control law, optimiser support, test helpers). A plugin
# folder never links or includes another plugin folder's code: what two plugins need goes here.
# Every library is static (position-independent, so plugin modules can link it) and is built
# whatever SIMTUNE_ONLY_PLUGINS selects. Layout as in plugins/: src/ and, if any, tests/.
file(GLOB lib_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT lib_dirs)
foreach(dir ${lib_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
