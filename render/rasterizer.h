// patchlight — render: the sampling rasterizer. A tile owns a rectangle of sample pixels (its
// image pixels plus a margin of the filter radius); every pixel holds √N×√N stratified,
// jittered samples whose positions depend only on (pixel x, pixel y, sample index, seed), so the
// image does not depend on tiling or threads. Micropolygons are rasterized with a depth test
// into a visibility buffer that keeps, per sample, which patch is visible there and at which
// (u,v) (interpolated barycentrically from the micropolygon's vertices) and depth. Samples of a
// micropolygon that straddles a trim curve (MicropolygonChunk::trimmed) are kept only where
// their own (u,v) lies on the kept side (PatchTrim::ContainsGrown), tested after the depth
// test and before the write, so a hole shows what lies behind it; other chunks take the
// untrimmed loop unchanged.
//
// Threading: a TileSamples is owned by one thread at a time; nothing here is shared.
#pragma once

#include "render/dicer.h"

#include <cstdint>
#include <span>
#include <vector>

namespace patchlight {

/// "No surface here" in TileSamples::id.
inline constexpr uint32_t kNoHit = UINT32_MAX;

/// A rectangle of sample pixels in image pixel coordinates (may extend past the image).
struct SampleRegion {
  int x0 = 0, y0 = 0;         ///< top-left sample pixel
  int width = 0, height = 0;  ///< in pixels
  int strata = 1;             ///< √(samples per pixel)
  int SamplesPerPixel() const { return strata * strata; }
  size_t NumSamples() const { return size_t(width) * height * SamplesPerPixel(); }
};

/// Offset in [0,1)² of sample `s` of pixel (px, py): stratum (s mod strata, s div strata),
/// jittered by a hash of (px, py, s, seed).
glm::vec2 SampleOffset(int px, int py, int s, int strata, uint32_t seed);

/// The visibility buffer of one tile, structure of arrays. Sample k of pixel (px, py) lives at
/// index ((py − y0)·width + (px − x0))·spp + k.
struct TileSamples {
  SampleRegion region;
  std::vector<float> x, y;   ///< offset of the sample inside its pixel, in [0,1)² (SampleOffset)
  std::vector<float> depth;  ///< nearest depth so far (+∞ when empty)
  std::vector<uint32_t> id;  ///< caller's patch index (the tile's list), or kNoHit
  std::vector<float> u, v;   ///< patch parameters of the visible point
  /// The visible micropolygon (index into DicedPatch::triangles), for the wireframe mode,
  /// which draws the diced mesh; empty (and not written) unless Reset was asked to keep it.
  std::vector<uint32_t> tri;
  std::vector<float> strataColumn, strataRow;  ///< per sample index: its stratum (Reset's)

  /// Occlusion culling: RasterizePatch skips a chunk of micropolygons when every sample under
  /// its bounds already holds a depth nearer than the chunk's nearest point can reach, so it
  /// cannot pass the depth test anywhere (exact: the image is the same with it off). It pays
  /// when patches come nearest first (FrontToBack).
  bool occlusionCulling = true;
  /// Per block of kOcclusionBlock² sample pixels: an upper bound of the depths stored there
  /// (exact when not stale; recomputed lazily after writes mark it stale).
  static constexpr int kOcclusionBlock = 8;
  int blocksX = 0, blocksY = 0;
  std::vector<float> blockMaxDepth;
  std::vector<uint8_t> blockStale;

  /// Sizes the buffers for `region` (reusing capacity), places the samples, clears the hits.
  /// `keepTriangles`: also record each visible sample's micropolygon in `tri`.
  void Reset(const SampleRegion& region, uint32_t seed, bool keepTriangles = false);
};

/// Indices of `patches`, nearest first: by DicedPatch::z0, ties by index. A deterministic
/// order (the same for every tile), so depth ties always resolve the same way.
std::vector<uint32_t> FrontToBack(std::span<const DicedPatch> patches);

/// Occlusion culling of a whole patch before it is diced (render/patch_table.h): true when no
/// micropolygon of a patch whose vertices all project into [x0,x1]×[y0,y1] (raster, in front
/// of the eye) at depths in [zlo, zhi] can pass the depth test anywhere in `samples` — every
/// sample under the rectangle already holds a nearer depth, or the rectangle misses the tile.
/// Exact on the ground chunk culling stands on: every sample such a patch could write lies in
/// a pixel of the rectangle, no nearer than the limit chunk culling uses for its chunks'
/// depth ranges (within [zlo, zhi]), so it fails the depth test now and at any later point of
/// the tile (depths only decrease), and the patch writes nothing.
bool PatchHidden(TileSamples& samples, float x0, float y0, float x1, float y1, float zlo,
                 float zhi);

/// Rasterizes the micropolygons of `patch` that overlap the tile into `samples`, tagging hits
/// with `id`. Micropolygons with a vertex at depth ≤ nearDepth are skipped. Returns the number of
/// micropolygons whose bounds overlapped the tile.
int64_t RasterizePatch(const DicedPatch& patch, uint32_t id, float nearDepth, TileSamples& samples);

}  // namespace patchlight
