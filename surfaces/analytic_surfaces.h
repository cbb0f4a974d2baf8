// patchlight — closed-form PatchSets used as ground truth in tests: a planar parallelogram, a
// parametric sphere and a torus, each split into a grid of patches so that shared edges, poles
// (collapsed edges) and seams get exercised like a real model's.
//
// Orientation: dPdu × dPdv points out of the sphere and the torus, and along
// cross(edgeU, edgeV) for the plane. Patches of one set meet along shared edges with matching
// parameterizations (patch (i,j)'s u=1 edge is patch (i+1,j)'s u=0 edge).
#pragma once

#include "surfaces/surface.h"

#include <memory>

namespace patchlight {

/// A planar parallelogram origin + s·edgeU + t·edgeV, s,t ∈ [0,1], cut into patchesU × patchesV
/// patches. Patch index = j·patchesU + i; patch (i,j) covers s ∈ [i,i+1]/patchesU and
/// t ∈ [j,j+1]/patchesV with u along s and v along t.
std::shared_ptr<const PatchSet> MakePlane(glm::dvec3 origin, glm::dvec3 edgeU, glm::dvec3 edgeV,
                                          int patchesU = 1, int patchesV = 1);

/// The sphere center + radius·(cosθ cosφ, cosθ sinφ, sinθ), φ ∈ [0,2π) over patchesU patches
/// (u along φ), θ ∈ [−π/2, π/2] over patchesV patches (v along θ). The bottom row's v=0 edge
/// and the top row's v=1 edge collapse to the poles; the normal there is the radial limit.
std::shared_ptr<const PatchSet> MakeSphere(glm::dvec3 center, double radius, int patchesU = 8,
                                           int patchesV = 4);

/// The torus ((R + r cosψ) cosφ, (R + r cosψ) sinφ, r sinψ) around the z axis through
/// `center`, u along φ (patchesU patches), v along ψ (patchesV patches).
std::shared_ptr<const PatchSet> MakeTorus(glm::dvec3 center, double majorRadius, double minorRadius,
                                          int patchesU = 8, int patchesV = 4);

}  // namespace patchlight
