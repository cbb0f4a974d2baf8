// patchlight — surfaces: a PatchSet whose patches know their trims.
//
// Principles:
//  - A TrimmedPatchSet wraps an untrimmed PatchSet and adds, per patch, an optional PatchTrim:
//    the face's shared TrimDomain and the map from the patch's (s,t) to the face's (U,V).
//    Evaluation is forwarded untouched, so geometry and normals are those of the base set and
//    untrimmed models (which are never wrapped) pay nothing.
//  - render/ asks Trim(patch) once per patch (nullptr: untrimmed), then ClassifyBox for the
//    patch and each micropolygon's (s,t) box, and Classify for the samples of MIXED ones.
//  - Immutable after construction; every query is const and thread-safe.
#pragma once

#include "surfaces/surface.h"
#include "surfaces/trim_domain.h"
#include "surfaces/trim_map.h"

#include <memory>
#include <vector>

namespace patchlight {

/// The trim of one patch: where it sits in its face and the face's domain.
struct PatchTrim {
  std::shared_ptr<const TrimDomain> domain;  ///< shared by every patch of the face; not null
  ParamMap faceFromPatch;                    ///< (U,V) = faceFromPatch(s,t)

  /// True if patch point (s,t) belongs to the surface (tolerance in face units, see
  /// TrimDomain::Contains; 0 is exact).
  bool Contains(glm::dvec2 st, double tolerance = 0.0) const {
    return domain->Contains(faceFromPatch.Apply(st), tolerance);
  }
  /// True if patch point (s,t) belongs to the surface grown by `band` face units: inside, or
  /// within band of a trim curve (up to 1.25 × band, TrimDomain::NearCurve). The renderer's
  /// test, so that a trim edge shared with a neighbouring face overlaps that face's diced
  /// outline instead of leaving a sliver between them.
  bool ContainsGrown(glm::dvec2 st, double band) const {
    const glm::dvec2 uv = faceFromPatch.Apply(st);
    // A point the early-stopped bisection misjudges lies within band/4 of a curve, where the
    // grown test keeps it anyway.
    return domain->Contains(uv, 0.25 * band) || domain->NearCurve(uv, band);
  }
  /// Conservative class of an (s,t) box's interior.
  TrimRegion ClassifyBox(const ParamBox& st) const {
    return domain->ClassifyBox(faceFromPatch.Apply(st));
  }
};

/// A PatchSet plus per-patch trims.
class TrimmedPatchSet final : public PatchSet {
 public:
  /// `trims` has one entry per patch of `base` (a null domain: that patch is untrimmed).
  TrimmedPatchSet(std::shared_ptr<const PatchSet> base, std::vector<PatchTrim> trims);

  int NumPatches() const override { return base_->NumPatches(); }
  PatchDomain Domain(int patch) const override { return base_->Domain(patch); }
  void Evaluate(int patch, std::span<const glm::dvec2> uv, std::span<SurfaceSample> out,
                std::span<SecondDerivatives> second = {}) const override {
    base_->Evaluate(patch, uv, out, second);
  }
  void EvaluateRows(int patch, std::span<const glm::dvec2> uv, float* rows,
                    std::size_t stride) const override {
    base_->EvaluateRows(patch, uv, rows, stride);
  }
  void EvaluatePositions(int patch, std::span<const glm::dvec2> uv,
                         std::span<glm::dvec3> out) const override {
    base_->EvaluatePositions(patch, uv, out);
  }
  Bounds3 PatchBounds(int patch) const override { return base_->PatchBounds(patch); }

  /// The patch's trim, or nullptr when the patch is untrimmed.
  const PatchTrim* Trim(int patch) const override {
    return trims_[patch].domain ? &trims_[patch] : nullptr;
  }
  /// In or Out for one (s,t) of a patch; untrimmed patches are In everywhere.
  TrimRegion Classify(int patch, glm::dvec2 st, double tolerance = 0.0) const;
  /// Conservative class of an (s,t) box's interior; untrimmed patches are In.
  TrimRegion ClassifyBox(int patch, const ParamBox& st) const;

  const std::shared_ptr<const PatchSet>& Base() const { return base_; }
  /// Patches whose whole (s,t) square maps to an Out box: the dicer can drop them.
  int NumCulledPatches() const;

 private:
  std::shared_ptr<const PatchSet> base_;
  std::vector<PatchTrim> trims_;
};

}  // namespace patchlight
