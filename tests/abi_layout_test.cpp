// The manifest layout and the public value types that cross the plugin boundary are part of the
// ABI: if a field is added, moved or resized, this test fails until SIMTUNE_ABI_VERSION is bumped
// and the expected layout below is updated with it. (A reordered or added virtual function keeps
// every size; docs/plugin-guide.md's ABI rules cover that case, which no size can catch.)
#include <gtest/gtest.h>

#include <cstddef>
#include <iterator>

#include "simtune/metrics.hpp"
#include "simtune/simtune.hpp"

namespace {

struct ExpectedLayout {
  unsigned abi;
  std::size_t manifest_size, entry_size;
};
constexpr ExpectedLayout kLayouts[] = {
    // ABI 1 on LP64.
    {1, 48, 56},
    // ABI 2: controller capabilities (Calibratable, ExposesLinearGains), ParamSpec::seeded_by.
    {2, 48, 56},
    // ABI 3: ChannelInfo's measurement floor (resolution, noise, breakaway effort),
    // Plant::refine_numerics.
    {3, 48, 56},
    // ABI 4: PlantInfo::truth_names, Observation::qdd_ref, Plant::observe_truth (ground truth
    // kept from controllers).
    {4, 48, 56},
    // ABI 5: Calibratable is experiments and a conclusion (experiment_count, run_experiment,
    // conclude) instead of one calibrate(), so that the core can run the experiments at once.
    {5, 48, 56},
    // ABI 6: Optimizer::independent_asks (how many next asks need no tell), so that a study can
    // evaluate an optimiser's space-filling design at once.
    {6, 48, 56},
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

struct TypeLayout {
  const char* name;
  std::size_t size, align;
};

// ABI 6 on x86-64 Linux with libstdc++ (GCC 12 and clang 14 agree); the sizes are ABI 4's.
constexpr unsigned kValueTypesAbi = 6;
constexpr TypeLayout kValueTypes[] = {
    {"ChannelInfo", 88, 8},  {"PlantEvent", 40, 8},  {"PlantInfo", 144, 8},
    {"Observation", 152, 8}, {"StepStatus", 16, 8},  {"Trace", 304, 8},
    {"Score", 56, 8},        {"Calibration", 64, 8}, {"LinearGains", 24, 8},
    {"Dimension", 56, 8},    {"Outcome", 56, 8},     {"ParamSpec", 272, 8},
    {"Diagnostic", 104, 8},  {"SourceMark", 40, 8},  {"MetricOptions", 128, 8},
    {"Parameters", 48, 8},   {"Schema", 24, 8},      {"SearchSpace", 48, 8},
};

#define SIMTUNE_LAYOUT_OF(T) \
  TypeLayout { #T, sizeof(simtune::T), alignof(simtune::T) }
constexpr TypeLayout kActual[] = {
    SIMTUNE_LAYOUT_OF(ChannelInfo),   SIMTUNE_LAYOUT_OF(PlantEvent),
    SIMTUNE_LAYOUT_OF(PlantInfo),     SIMTUNE_LAYOUT_OF(Observation),
    SIMTUNE_LAYOUT_OF(StepStatus),    SIMTUNE_LAYOUT_OF(Trace),
    SIMTUNE_LAYOUT_OF(Score),         SIMTUNE_LAYOUT_OF(Calibration),
    SIMTUNE_LAYOUT_OF(LinearGains),   SIMTUNE_LAYOUT_OF(Dimension),
    SIMTUNE_LAYOUT_OF(Outcome),       SIMTUNE_LAYOUT_OF(ParamSpec),
    SIMTUNE_LAYOUT_OF(Diagnostic),    SIMTUNE_LAYOUT_OF(SourceMark),
    SIMTUNE_LAYOUT_OF(MetricOptions), SIMTUNE_LAYOUT_OF(Parameters),
    SIMTUNE_LAYOUT_OF(Schema),        SIMTUNE_LAYOUT_OF(SearchSpace),
};
#undef SIMTUNE_LAYOUT_OF

TEST(AbiLayout, PublicValueTypesMatchTheAbiVersion) {
  ASSERT_EQ(SIMTUNE_ABI_VERSION, kValueTypesAbi)
      << "the ABI was bumped: record the new sizes in kValueTypes";
  static_assert(std::size(kValueTypes) == std::size(kActual));
  for (std::size_t i = 0; i < std::size(kActual); ++i) {
    ASSERT_STREQ(kActual[i].name, kValueTypes[i].name);
    EXPECT_EQ(kActual[i].size, kValueTypes[i].size)
        << kActual[i].name << " changed size: bump SIMTUNE_ABI_VERSION and record the new layout";
    EXPECT_EQ(kActual[i].align, kValueTypes[i].align) << kActual[i].name;
  }
}

}  // namespace
