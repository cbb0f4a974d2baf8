// Exact hits: Newton's method on raster(P(u,v)) = target (exact_hits.h).
#include "render/exact_hits.h"

#include <glm/mat3x3.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace patchlight {
namespace {

// Keeps (u,v) in the patch's domain: the unit square, or the unit triangle u, v ≥ 0,
// u + v ≤ 1 (a point past the hypotenuse moves back along the diagonal direction).
glm::dvec2 ClampToDomain(glm::dvec2 uv, PatchDomain domain) {
  uv = glm::clamp(uv, glm::dvec2(0.0), glm::dvec2(1.0));
  if (domain == PatchDomain::Triangle && uv.x + uv.y > 1.0) {
    const double excess = 0.5 * (uv.x + uv.y - 1.0);
    uv = glm::clamp(uv - glm::dvec2(excess), glm::dvec2(0.0), glm::dvec2(1.0));
    if (uv.x + uv.y > 1.0) uv /= uv.x + uv.y;
  }
  return uv;
}

}  // namespace

void RefineToRaster(const PatchSet& surface, int patch, const glm::dmat4& worldFromObject,
                    const Camera& camera, std::span<const glm::dvec3> targets,
                    std::span<glm::dvec2> uv, std::span<SurfaceSample> eval, int steps) {
  const PatchDomain domain = surface.Domain(patch);
  const glm::dmat4 cameraFromObject = camera.cameraFromWorld() * worldFromObject;
  const glm::dmat3 linear(cameraFromObject);
  const double scale = camera.PixelsPerUnit();
  const glm::dvec2 centre(0.5 * camera.Width(), 0.5 * camera.Height());
  // (raster x, raster y, depth) of an object-space point.
  auto raster = [&](const glm::dvec3& p, glm::dvec3* pc) {
    *pc = glm::dvec3(cameraFromObject * glm::dvec4(p, 1.0));
    const double depth = -pc->z;
    const double k = camera.Orthographic() ? scale : scale / depth;
    return glm::dvec3(centre + glm::dvec2(k * pc->x, -k * pc->y), depth);
  };
  const std::vector<glm::dvec2> start(uv.begin(), uv.end());
  for (int step = 0; step < steps; ++step) {
    surface.Evaluate(patch, uv, eval);
    for (size_t i = 0; i < uv.size(); ++i) {
      const SurfaceSample& s = eval[i];
      glm::dvec3 pc;
      const glm::dvec3 r = raster(s.P, &pc);
      const double depth = r.z;
      if (!(depth > 0.0) && !camera.Orthographic()) continue;
      // raster = centre + k·(x, −y), k = scale/depth (perspective) or scale; for a camera-
      // space direction d: ∂raster = k·(dx + x·dz/depth, −(dy + y·dz/depth)), the dz terms
      // only in perspective.
      const double k = camera.Orthographic() ? scale : scale / depth;
      const double px = camera.Orthographic() ? 0.0 : pc.x / depth;
      const double py = camera.Orthographic() ? 0.0 : pc.y / depth;
      auto project = [&](const glm::dvec3& d) {
        return glm::dvec2(k * (d.x + px * d.z), -k * (d.y + py * d.z));
      };
      const glm::dvec2 ru = project(linear * s.dPdu), rv = project(linear * s.dPdv);
      const glm::dvec2 f = glm::dvec2(targets[i]) - glm::dvec2(r);
      // Solve [ru rv]·Δ = f by Cramer's rule; a tiny determinant (relative to the columns'
      // lengths) means the surface is seen edge-on there: no reliable step.
      const double det = ru.x * rv.y - rv.x * ru.y;
      if (!(std::abs(det) > 1e-12 * glm::length(ru) * glm::length(rv))) continue;
      const glm::dvec2 delta((f.x * rv.y - rv.x * f.y) / det, (ru.x * f.y - f.x * ru.y) / det);
      const glm::dvec2 next = ClampToDomain(uv[i] + delta, domain);
      if (std::isfinite(next.x) && std::isfinite(next.y)) uv[i] = next;
    }
  }
  surface.Evaluate(patch, uv, eval);
  // Keep a refined point only where Newton converged onto this sample's own surface layer: it
  // projects within kExactHitTolerance px of the target, at the micropolygon's depth within
  // kExactHitDepthTolerance (relative). Elsewhere (no solution past a silhouette, a fold, a
  // step out of the domain) the interpolated (u,v) stays.
  std::vector<size_t> reverted;
  for (size_t i = 0; i < uv.size(); ++i) {
    glm::dvec3 pc;
    const glm::dvec3 r = raster(eval[i].P, &pc);
    const bool converged =
        glm::length(glm::dvec2(r) - glm::dvec2(targets[i])) <= kExactHitTolerance &&
        std::abs(r.z - targets[i].z) <= kExactHitDepthTolerance * std::abs(targets[i].z);
    if (!converged && uv[i] != start[i]) {
      uv[i] = start[i];
      reverted.push_back(i);
    }
  }
  for (const size_t i : reverted) eval[i] = surface.EvaluateOne(patch, uv[i]);
}

}  // namespace patchlight
