// patchlight — surfaces: several PatchSets seen as one (an OBJ file with both polygon faces,
// as a subdivision surface, and free-form surfaces, as Bézier patches).
//
// Patches are numbered part after part: part 0's patches first, then part 1's, and so on.
// Domains, bounds, trims and evaluation are the parts' own. Immutable after construction; Evaluate
// is as thread-safe as the parts' (every PatchSet's is).
#pragma once

#include "surfaces/surface.h"

#include <memory>
#include <utility>
#include <vector>

namespace patchlight {

/// The concatenation of several patch sets.
class CompositePatchSet final : public PatchSet {
 public:
  /// `parts` must not be null; empty parts are allowed and contribute no patches.
  explicit CompositePatchSet(std::vector<std::shared_ptr<const PatchSet>> parts);

  int NumPatches() const override { return total_; }
  PatchDomain Domain(int patch) const override;
  void Evaluate(int patch, std::span<const glm::dvec2> uv, std::span<SurfaceSample> out,
                std::span<SecondDerivatives> second = {}) const override;
  void EvaluateRows(int patch, std::span<const glm::dvec2> uv, float* rows,
                    std::size_t stride) const override;
  void EvaluatePositions(int patch, std::span<const glm::dvec2> uv,
                         std::span<glm::dvec3> out) const override;
  Bounds3 PatchBounds(int patch) const override;
  /// The part's trim of the patch (a trimmed free-form surface next to untrimmed cage faces).
  const PatchTrim* Trim(int patch) const override;

  /// Number of parts, empty ones included.
  int NumParts() const { return static_cast<int>(parts_.size()); }
  /// Part `part`, as given to the constructor.
  const std::shared_ptr<const PatchSet>& Part(int part) const { return parts_[part]; }
  /// The part a patch belongs to and its index within that part.
  std::pair<int, int> Locate(int patch) const;

 private:
  std::vector<std::shared_ptr<const PatchSet>> parts_;
  std::vector<int> first_;  // first global patch index of each part
  int total_ = 0;
};

}  // namespace patchlight
