# The study-stage Problem: a spec's tuning task behind the Problem interface, for
# bench_optimizers. It uses libsimtune's public study API (simtune/study_api.hpp) only.
add_library(simtune_problems_study_impl STATIC src/study_stage_problem.cpp)
set_target_properties(simtune_problems_study_impl PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(simtune_problems_study_impl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(simtune_problems_study_impl PUBLIC simtune::core
                      nlohmann_json::nlohmann_json PRIVATE simtune::build_options)

simtune_add_plugin(NAME problems_study SOURCES src/plugin.cpp
                   LIBRARIES simtune_problems_study_impl)
