// Sampling rasterizer: stratified jittered samples, barycentric edge functions, depth test.
// The inner loops (jitter, coverage) are Highway kernels: render/raster_kernels.cpp.
#include "render/rasterizer.h"

#include "render/raster_kernels.h"

#include <algorithm>
#include <cmath>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace patchlight {

using detail::kInsideSlack;
using detail::PixelIndex;

glm::vec2 SampleOffset(int px, int py, int s, int strata, uint32_t seed) {
  return detail::OffsetFromPixelHash(detail::PixelHash(px, py, seed), s, float(s % strata),
                                     float(s / strata), 1.0f / float(strata));
}

void TileSamples::Reset(const SampleRegion& r, uint32_t seed, bool keepTriangles) {
  region = r;
  const size_t n = r.NumSamples();
  x.resize(n);
  y.resize(n);
  depth.assign(n, std::numeric_limits<float>::infinity());
  id.assign(n, kNoHit);
  u.resize(n);
  v.resize(n);
  tri.resize(keepTriangles ? n : 0);
  blocksX = (r.width + kOcclusionBlock - 1) / kOcclusionBlock;
  blocksY = (r.height + kOcclusionBlock - 1) / kOcclusionBlock;
  blockMaxDepth.assign(size_t(blocksX) * blocksY, std::numeric_limits<float>::infinity());
  blockStale.assign(size_t(blocksX) * blocksY, 0);
  const int spp = r.SamplesPerPixel();
  // Each sample's stratum, once: the jitter kernel then has no integer division.
  strataColumn.resize(size_t(spp));
  strataRow.resize(size_t(spp));
  for (int s = 0; s < spp; ++s) {
    strataColumn[size_t(s)] = float(s % r.strata);
    strataRow[size_t(s)] = float(s / r.strata);
  }
  detail::JitterSamples(*this, seed);
}

std::vector<uint32_t> FrontToBack(std::span<const DicedPatch> patches) {
  std::vector<uint32_t> order(patches.size());
  for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](uint32_t a, uint32_t b) { return patches[a].z0 < patches[b].z0; });
  return order;
}

namespace {

// The largest of n depths (never NaN), four lanes at a time: max is exact in any order.
float MaxDepth(const float* d, int n) {
  int k = 0;
  float m = -std::numeric_limits<float>::infinity();
#if defined(__SSE2__)
  __m128 m4 = _mm_set1_ps(m);
  for (; k + 4 <= n; k += 4) m4 = _mm_max_ps(m4, _mm_loadu_ps(d + k));
  alignas(16) float lanes[4];
  _mm_store_ps(lanes, m4);
  m = std::max(std::max(lanes[0], lanes[1]), std::max(lanes[2], lanes[3]));
#endif
  for (; k < n; ++k) m = std::max(m, d[k]);
  return m;
}

// True when every sample of tile pixels [i0,i1]×[j0,j1] holds a depth ≤ zLimit.
bool PixelsHidden(const TileSamples& ts, int i0, int i1, int j0, int j1, float zLimit) {
  const int spp = ts.region.SamplesPerPixel();
  for (int j = j0; j <= j1; ++j)
    if (!(MaxDepth(&ts.depth[(size_t(j) * ts.region.width + i0) * spp], (i1 - i0 + 1) * spp) <=
          zLimit))
      return false;
  return true;
}

// Occlusion culling of samples in tile pixels [i0,i1]×[j0,j1] (a chunk's, or a patch's bound):
// true when all of them hold depths ≤ zLimit. Per block, its bound decides when it can (a stale
// bound is still an upper bound: writes only lower depths; it is recomputed when it does not
// decide); otherwise the pixels of the range inside the block do, which matters for chunks and
// patches of a few pixels next to a gap.
bool Hidden(TileSamples& ts, int i0, int i1, int j0, int j1, float zLimit) {
  const SampleRegion& r = ts.region;
  const int spp = r.SamplesPerPixel();
  constexpr int kB = TileSamples::kOcclusionBlock;
  for (int bj = j0 / kB; bj <= j1 / kB; ++bj) {
    for (int bi = i0 / kB; bi <= i1 / kB; ++bi) {
      const size_t b = size_t(bj) * ts.blocksX + bi;
      if (ts.blockMaxDepth[b] <= zLimit) continue;
      if (ts.blockStale[b]) {
        float m = -std::numeric_limits<float>::infinity();
        const int pj1 = std::min(r.height, (bj + 1) * kB), pi1 = std::min(r.width, (bi + 1) * kB);
        for (int j = bj * kB; j < pj1; ++j)
          m = std::max(m, MaxDepth(&ts.depth[(size_t(j) * r.width + size_t(bi) * kB) * spp],
                                   (pi1 - bi * kB) * spp));
        ts.blockMaxDepth[b] = m;
        ts.blockStale[b] = 0;
        if (m <= zLimit) continue;
      }
      if (!PixelsHidden(ts, std::max(i0, bi * kB), std::min(i1, bi * kB + kB - 1),
                        std::max(j0, bj * kB), std::min(j1, bj * kB + kB - 1), zLimit))
        return false;
    }
  }
  return true;
}

// The chunk culling bound (RasterizePatch): no sample of micropolygons with vertex depths in
// [z0, z1] is nearer than this. Increasing in z0 and decreasing in z1.
float OcclusionLimit(float z0, float z1) {
  // No sample of the chunk is nearer than z0 by more than the barycentric slack lets the
  // interpolation stray outside [z0, z1] (3·slack·(z1 − z0)), plus float rounding of the
  // interpolation (a few ulp of z; 1e-5·z is ~80 ulp).
  return z0 - 3.0f * kInsideSlack * (z1 - z0) - 1e-5f * std::abs(z0);
}

void MarkStale(TileSamples& ts, int i0, int i1, int j0, int j1) {
  constexpr int kB = TileSamples::kOcclusionBlock;
  for (int bj = j0 / kB; bj <= j1 / kB; ++bj)
    for (int bi = i0 / kB; bi <= i1 / kB; ++bi) ts.blockStale[size_t(bj) * ts.blocksX + bi] = 1;
}

}  // namespace

bool PatchHidden(TileSamples& ts, float x0, float y0, float x1, float y1, float zlo, float zhi) {
  const SampleRegion& r = ts.region;
  const float fx0 = float(r.x0), fy0 = float(r.y0);
  const float fx1 = float(r.x0 + r.width), fy1 = float(r.y0 + r.height);
  // RasterizePatch skips every chunk of such a patch here: their bounds lie in the rectangle.
  if (x1 < fx0 || y1 < fy0 || x0 >= fx1 || y0 >= fy1) return true;
  const int i0 = PixelIndex(x0, fx0, fx1) - r.x0;
  const int i1 = std::min(r.width - 1, PixelIndex(x1, fx0, fx1) - r.x0);
  const int j0 = PixelIndex(y0, fy0, fy1) - r.y0;
  const int j1 = std::min(r.height - 1, PixelIndex(y1, fy0, fy1) - r.y0);
  if (i0 > i1 || j0 > j1) return true;
  // No sample of a micropolygon with vertex depths in [c.z0, c.z1] is nearer than
  // OcclusionLimit(c.z0, c.z1) (what chunk culling rests on); with zlo ≤ c.z0 and c.z1 ≤ zhi that
  // is at least this (monotonic), less 1e-6·z (~16 ulp) for the rounding of the two evaluations.
  const float zLimit = OcclusionLimit(zlo, zhi) - 1e-6f * std::abs(zlo);
  // Every sample under the rectangle (where all of the patch's samples lie) at most zLimit:
  // then none passes the depth test.
  return Hidden(ts, i0, i1, j0, j1, zLimit);
}

int64_t RasterizePatch(const DicedPatch& patch, uint32_t id, float nearDepth, TileSamples& ts) {
  const SampleRegion& r = ts.region;
  const float fx0 = float(r.x0), fy0 = float(r.y0);
  const float fx1 = float(r.x0 + r.width), fy1 = float(r.y0 + r.height);
  int64_t touched = 0;
  for (const MicropolygonChunk& c : patch.chunks) {
    if (c.x1 < fx0 || c.y1 < fy0 || c.x0 >= fx1 || c.y0 >= fy1) continue;
    // The chunk's pixels in the tile.
    const int ci0 = PixelIndex(c.x0, fx0, fx1) - r.x0;
    const int ci1 = std::min(r.width - 1, PixelIndex(c.x1, fx0, fx1) - r.x0);
    const int cj0 = PixelIndex(c.y0, fy0, fy1) - r.y0;
    const int cj1 = std::min(r.height - 1, PixelIndex(c.y1, fy0, fy1) - r.y0);
    if (ci0 > ci1 || cj0 > cj1) continue;
    if (ts.occlusionCulling) {
      const float zLimit = OcclusionLimit(c.z0, c.z1);
      if (Hidden(ts, ci0, ci1, cj0, cj1, zLimit)) continue;
      MarkStale(ts, ci0, ci1, cj0, cj1);
    }
    // The micropolygons, on this CPU's widest vectors (render/raster_kernels.h).
    touched += detail::RasterizeChunk(patch, c, id, nearDepth, ts);
  }
  return touched;
}

}  // namespace patchlight
