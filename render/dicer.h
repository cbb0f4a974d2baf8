// patchlight — render: dicing. Chooses each patch's tessellation rates from its projected size
// and projects the resulting grid into raster space. The tessellation itself (parameter space,
// stitched to the edge rates) is surfaces/tessellation.*.
//
// Watertightness: the rate of an edge is a function of that edge's own projected geometry
// only, sampled at parameters symmetric under reversal and summed in an order that does not
// depend on the edge's direction, so two patches sharing an edge pick the same rate and (with
// boundary points at exactly k/rate) the same boundary points.
#pragma once

#include "render/camera.h"
#include "surfaces/surface.h"

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace patchlight {

struct DiceOptions {
  double shadingRate = 1.0;  ///< target (longest) micropolygon edge length, pixels
  /// Largest distance, in pixels, a micropolygon edge may stray from the projected surface
  /// curve (estimated from the curve's second differences); ≤ 0 turns the criterion off. It
  /// bounds the silhouette's error and how far a sample's interpolated (u,v) lands from the
  /// surface point under it, whatever the shading rate.
  double flatness = 0.02;
  int maxRate = 256;        ///< cap per edge and per inner direction
  double nearDepth = 1e-6;  ///< vertices nearer than this are "behind the eye"
  /// Patches whose raster bounds miss [−margin, W+margin]×[−margin, H+margin] are culled.
  double margin = 2.0;
  /// Cull patches outside the view (CullPatch), and chunks hidden behind nearer samples
  /// (TileSamples::occlusionCulling, set from this by the renderer). Off only to check that
  /// culling is exact.
  bool cull = true;
  /// > 0: every edge and inner rate is this value (clamped to [1, maxRate]) whatever the
  /// patch's projected size: uniform dicing, the reference adaptive dicing is compared with.
  /// Crack-free too: neighbours agree on every rate trivially.
  int uniformRate = 0;
};

/// One diced grid vertex: raster position, camera depth, patch parameters.
struct DicedVertex {
  float x, y;  ///< raster
  float z;  ///< depth (−z_camera); ≤ nearDepth means behind the eye: such triangles are skipped
  float u, v;  ///< patch parameters
};

/// A run of consecutive triangles with their raster bounds, for cheap rejection per tile.
struct MicropolygonChunk {
  uint32_t first = 0, count = 0;
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  float z0 = 0, z1 = 0;  ///< depth range of the in-front vertices (occlusion culling)
};

/// A patch diced and projected.
struct DicedPatch {
  int object = 0;
  int patch = 0;
  std::array<int, 4> edgeRates{};
  std::array<int, 2> innerRates{};
  std::vector<DicedVertex> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<MicropolygonChunk> chunks;
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< raster bounds of the vertices in front of the eye
  float z0 = 0;  ///< the nearest depth of its chunks (+1e30 when none): the draw order's key
};

/// The rate an edge needs: the larger of ceil(projected length / shadingRate) and the segments
/// that keep each within `flatness` of the curve, clamped to [1, maxRate], with the length and
/// the bend measured along the polyline `raster` (points at parameters j/(n−1)). Symmetric:
/// reversing `raster` gives the same rate. A polyline with a point behind the eye gets maxRate;
/// a collapsed edge gets 1.
int EdgeRate(std::span<const glm::dvec3> raster, const DiceOptions& options);

/// Edge and inner rates of a patch (edges in surfaces/tessellation.h order), from samples of
/// its boundary curves and of its mid isolines (or all options.uniformRate when that is > 0).
void ChooseRates(const PatchSet& surface, int patch, const glm::dmat4& worldFromObject,
                 const Camera& camera, const DiceOptions& options, std::array<int, 4>* edgeRates,
                 std::array<int, 2>* innerRates);

/// True when the patch's conservative bounds lie wholly outside the view (or behind the eye).
bool CullPatch(const PatchSet& surface, int patch, const glm::dmat4& worldFromObject,
               const Camera& camera, const DiceOptions& options);

/// Dices and projects one patch. Returns false (and leaves `out` empty) when it is culled.
bool DicePatch(const PatchSet& surface, int object, int patch, const glm::dmat4& worldFromObject,
               const Camera& camera, const DiceOptions& options, DicedPatch* out);

}  // namespace patchlight
