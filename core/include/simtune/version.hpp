#pragma once
// Versions that plugins are checked against before any C++ object crosses a library boundary.
#include <cstdint>

#define SIMTUNE_VERSION_STRING "0.1.0"
// Bump whenever a public struct, a vtable or the manifest layout changes (tests/abi_layout_test.cpp
// fails if the layout changes without a bump).
#define SIMTUNE_ABI_VERSION 6u

namespace simtune {
inline constexpr std::uint32_t kAbiVersion = SIMTUNE_ABI_VERSION;
inline constexpr const char* kVersion = SIMTUNE_VERSION_STRING;
}  // namespace simtune
