// Forces one Highway target for the vector kernels while it lives, and restores Highway's own
// choice when it goes, however the test ends: the kernel tests run every target this build has
// a kernel for and this CPU runs (hwy::SupportedAndGeneratedTargets), one after the other.
#pragma once

#include <hwy/targets.h>

#include <cstdint>

namespace patchlight {

struct ForcedTarget {
  explicit ForcedTarget(std::int64_t target) { hwy::SetSupportedTargetsForTest(target); }
  ~ForcedTarget() { hwy::SetSupportedTargetsForTest(0); }
  ForcedTarget(const ForcedTarget&) = delete;
  ForcedTarget& operator=(const ForcedTarget&) = delete;
};

}  // namespace patchlight
