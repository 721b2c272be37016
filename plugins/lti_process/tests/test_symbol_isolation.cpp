// docs/architecture.md, "SUNDIALS next to Simbody": libSimTKmath exports an old copy of SUNDIALS'
// N_Vector functions. This executable links libSimTKmath (so those symbols are in the global scope,
// as when the Simbody plugin is loaded), then loads the lti_process plugin and integrates with
// CVODE. If the plugin bound to SimTKmath's N_Vector functions, CVODE would crash or give wrong
// numbers.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "simtune/parameters.hpp"
#include "simtune/plugin.hpp"

namespace {

TEST(SymbolIsolation, CvodeInThePluginIgnoresSimTKmathsNVector) {
  // libSimTKmath is linked with --no-as-needed, so it is loaded and its exports are global.
  ASSERT_NE(dlsym(RTLD_DEFAULT, "N_VNew_Serial"), nullptr)
      << "libSimTKmath no longer exports N_VNew_Serial; the hazard this test guards is gone";

  const std::string path = std::string(SIMTUNE_PLUGIN_DIR) + "/simtune_lti_process.so";
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
  ASSERT_NE(handle, nullptr) << dlerror();
  // dlsym on the handle searches the plugin and its own dependencies, not libSimTKmath.
  EXPECT_EQ(dlsym(handle, "N_VNew_Serial"), nullptr) << "the plugin exports SUNDIALS symbols";
  EXPECT_EQ(dlsym(handle, "CVodeCreate"), nullptr) << "the plugin exports CVODE symbols";

  auto manifest_fn = reinterpret_cast<simtune_manifest_fn>(dlsym(handle, SIMTUNE_MANIFEST_SYMBOL));
  ASSERT_NE(manifest_fn, nullptr);
  const simtune_manifest_v1* manifest = manifest_fn();
  ASSERT_EQ(manifest->abi_version, SIMTUNE_ABI_VERSION);
  const simtune_entry_v1* entry = nullptr;
  for (std::uint32_t i = 0; i < manifest->entry_count; ++i)
    if (std::string(manifest->entries[i].name) == "lti.process") entry = &manifest->entries[i];
  ASSERT_NE(entry, nullptr);

  simtune::Schema schema;
  entry->schema(&schema);
  simtune::Parameters given;
  given.set("integrator.method", std::string("bdf"));
  given.set("integrator.rtol", 1e-11);
  given.set("integrator.atol", 1e-13);
  const simtune::Parameters params = simtune::complete(schema, given);
  auto* plant = static_cast<simtune::Plant*>(entry->create(&params));
  ASSERT_NE(plant, nullptr);
  plant->reset(0);
  std::vector<double> effort{1.0};
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(plant->step(effort).ok());
  simtune::Observation obs;
  plant->observe(obs);
  const double t = 2.0;
  EXPECT_NEAR(obs.q[0], 1.0 - std::exp(-t) * (1.0 + t + 0.5 * t * t), 1e-8);
  entry->destroy(plant);
  // Never unload a plugin library while objects from it may live (docs/architecture.md, the plugin
  // ABI); the process ends here anyway.
}

}  // namespace
