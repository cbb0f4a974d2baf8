// The two functions of Highway's runtime that HWY_DYNAMIC_DISPATCH calls, defined here over
// patchlight's own detection (surfaces/vector_targets.h says why), so that no patchlight program
// links Debian's libhwy.so. ChosenTarget itself, and the dispatch tables, are Highway's
// header code; this is the state behind them.
#include "surfaces/vector_targets.h"

#include <hwy/targets.h>

#include <atomic>

namespace patchlight {
namespace {
std::atomic<std::int64_t> forcedTargets{0};
}  // namespace

void ForceVectorTargetsForTest(std::int64_t targets) {
  forcedTargets.store(targets);
  hwy::GetChosenTarget().DeInit();  // the next dispatch asks SupportedTargets again
}

}  // namespace patchlight

namespace hwy {

int64_t SupportedTargets() {
  const int64_t forced = patchlight::forcedTargets.load();
  return forced != 0 ? forced : patchlight::DetectVectorTargets();
}

ChosenTarget& GetChosenTarget() {
  static ChosenTarget chosen;
  return chosen;
}

}  // namespace hwy
