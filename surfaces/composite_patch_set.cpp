#include "surfaces/composite_patch_set.h"

#include <algorithm>
#include <cassert>

namespace patchlight {

CompositePatchSet::CompositePatchSet(std::vector<std::shared_ptr<const PatchSet>> parts)
    : parts_(std::move(parts)) {
  for (const auto& part : parts_) {
    assert(part);
    first_.push_back(total_);
    total_ += part->NumPatches();
  }
}

std::pair<int, int> CompositePatchSet::Locate(int patch) const {
  assert(patch >= 0 && patch < total_);
  // The last part whose first index is ≤ patch (empty parts share their successor's first
  // index, and upper_bound skips past them).
  const int part =
      static_cast<int>(std::upper_bound(first_.begin(), first_.end(), patch) - first_.begin()) - 1;
  return {part, patch - first_[part]};
}

PatchDomain CompositePatchSet::Domain(int patch) const {
  const auto [part, local] = Locate(patch);
  return parts_[part]->Domain(local);
}

void CompositePatchSet::Evaluate(int patch, std::span<const glm::dvec2> uv,
                                 std::span<SurfaceSample> out,
                                 std::span<SecondDerivatives> second) const {
  const auto [part, local] = Locate(patch);
  parts_[part]->Evaluate(local, uv, out, second);
}

void CompositePatchSet::EvaluateRows(int patch, std::span<const glm::dvec2> uv, float* rows,
                                     std::size_t stride) const {
  const auto [part, local] = Locate(patch);
  parts_[part]->EvaluateRows(local, uv, rows, stride);
}

void CompositePatchSet::EvaluatePositions(int patch, std::span<const glm::dvec2> uv,
                                          std::span<glm::dvec3> out) const {
  const auto [part, local] = Locate(patch);
  parts_[part]->EvaluatePositions(local, uv, out);
}

Bounds3 CompositePatchSet::PatchBounds(int patch) const {
  const auto [part, local] = Locate(patch);
  return parts_[part]->PatchBounds(local);
}

const PatchTrim* CompositePatchSet::Trim(int patch) const {
  const auto [part, local] = Locate(patch);
  return parts_[part]->Trim(local);
}

}  // namespace patchlight
