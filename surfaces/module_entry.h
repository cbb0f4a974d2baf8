// patchlight — the one exported function of a module (surfaces/dynamic_module.h): included by
// each module's implementation file only.
#pragma once

#include <string_view>

/// Defines `extern "C" Interface* entry(int* version)`: stores `version` (the module's version
/// constant) and returns the module's one `Impl` object, a function-local static alive until
/// the process ends. `entryName` is the header's constant for the symbol's name; a mismatch
/// with `entry` does not compile.
#define PATCHLIGHT_MODULE_ENTRY(entry, entryName, Interface, Impl, versionNumber)    \
  static_assert(std::string_view(#entry) == std::string_view(entryName),             \
                "the entry's symbol must be the one the loader looks up");           \
  extern "C" __attribute__((visibility("default"))) Interface* entry(int* version) { \
    static Impl module;                                                              \
    if (version) *version = versionNumber;                                           \
    return &module;                                                                  \
  }
