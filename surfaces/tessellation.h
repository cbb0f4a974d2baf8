// patchlight — parameter-space tessellation of one patch domain at given edge rates.
//
// Principles:
//  - Everything here is in parameter space: (u,v) points and triangles, no geometry. The
//    renderer chooses the rates (render/dicer.*); mesh studies use the same grids.
//  - Watertight by construction: the boundary points of an edge with rate r sit exactly at the
//    parameters j/r (computed as double(j)/double(r)), so two patches that agree on a shared
//    edge's rate produce bit-identical boundary parameters along it (mirrored when the edge runs
//    the other way in the neighbour).
//  - Layout: an inner regular grid at the inner rates, plus a stitched boundary strip between
//    the outer ring (at the edge rates) and the inner grid's own ring.
//  - Orientation: every triangle is counter-clockwise in (u,v), i.e. it faces along
//    dPdu × dPdv once mapped onto the surface.
//  - Edges, counter-clockwise from vertex 0 = (0,0):
//      Quad:     edge 0 (0,0)→(1,0) [v=0], edge 1 (1,0)→(1,1) [u=1],
//                edge 2 (1,1)→(0,1) [v=1], edge 3 (0,1)→(0,0) [u=0].
//      Triangle: edge 0 (0,0)→(1,0) [v=0], edge 1 (1,0)→(0,1) [u+v=1], edge 2 (0,1)→(0,0) [u=0].
//  - Boundary points come first in `uv`, in that ring order: edge e contributes its points
//    k = 0..rate_e−1 (point k at parameter k/rate_e along the edge's direction), so point k of
//    edge e is uv[BoundaryIndex(e, k)] and k = rate_e is the next edge's corner.
#pragma once

#include "surfaces/surface.h"

#include <glm/vec2.hpp>

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace patchlight {

/// Largest rate any edge or inner direction may take; callers clamp to it.
inline constexpr int kMaxTessellationRate = 1024;

/// Triangles over one patch domain.
struct Tessellation {
  std::vector<glm::dvec2> uv;                      ///< boundary ring first, then inner points
  std::vector<std::array<uint32_t, 3>> triangles;  ///< counter-clockwise in (u,v)
  std::array<int, 4> edgeRates{};                  ///< the rates used (3 used for triangles)
  std::array<int, 4> edgeStart{};                  ///< index in uv of each edge's point k = 0
  int numEdges = 0;                                ///< 4 (quad) or 3 (triangle)
  int numBoundary = 0;                             ///< uv[0..numBoundary) is the ring

  /// Index in uv of point k (0 ≤ k ≤ rate) of edge `edge`; k = rate is the next corner.
  int BoundaryIndex(int edge, int k) const {
    int i = edgeStart[edge] + k;
    return i >= numBoundary ? i - numBoundary : i;
  }
};

/// Tessellates the unit square. `edgeRates` per edge in the order above (each ≥ 1);
/// `innerU`, `innerV` the inner grid's rates (≥ 1; use QuadInnerRates for the default).
/// With all rates 1 the result is two triangles; otherwise inner rates are raised to ≥ 2 so
/// an inner grid exists to stitch to.
Tessellation TessellateQuad(const std::array<int, 4>& edgeRates, int innerU, int innerV);

/// Default inner rates of a quad: the larger of the two opposite edge rates.
inline std::array<int, 2> QuadInnerRates(const std::array<int, 4>& r) {
  return {std::max(r[0], r[2]), std::max(r[1], r[3])};
}

/// Tessellates the unit triangle. `edgeRates` per edge in the order above (each ≥ 1);
/// `inner` the inner grid's rate (≥ 1; default the largest edge rate). With all rates 1 the
/// result is one triangle; otherwise the inner rate is raised to ≥ 3 so an inner grid exists.
Tessellation TessellateTriangle(const std::array<int, 3>& edgeRates, int inner);

/// Dispatches on the domain: rates[0..3] for a quad, rates[0..2] for a triangle; inner rates
/// derived from the edge rates when `inner` is {0,0}.
Tessellation TessellateDomain(PatchDomain domain, const std::array<int, 4>& edgeRates,
                              std::array<int, 2> inner = {0, 0});

}  // namespace patchlight
