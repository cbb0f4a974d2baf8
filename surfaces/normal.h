// patchlight — surfaces: the normal rule of surface.h, written once for every PatchSet kind.
//
// Principles:
//  - Regular point: N = normalize(dPdu × dPdv), in the patch's own orientation.
//  - Degenerate point (a derivative tiny relative to the patch size, or dPdu ∥ dPdv): the limit
//    normal from second derivatives, a first-order Taylor step of n(u,v) = dPdu × dPdv into the
//    domain:  dn/du = Suu×Sv + Su×Suv,  dn/dv = Suv×Sv + Su×Svv,  N ≈ normalize(du·dn/du +
//    dv·dn/dv) with (du,dv) pointing from (u,v) toward the domain's centroid. At a collapsed
//    v = 0 edge (Su ≡ 0) this is Suv × Sv. Because the step goes into the domain, the result has
//    the orientation of dPdu × dPdv at the nearby regular points.
//  - Where even the Taylor step vanishes there is no normal: normalDefined = false, N = (0,0,0).
//    Cone apexes (the limit depends on the direction of approach) are not visible from one point;
//    a PatchSet finds them by comparing limit normals along a collapsed edge
//    (LimitNormalsAgree) and clears normalDefined there itself.
//  - Pure functions of their arguments, thread-safe. Never NaN: non-finite input gives
//    normalDefined = false.
#pragma once

#include "surfaces/surface.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <limits>
#include <span>

namespace patchlight {

/// Relative tolerance below which a first derivative, or the sine of the angle between dPdu and
/// dPdv, counts as vanishing. sqrt(double epsilon) ≈ 1.5e-8 balances the two errors near a pole
/// at parameter distance t: rounding in dPdu (≈ 1e-16 absolute, so ≈ 1e-16/t in direction) and
/// the Taylor step's truncation (≈ t); both are ≈ 1e-8 at the switch.
inline constexpr double kDegenerateTolerance = 1.5e-8;

/// Angle (radians) within which limit normals sampled along a collapsed edge count as one normal
/// (a pole) rather than a fan (a cone apex). Exact data agrees to ≈ 1e-14; files rounded to 6
/// digits perturb limit directions by ≈ 1e-6; a cone that is visible as one spreads by ≫ 1e-2.
inline constexpr double kLimitAgreementAngle = 1e-4;

/// The smallest length scale a patch whose coordinates reach `largestCoordinate` in absolute
/// value can be told from zero at: 64 ulps of that coordinate (a derivative is the degree times
/// differences of rounded points, which splits have rounded again) over kDegenerateTolerance,
/// so that a derivative within that rounding of zero counts as vanishing (≈ 1e-6 of the
/// coordinate). Length scales are clamped to at least this: a pole on a sliver stays a pole.
inline double RoundingLengthScale(double largestCoordinate) {
  return 64.0 * std::numeric_limits<double>::epsilon() * largestCoordinate / kDegenerateTolerance;
}

/// True where the first derivatives cannot give a reliable normal: |dPdu| below
/// kDegenerateTolerance·lengthScales.x, |dPdv| below kDegenerateTolerance·lengthScales.y, or
/// |dPdu × dPdv| below kDegenerateTolerance·|dPdu|·|dPdv|. lengthScales are the patch's
/// geometric extents along u and along v (both > 0): what dPdu and dPdv are commensurate with
/// whatever the parametric width, so a patch cut to a sliver of its parent's u range, whose
/// dPdu shrinks with its u extent, is judged like its parent.
bool IsDegenerate(const glm::dvec3& dPdu, const glm::dvec3& dPdv, glm::dvec2 lengthScales);
/// The same with one length scale for both directions (e.g. the patch's bounding-box diagonal).
inline bool IsDegenerate(const glm::dvec3& dPdu, const glm::dvec3& dPdv, double lengthScale) {
  return IsDegenerate(dPdu, dPdv, glm::dvec2(lengthScale));
}

/// The (unnormalized) first-order Taylor step of dPdu × dPdv from (u,v) toward the interior of
/// `domain`: du·(Suu×Sv + Su×Suv) + dv·(Suv×Sv + Su×Svv), with (du,dv) = centroid − (u,v)
/// scaled to unit max-norm ((1,1) at the centroid itself).
glm::dvec3 TaylorNormalStep(glm::dvec2 uv, PatchDomain domain, const glm::dvec3& dPdu,
                            const glm::dvec3& dPdv, const SecondDerivatives& second);

/// The normal rule: fills sample.N and sample.normalDefined from sample.dPdu, sample.dPdv and,
/// at degenerate points only, `second`. `uv` must already be inside the domain. Callers that
/// compute second derivatives on demand may call IsDegenerate first and pass zeros otherwise.
void ComputeNormal(glm::dvec2 uv, PatchDomain domain, SurfaceSample& sample,
                   const SecondDerivatives& second, glm::dvec2 lengthScales);
/// The same with one length scale for both directions.
inline void ComputeNormal(glm::dvec2 uv, PatchDomain domain, SurfaceSample& sample,
                          const SecondDerivatives& second, double lengthScale) {
  ComputeNormal(uv, domain, sample, second, glm::dvec2(lengthScale));
}

/// True when every unit normal in `normals` is within `maxAngle` radians of the first one
/// (an empty or one-element span agrees). A zero vector never agrees.
bool LimitNormalsAgree(std::span<const glm::dvec3> normals, double maxAngle = kLimitAgreementAngle);

}  // namespace patchlight
