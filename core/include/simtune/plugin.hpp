#pragma once
// The plugin ABI.
//
// A plugin library exports exactly one extern "C" function, simtune_plugin_manifest(), returning
// a plain C struct. The loader reads the struct's ABI version, size and alignment before it
// touches any C++ object, so a plugin built against another ABI is refused with a clear message.
//
// In a plugin:
//   class MyPid : public simtune::Controller {
//    public:
//     static simtune::Schema schema();                     // parameters
//     explicit MyPid(const simtune::Parameters& params);   // throws ParameterError on bad combos
//     ...
//   };
//   SIMTUNE_REGISTER_CONTROLLER(MyPid, "my_pid", "1.0.0", "A PD with gravity compensation");
//   SIMTUNE_PLUGIN_LIBRARY("my_plugins");   // exactly once per library, in one .cpp
#include <cstddef>
#include <cstdint>
#include <vector>

#include "simtune/controller.hpp"
#include "simtune/export.hpp"
#include "simtune/objective.hpp"
#include "simtune/optimizer.hpp"
#include "simtune/parameters.hpp"
#include "simtune/plant.hpp"
#include "simtune/version.hpp"

extern "C" {

enum simtune_kind : std::uint32_t {
  SIMTUNE_KIND_PLANT = 1,
  SIMTUNE_KIND_CONTROLLER = 2,
  SIMTUNE_KIND_OBJECTIVE = 3,
  SIMTUNE_KIND_OPTIMIZER = 4,
  SIMTUNE_KIND_PROBLEM = 5,
};

// One class exported by a library. `create` receives a `const simtune::Parameters*` (validated
// against the schema) and returns a pointer to the kind's base class (Plant*, Controller*, ...);
// `destroy` deletes such a pointer inside the plugin.
struct simtune_entry_v1 {
  std::uint32_t kind;
  const char* name;
  const char* version;
  const char* summary;
  void (*schema)(void* schema_out);  // fills a simtune::Schema*
  void* (*create)(const void* params);
  void (*destroy)(void* object);
};

struct simtune_manifest_v1 {
  std::uint32_t abi_version;     // SIMTUNE_ABI_VERSION the library was built against
  std::uint32_t manifest_size;   // sizeof(simtune_manifest_v1)
  std::uint32_t manifest_align;  // alignof(simtune_manifest_v1)
  std::uint32_t entry_size;      // sizeof(simtune_entry_v1)
  const char* simtune_version;   // SIMTUNE_VERSION_STRING the library was built against
  const char* library_name;
  std::uint32_t entry_count;
  const simtune_entry_v1* entries;
};

typedef const simtune_manifest_v1* (*simtune_manifest_fn)();
}

#define SIMTUNE_MANIFEST_SYMBOL "simtune_plugin_manifest"

namespace simtune::plugin_detail {

// Per-library list of entries. Hidden visibility keeps one list per shared library even though the
// function is defined in a header that every plugin includes.
SIMTUNE_HIDDEN inline std::vector<simtune_entry_v1>& entries() {
  static std::vector<simtune_entry_v1> list;  // filled during static initialisation only
  return list;
}

template <class Base>
constexpr std::uint32_t kind_of();
template <>
constexpr std::uint32_t kind_of<Plant>() {
  return SIMTUNE_KIND_PLANT;
}
template <>
constexpr std::uint32_t kind_of<Controller>() {
  return SIMTUNE_KIND_CONTROLLER;
}
template <>
constexpr std::uint32_t kind_of<Objective>() {
  return SIMTUNE_KIND_OBJECTIVE;
}
template <>
constexpr std::uint32_t kind_of<Optimizer>() {
  return SIMTUNE_KIND_OPTIMIZER;
}
template <>
constexpr std::uint32_t kind_of<Problem>() {
  return SIMTUNE_KIND_PROBLEM;
}

template <class Base, class Impl>
struct Registrar {
  Registrar(const char* name, const char* version, const char* summary) {
    simtune_entry_v1 e{};
    e.kind = kind_of<Base>();
    e.name = name;
    e.version = version;
    e.summary = summary;
    e.schema = [](void* out) { *static_cast<Schema*>(out) = Impl::schema(); };
    e.create = [](const void* params) -> void* {
      Base* obj = new Impl(*static_cast<const Parameters*>(params));
      return obj;
    };
    e.destroy = [](void* obj) { delete static_cast<Base*>(obj); };
    entries().push_back(e);
  }
};

}  // namespace simtune::plugin_detail

#define SIMTUNE_DETAIL_CAT2(a, b) a##b
#define SIMTUNE_DETAIL_CAT(a, b) SIMTUNE_DETAIL_CAT2(a, b)
#define SIMTUNE_DETAIL_REGISTER(Base, Impl, name, version, summary)                    \
  namespace {                                                                          \
  const ::simtune::plugin_detail::Registrar<::simtune::Base, Impl> SIMTUNE_DETAIL_CAT( \
      simtune_registrar_, __COUNTER__){name, version, summary};                        \
  }

#define SIMTUNE_REGISTER_PLANT(Impl, name, version, summary) \
  SIMTUNE_DETAIL_REGISTER(Plant, Impl, name, version, summary)
#define SIMTUNE_REGISTER_CONTROLLER(Impl, name, version, summary) \
  SIMTUNE_DETAIL_REGISTER(Controller, Impl, name, version, summary)
#define SIMTUNE_REGISTER_OBJECTIVE(Impl, name, version, summary) \
  SIMTUNE_DETAIL_REGISTER(Objective, Impl, name, version, summary)
#define SIMTUNE_REGISTER_OPTIMIZER(Impl, name, version, summary) \
  SIMTUNE_DETAIL_REGISTER(Optimizer, Impl, name, version, summary)
#define SIMTUNE_REGISTER_PROBLEM(Impl, name, version, summary) \
  SIMTUNE_DETAIL_REGISTER(Problem, Impl, name, version, summary)

// Defines the library's manifest function. Use exactly once per plugin library.
#define SIMTUNE_PLUGIN_LIBRARY(library_name_literal)                                      \
  extern "C" SIMTUNE_PLUGIN_EXPORT const simtune_manifest_v1* simtune_plugin_manifest() { \
    static simtune_manifest_v1 manifest{};                                                \
    auto& list = ::simtune::plugin_detail::entries();                                     \
    manifest.abi_version = SIMTUNE_ABI_VERSION;                                           \
    manifest.manifest_size = sizeof(simtune_manifest_v1);                                 \
    manifest.manifest_align = alignof(simtune_manifest_v1);                               \
    manifest.entry_size = sizeof(simtune_entry_v1);                                       \
    manifest.simtune_version = SIMTUNE_VERSION_STRING;                                    \
    manifest.library_name = library_name_literal;                                         \
    manifest.entry_count = static_cast<std::uint32_t>(list.size());                       \
    manifest.entries = list.data();                                                       \
    return &manifest;                                                                     \
  }
