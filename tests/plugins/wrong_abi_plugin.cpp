// A library whose manifest claims another ABI version: the loader must refuse it before reading
// anything else.
#include "simtune/plugin.hpp"

extern "C" SIMTUNE_PLUGIN_EXPORT const simtune_manifest_v1* simtune_plugin_manifest() {
  static simtune_manifest_v1 m{};
  m.abi_version = SIMTUNE_ABI_VERSION + 98;
  m.manifest_size = sizeof(simtune_manifest_v1);
  m.manifest_align = alignof(simtune_manifest_v1);
  m.entry_size = sizeof(simtune_entry_v1);
  m.simtune_version = "9.9.9";
  m.library_name = "wrong_abi";
  m.entry_count = 0;
  m.entries = nullptr;
  return &m;
}
