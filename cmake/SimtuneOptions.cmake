# Build options as interface targets (no global flags). Every simtune target links
# simtune::build_options.
add_library(simtune_build_options INTERFACE)
add_library(simtune::build_options ALIAS simtune_build_options)
target_compile_features(simtune_build_options INTERFACE cxx_std_20)
target_compile_options(simtune_build_options INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic>)
if(SIMTUNE_SANITIZE)
  target_compile_options(simtune_build_options INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(simtune_build_options INTERFACE -fsanitize=address,undefined)
endif()
