// Forces one Highway target for the vector kernels while it lives, and restores the detected
// choice when it goes, however the test ends: the kernel tests run every target this build has
// a kernel for and this CPU runs (hwy::SupportedAndGeneratedTargets), one after the other.
#pragma once

#include "surfaces/vector_targets.h"

#include <cstdint>

namespace patchlight {

struct ForcedTarget {
  explicit ForcedTarget(std::int64_t target) { ForceVectorTargetsForTest(target); }
  ~ForcedTarget() { ForceVectorTargetsForTest(0); }
  ForcedTarget(const ForcedTarget&) = delete;
  ForcedTarget& operator=(const ForcedTarget&) = delete;
};

}  // namespace patchlight
