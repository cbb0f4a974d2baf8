// patchlight tests: the CAD tests' module and data. unit_tests is not next to the OpenCASCADE
// module (patchlight_cad.so), so it is named through its environment variable before the first
// load: the loader keeps its first answer, and this initializer runs at start-up, before any
// test. An inline variable, so every test file that includes this header shares the one
// initializer.
#pragma once

#include "surfaces/cad_module.h"

#include <cstdlib>
#include <string>

namespace patchlight {

inline const bool kCadTestModuleNamed = [] {
  setenv(kCadModuleEnv, PATCHLIGHT_TEST_CAD_MODULE, 0);
  return true;
}();

/// tests/data/cad/<name>.
inline std::string CadTestPart(const char* name) {
  return std::string(PATCHLIGHT_TEST_DATA_DIR) + "/cad/" + name;
}

}  // namespace patchlight
