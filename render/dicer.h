// patchlight — render: dicing. Chooses each patch's tessellation rates from its projected size
// and projects the resulting grid into raster space. The tessellation itself (parameter space,
// stitched to the edge rates) is surfaces/tessellation.*.
//
// Watertightness: the rate of an edge is a function of that edge's own projected geometry
// only, sampled at parameters symmetric under reversal and summed in an order that does not
// depend on the edge's direction, so two patches sharing an edge pick the same rate and (with
// boundary points at exactly k/rate) the same boundary points.
//
// Trims (PatchSet::Trim): a patch whose domain is wholly trimmed away is not diced; of the
// others, micropolygons whose (u,v) box is wholly outside are dropped, wholly inside drawn as
// untrimmed ones, and straddling ones flagged, so the rasterizer tests their samples. Chunks
// without a flagged micropolygon keep the untrimmed fast loop.
//
// Watertight trim edges: where a trim curve is a face's edge shared with a neighbouring face,
// that neighbour's diced outline is a chord of the same 3-D curve, up to `flatness` pixels
// away, and the face's own interpolated (u,v) is off by as much again. The kept side therefore
// grows by `trimBand` pixels (converted per micropolygon into face units through the largest
// stretch of its raster-to-(U,V) map), so the two faces overlap along the edge instead of
// leaving a sliver of background between them.
#pragma once

#include "render/camera.h"
#include "surfaces/surface.h"

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace patchlight {

struct Scene;  // render/scene/scene.h

struct DiceOptions {
  double shadingRate = 1.0;  ///< target (longest) micropolygon edge length, pixels
  /// Largest distance, in pixels, a micropolygon edge may stray from the projected surface
  /// curve (estimated from the curve's second differences); ≤ 0 turns the criterion off. It
  /// bounds the silhouette's error and how far a sample's interpolated (u,v) lands from the
  /// surface point under it, whatever the shading rate. Renders set it from their sample
  /// count (RenderDiceOptions); 0.02 is their value at 16 spp.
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
  /// How far, in pixels, the kept side of a trim curve extends past it (see the principles):
  /// 2.5 × the flatness, covering a neighbour's chord error, this face's own and float
  /// rounding. Capped per micropolygon at half its size in (U,V), so grazing views do
  /// not smear it. 0: exact trims (a sliver may open along shared trim edges).
  double trimBand = 0.05;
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
  /// Some of its micropolygons straddle a trim curve (DicedPatch::trimBand ≥ 0): their samples
  /// are tested against the trim. False for every chunk of an untrimmed patch.
  bool trimmed = false;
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
  /// The patch's trim when some micropolygon straddles a trim curve; nullptr otherwise (an
  /// untrimmed patch, or a trimmed one whose kept micropolygons all lie wholly inside).
  const PatchTrim* trim = nullptr;
  /// With `trim`: per triangle, < 0 when it lies wholly inside, else it straddles a curve and
  /// its samples are kept by PatchTrim::ContainsGrown with this band in face units.
  std::vector<float> trimBand;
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

/// A patch's conservative bounds on screen before it is diced: the corners of its PatchBounds
/// box, placed by worldFromObject and projected. Depth is affine in the world point, so
/// [zmin, zmax] holds the depth of every point of the patch; when every corner is in front of
/// the eye (inFront == 8) the raster rectangle holds every point's projection too (a convex
/// box projects into the hull of its projected corners).
struct PatchScreenBound {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< raster bounds of the in-front corners
  double zmin = 0, zmax = 0;              ///< depth range of all eight corners
  int inFront = 0;                        ///< corners deeper than DiceOptions::nearDepth
  bool empty = true;                      ///< PatchBounds was empty (a patch with no surface)
};

/// The patch's PatchScreenBound (what CullPatch decides from).
PatchScreenBound BoundPatchOnScreen(const PatchSet& surface, int patch,
                                    const glm::dmat4& worldFromObject, const Camera& camera,
                                    const DiceOptions& options);

/// True when `bound` lies wholly outside the view grown by options.margin, or behind the eye.
bool CullBound(const PatchScreenBound& bound, const Camera& camera, const DiceOptions& options);

/// True when the patch's conservative bounds lie wholly outside the view (or behind the eye):
/// CullBound of BoundPatchOnScreen.
bool CullPatch(const PatchSet& surface, int patch, const glm::dmat4& worldFromObject,
               const Camera& camera, const DiceOptions& options);

/// The world-space box of every object's bounds (each non-empty box's 8 corners placed).
Bounds3 SceneWorldBounds(const Scene& scene);

/// The outline tolerance a render dices to, as a fraction of the spacing between its samples
/// (1/strata px for strata × strata samples per pixel): 0.02 px at the default 16 spp, 0.04 px
/// at 4 spp, 0.01 px at 64 spp. An outline off by e px misclassifies the samples within e of
/// the true silhouette, which moves an edge pixel's coverage by about e whatever the sample
/// count, while the jittered samples' own error at an edge shrinks as the count grows. Tied to
/// the spacing, the dicing's share of the coverage error stays about the same at every count:
/// 0.4–0.7 of the sampling's RMS from 1 to 64 spp (RenderInvariantsTest.
/// OutlineErrorStaysUnderTheSamplingError). The fixed 0.02 px used before gave 0.18 at 1 spp
/// and 0.34 at 4 (dicing finer than the samples can show) and 1.1 at 64 (the dicing then
/// limited the edges).
inline constexpr double kFlatnessPerSampleSpacing = 0.08;

/// The DiceOptions a render uses (Render's set-up; the tests derive theirs here too): the
/// shading rate, the flatness kFlatnessPerSampleSpacing / strata and a trim band 2.5 times
/// that, a cull margin of the filter margin + 1 px, and a near limit of 1e-6 × the scene's
/// scale (eye to `world`'s centre plus its diagonal), so that it means "at the eye", not a
/// clipping plane.
DiceOptions RenderDiceOptions(const Bounds3& world, const glm::dvec3& eye, double shadingRate,
                              int strata, int filterMargin);

/// Dices and projects one patch. Returns false (and leaves `out` empty) when it is culled: out
/// of view, or trimmed away (its whole domain, grown by 1/16 against the keep-side band, lies
/// outside its trim).
bool DicePatch(const PatchSet& surface, int object, int patch, const glm::dmat4& worldFromObject,
               const Camera& camera, const DiceOptions& options, DicedPatch* out);

}  // namespace patchlight
