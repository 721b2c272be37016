# robot_model: the robot read from a URDF (robot_description), its Simbody multibody system
# (multibody_model), both shared by the Simbody plant and the model-based controllers, and the
# controllers' own model of the arm on its moving base (robot_model.hpp: M, g, c, the base-induced
# torques, inverse dynamics, with declared mismatch from the plant's truth). On Simbody (the
# Release build of scripts/setup.sh, cmake/SimtuneSimbody.cmake) and urdfdom.
find_package(urdfdom REQUIRED CONFIG)
find_package(console_bridge REQUIRED CONFIG)  # urdfdom's logger; its errors are collected

add_library(simtune_robot_model STATIC
  src/model_parameters.cpp
  src/multibody_model.cpp
  src/robot_description.cpp
  src/robot_model.cpp)
add_library(simtune::robot_model ALIAS simtune_robot_model)
set_target_properties(simtune_robot_model PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(simtune_robot_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(simtune_robot_model SYSTEM PUBLIC ${urdfdom_INCLUDE_DIRS})
target_link_libraries(simtune_robot_model
  PUBLIC simtune::core Eigen3::Eigen
  PRIVATE simtune::build_options ${urdfdom_LIBRARIES} console_bridge::console_bridge)
# Simbody with the NDEBUG setting of the library found (PUBLIC: multibody_model.hpp includes it).
simtune_use_simbody(simtune_robot_model)
# Simbody 3.7's headers are not valid C++20 (docs/architecture.md): the files that include them
# are C++17; robot_model.hpp includes no Simbody and is C++17- and C++20-clean.
set_source_files_properties(src/multibody_model.cpp src/robot_model.cpp
  PROPERTIES COMPILE_OPTIONS "-std=c++17")

if(SIMTUNE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
