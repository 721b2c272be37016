#pragma once
// Ownership of plugin objects.
#include <memory>

namespace simtune {

// Deletes a plugin object inside the library that created it.
struct PluginDeleter {
  void (*destroy)(void*) = nullptr;
  template <class T>
  void operator()(T* p) const {
    if (destroy)
      destroy(static_cast<void*>(p));
    else
      delete p;
  }
};
template <class T>
using Instance = std::unique_ptr<T, PluginDeleter>;

}  // namespace simtune
