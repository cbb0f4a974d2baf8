// patchlight — render: exact hits (`render --exact-hits`). A visible sample's (u,v) comes from
// interpolating its micropolygon's vertices, so P(u,v) projects a little off the sample's
// position: the micropolygon is a chord of the surface. Newton's method on
//   F(u,v) = raster(P(u,v)) − target = 0,   J = ∂raster/∂P · [∂P/∂u  ∂P/∂v]
// moves (u,v) to the surface point that projects exactly onto the target, so the normal, the
// lighting and the depth are those of the true surface under the sample (with per-pixel
// shading: under the mean position of the patch's samples in the pixel). Coverage still comes
// from the micropolygons, whose outline the dicer keeps within 0.08 of the sample spacing of the
// surface's (0.02 px at 16 spp).
#pragma once

#include "render/camera.h"
#include "surfaces/surface.h"

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <span>

namespace patchlight {

/// Newton steps taken by Render with exact hits: the interpolated (u,v) starts within a
/// fraction of a micropolygon, where Newton converges quadratically (RefineToRasterTest).
inline constexpr int kExactHitSteps = 2;
/// A refined point is kept only when it projects within this many pixels of its target...
inline constexpr double kExactHitTolerance = 1e-3;
/// ...at a depth within this fraction of the micropolygon's (not another layer of the patch).
inline constexpr double kExactHitDepthTolerance = 1e-3;

/// Moves each uv[i] of patch `patch` (object space, placed by worldFromObject) toward the point
/// whose projection is targets[i] = (raster x, raster y, the micropolygon's depth there),
/// `steps` Newton steps, keeping it in the patch's domain; a step whose Jacobian is singular
/// (a silhouette edge-on, a degenerate point) or not finite leaves that point where it is.
/// Points that end up off the target (see the tolerances) go back to their starting (u,v).
/// `eval` receives the final evaluations. All spans have the same size.
void RefineToRaster(const PatchSet& surface, int patch, const glm::dmat4& worldFromObject,
                    const Camera& camera, std::span<const glm::dvec3> targets,
                    std::span<glm::dvec2> uv, std::span<SurfaceSample> eval, int steps);

}  // namespace patchlight
