#include "surfaces/normal.h"

#include <glm/geometric.hpp>

#include <cmath>

namespace patchlight {
namespace {

bool Finite(const glm::dvec3& a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}

// Direction (du,dv) from uv toward the domain's centroid, scaled so its larger component is 1.
// Toward the centroid is into the domain from every boundary point, for the square and for the
// triangle (including its diagonal edge u + v = 1), and it is (±1,±1) at the square's corners,
// the signs of OpenSubdiv's shader recipe.
glm::dvec2 IntoDomain(glm::dvec2 uv, PatchDomain domain) {
  const glm::dvec2 centroid = domain == PatchDomain::Quad ? glm::dvec2(0.5) : glm::dvec2(1.0 / 3.0);
  glm::dvec2 d = centroid - uv;
  const double m = std::max(std::abs(d.x), std::abs(d.y));
  if (!(m > 0.0)) return glm::dvec2(1.0);  // at the centroid every direction is interior
  return d / m;
}

}  // namespace

bool IsDegenerate(const glm::dvec3& dPdu, const glm::dvec3& dPdv, glm::dvec2 lengthScales) {
  // Squared comparisons (no square roots on the hot path): |Su| against tol·Lu, |Sv| against
  // tol·Lv, and |Su × Sv| = |Su|·|Sv|·sin(angle) against tol·|Su|·|Sv| (parallel derivatives
  // give a noise-only direction).
  constexpr double kTol2 = kDegenerateTolerance * kDegenerateTolerance;
  const double lu2 = glm::dot(dPdu, dPdu);
  const double lv2 = glm::dot(dPdv, dPdv);
  const double scaleU2 = kTol2 * lengthScales.x * lengthScales.x;
  const double scaleV2 = kTol2 * lengthScales.y * lengthScales.y;
  if (!(lu2 > scaleU2) || !(lv2 > scaleV2)) return true;
  const glm::dvec3 c = glm::cross(dPdu, dPdv);
  return !(glm::dot(c, c) > kTol2 * lu2 * lv2);
}

glm::dvec3 TaylorNormalStep(glm::dvec2 uv, PatchDomain domain, const glm::dvec3& dPdu,
                            const glm::dvec3& dPdv, const SecondDerivatives& second) {
  const glm::dvec2 d = IntoDomain(uv, domain);
  // Product rule on n = Su × Sv: dn/du = Suu×Sv + Su×Suv, dn/dv = Suv×Sv + Su×Svv.
  const glm::dvec3 dNdu = glm::cross(second.d2Pduu, dPdv) + glm::cross(dPdu, second.d2Pduv);
  const glm::dvec3 dNdv = glm::cross(second.d2Pduv, dPdv) + glm::cross(dPdu, second.d2Pdvv);
  return d.x * dNdu + d.y * dNdv;
}

void ComputeNormal(glm::dvec2 uv, PatchDomain domain, SurfaceSample& sample,
                   const SecondDerivatives& second, glm::dvec2 lengthScales) {
  sample.N = glm::dvec3(0.0);
  sample.normalDefined = false;
  const glm::dvec3& su = sample.dPdu;
  const glm::dvec3& sv = sample.dPdv;
  if (!Finite(su) || !Finite(sv)) return;

  // Regular point: N = normalize(Su × Sv).
  if (!IsDegenerate(su, sv, lengthScales)) {
    sample.N = glm::normalize(glm::cross(su, sv));
    sample.normalDefined = true;
    return;
  }

  // Degenerate point: first-order Taylor step of Su × Sv into the domain.
  if (!Finite(second.d2Pduu) || !Finite(second.d2Pduv) || !Finite(second.d2Pdvv)) return;
  const glm::dvec3 step = TaylorNormalStep(uv, domain, su, sv, second);
  const double len = glm::length(step);
  // The step must stand out of the rounding of its own terms (cancellation means a higher-order
  // singularity, whose limit we do not chase), and out of the noise floor of a patch whose
  // derivatives are all rounding (≈ 1e-16·Lu and 1e-16·Lv, so products ≈ 1e-32·Lu·Lv).
  const double terms =
      glm::length(second.d2Pduu) * glm::length(sv) + glm::length(su) * glm::length(second.d2Pduv) +
      glm::length(second.d2Pduv) * glm::length(sv) + glm::length(su) * glm::length(second.d2Pdvv);
  const double floor =
      kDegenerateTolerance * kDegenerateTolerance * lengthScales.x * lengthScales.y;
  if (!(len > kDegenerateTolerance * terms) || !(len > floor) || !std::isfinite(len)) return;
  sample.N = step / len;
  sample.normalDefined = true;
}

bool LimitNormalsAgree(std::span<const glm::dvec3> normals, double maxAngle) {
  if (normals.empty()) return true;
  const glm::dvec3 first = normals.front();
  if (!(glm::length(first) > 0.0)) return false;
  for (const glm::dvec3& n : normals) {
    if (!(glm::length(n) > 0.0)) return false;
    // angle = atan2(|a×b|, a·b): accurate for tiny angles, where acos(a·b) is not.
    const double angle = std::atan2(glm::length(glm::cross(first, n)), glm::dot(first, n));
    if (!(angle <= maxAngle)) return false;
  }
  return true;
}

}  // namespace patchlight
