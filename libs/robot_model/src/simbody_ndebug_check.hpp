#pragma once
// Simbody's CacheEntryInfo layout depends on NDEBUG, so every translation unit that includes
// Simbody must agree with the Simbody library it links on NDEBUG, or realizeTopology() crashes.
// The build (cmake/SimtuneSimbody.cmake) knows which Simbody it found and sets
// SIMTUNE_SIMBODY_NDEBUG: 1 for the Release build that scripts/setup.sh makes from Debian's source
// package (built with NDEBUG), 0 for Debian's binary package (built with asserts on).
#if !defined(SIMTUNE_SIMBODY_NDEBUG)
#error "Simbody users must be built through simtune_use_simbody() (cmake/SimtuneSimbody.cmake)"
#elif SIMTUNE_SIMBODY_NDEBUG && !defined(NDEBUG)
#error "this Simbody was built with NDEBUG: its users must define NDEBUG too"
#elif !SIMTUNE_SIMBODY_NDEBUG && defined(NDEBUG)
#error "this Simbody was built without NDEBUG: its users must not define NDEBUG"
#endif
