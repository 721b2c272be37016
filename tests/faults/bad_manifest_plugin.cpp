// Libraries whose manifest returns garbage, one fault per build (BAD_MANIFEST, set by
// tests/faults/CMakeLists.txt): the loader must refuse each with a reason naming the file, and a
// manifest function that crashes must cost only the child process under `run --isolate`, and a
// create() returning a bad pointer (10) only the child of a command run with --isolate.
#include <csignal>

#include "simtune/plugin.hpp"

namespace {

void schema_ok(void* out) {
  auto& s = *static_cast<simtune::Schema*>(out);
  s.real("gain", 1.0, "a gain");
}
[[maybe_unused]] void schema_bad_parameter_name(void* out) {
  auto& s = *static_cast<simtune::Schema*>(out);
  s.real("gain", 1.0, "a gain");
  s.real("bad name", 2.0, "a name with a space");
}
[[maybe_unused]] void schema_empty_bounds(void* out) {
  auto& s = *static_cast<simtune::Schema*>(out);
  s.real("gain", 1.0, "a gain").with_bounds(2.0, 1.0);
}
[[maybe_unused]] void schema_unknown_seed_gain(void* out) {
  auto& s = *static_cast<simtune::Schema*>(out);
  s.real("init.kx", 0.0, "seeded from a gain no controller has").with_seeded_by("kx");
}
void* create_nothing(const void*) { return nullptr; }
// A create() that returns a pointer to no object: the first call through it crashes.
[[maybe_unused]] void* create_bad_pointer(const void*) { return reinterpret_cast<void*>(0x10); }
void destroy_nothing(void*) {}

simtune_entry_v1 entry() {
  simtune_entry_v1 e{};
  e.kind = SIMTUNE_KIND_CONTROLLER;
  e.name = "bad_manifest.controller";
  e.version = "1.0.0";
  e.summary = "a controller of a library with a faulty manifest";
  e.schema = schema_ok;
  e.create = create_nothing;
  e.destroy = destroy_nothing;
#if BAD_MANIFEST == 1
  e.kind = 99;
#elif BAD_MANIFEST == 2
  e.name = "";
#elif BAD_MANIFEST == 3
  e.name = "evil\x1b[31m\nname";
#elif BAD_MANIFEST == 4
  e.schema = schema_bad_parameter_name;
#elif BAD_MANIFEST == 5
  e.schema = schema_empty_bounds;
#elif BAD_MANIFEST == 9
  e.schema = schema_unknown_seed_gain;
#elif BAD_MANIFEST == 6
  e.create = nullptr;
#elif BAD_MANIFEST == 10
  e.create = create_bad_pointer;
#endif
  return e;
}

}  // namespace

extern "C" SIMTUNE_PLUGIN_EXPORT const simtune_manifest_v1* simtune_plugin_manifest() {
#if BAD_MANIFEST == 8
  std::raise(SIGSEGV);  // a manifest function that crashes
#endif
  static simtune_entry_v1 entries[] = {entry()};
  static simtune_manifest_v1 m{};
  m.abi_version = SIMTUNE_ABI_VERSION;
  m.manifest_size = sizeof(simtune_manifest_v1);
  m.manifest_align = alignof(simtune_manifest_v1);
  m.entry_size = sizeof(simtune_entry_v1);
  m.simtune_version = SIMTUNE_VERSION_STRING;
  m.library_name = "bad_manifest";
  m.entry_count = 1;
  m.entries = entries;
#if BAD_MANIFEST == 7
  m.entry_count = 0xdeadbeef;  // a count no table has
#endif
  return &m;
}
