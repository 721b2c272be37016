#pragma once
// Symbol visibility: libsimtune exports its public API; plugins are built with hidden visibility
// and export only their manifest function.
#if defined(_WIN32)
#define SIMTUNE_API
#define SIMTUNE_PLUGIN_EXPORT __declspec(dllexport)
#else
#define SIMTUNE_API __attribute__((visibility("default")))
#define SIMTUNE_PLUGIN_EXPORT __attribute__((visibility("default")))
#define SIMTUNE_HIDDEN __attribute__((visibility("hidden")))
#endif
