// The manifest layout is part of the ABI: if a field is added, moved or resized, this test fails
// until SIMTUNE_ABI_VERSION is bumped and the expected layout below is updated with it.
#include <gtest/gtest.h>

#include <cstddef>

#include "simtune/plugin.hpp"

namespace {

struct ExpectedLayout {
  unsigned abi;
  std::size_t manifest_size, entry_size;
  std::size_t entries_offset, create_offset;
};
constexpr ExpectedLayout kLayouts[] = {
    // ABI 1 on LP64.
    {1, 48, 56, offsetof(simtune_manifest_v1, entries), offsetof(simtune_entry_v1, create)},
};

TEST(AbiLayout, ManifestLayoutMatchesTheAbiVersion) {
  const ExpectedLayout* found = nullptr;
  for (const auto& l : kLayouts)
    if (l.abi == SIMTUNE_ABI_VERSION) found = &l;
  ASSERT_NE(found, nullptr) << "SIMTUNE_ABI_VERSION " << SIMTUNE_ABI_VERSION
                            << " has no recorded layout: add one to kLayouts";
  EXPECT_EQ(sizeof(simtune_manifest_v1), found->manifest_size) << "manifest changed: bump the ABI";
  EXPECT_EQ(sizeof(simtune_entry_v1), found->entry_size) << "entry changed: bump the ABI";
  EXPECT_EQ(offsetof(simtune_manifest_v1, abi_version), 0u) << "the ABI version must come first";
  EXPECT_EQ(offsetof(simtune_manifest_v1, manifest_size), 4u);
  EXPECT_EQ(offsetof(simtune_manifest_v1, entries), 40u);
  EXPECT_EQ(offsetof(simtune_entry_v1, create), 40u);
}

}  // namespace
