// Sampling rasterizer: stratified jittered samples, barycentric edge functions, depth test.
#include "render/rasterizer.h"

#include "surfaces/trim_patch_set.h"

#include <algorithm>
#include <cmath>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace patchlight {
namespace {

// A 32-bit integer finalizer (the "lowbias32" mix: xor-shift / multiply rounds) — cheap and
// well distributed, so neighbouring pixels and sample indices get unrelated jitter.
inline uint32_t Mix(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

// Top 24 bits as a float in [0,1): exactly representable, never 1.
inline float UnitFloat(uint32_t h) {
  return float(h >> 8) * (1.0f / 16777216.0f);
}

// Barycentric slack, in units of the micropolygon: neighbouring patches evaluate their shared
// boundary points separately, so the same point can differ by an ulp of its float raster
// coordinate (≈6e-5 px at x ≈ 1000). Accepting samples up to 2e-4 outside closes such
// slivers; a sample claimed twice is resolved by the depth test, and the silhouette grows by
// at most 2e-4 of a micropolygon.
constexpr float kInsideSlack = 2e-4f;

// One micropolygon's coverage of a pixel's samples, tested and written in one pass: sample s
// is taken when it lies inside (barycentrics wA, wB, wC ≥ −slack) and nearer than the depth
// stored there; then its depth, patch, (u,v) and (if kept) micropolygon are written. The SSE2
// path does exactly the scalar path's products and sums (no fused multiply-add), four samples
// per instruction, and blends its results into the buffers, so both write the same bits.
struct SampleWriter {
  float bA, bB, cA, cB;  // wB = bA·dx + bB·dy, wC = cA·dx + cB·dy
  float z0, dzB, dzC;    // z = z0 + wB·dzB + wC·dzC
  float u0, duB, duC;    // u = u0 + wB·duB + wC·duC (the slack lets it stray a hair outside
  float v0, dvB, dvC;    // the domain; Evaluate clamps it back), and v alike
  uint32_t id, tri;
  // The buffers, at the pixel's first sample.
  const float *ox, *oy;
  float *depth, *u, *v;
  uint32_t *ids, *tris;  // tris may be null
  // A micropolygon straddling a trim curve: the kept side and its band (dicer.h).
  const PatchTrim* trim = nullptr;
  double band = 0.0;

  // One sample against the micropolygon: covered and nearer, it takes the micropolygon's
  // depth, id and interpolated (u,v). Trimmed (a micropolygon straddling a trim curve), the
  // sample is first tested at its own (u,v), before anything is written, so that what lies
  // behind a hole stays visible through it; only the few micropolygons along trim curves take
  // that scalar path.
  template <bool kTrimmed>
  void One(float pdx, float pdy, int s) const {
    const float dx = pdx + ox[s], dy = pdy + oy[s];
    const float wB = bA * dx + bB * dy;
    const float wC = cA * dx + cB * dy;
    const float wA = 1.0f - wB - wC;
    const float z = z0 + wB * dzB + wC * dzC;
    if ((wA >= -kInsideSlack) & (wB >= -kInsideSlack) & (wC >= -kInsideSlack) & (z < depth[s])) {
      const float su = u0 + wB * duB + wC * duC;
      const float sv = v0 + wB * dvB + wC * dvC;
      if constexpr (kTrimmed)
        if (!trim->ContainsGrown(glm::dvec2(su, sv), band)) return;
      depth[s] = z;
      ids[s] = id;
      u[s] = su;
      v[s] = sv;
      if (tris) tris[s] = tri;
    }
  }

  // Samples [0, count) of the pixel whose origin is (pdx, pdy) from the first vertex.
  void Pixel(float pdx, float pdy, int count) const {
    int s = 0;
#if defined(__SSE2__)
    const __m128 vpdx = _mm_set1_ps(pdx), vpdy = _mm_set1_ps(pdy);
    const __m128 one = _mm_set1_ps(1.0f), slack = _mm_set1_ps(-kInsideSlack);
    auto blend = [](__m128 m, __m128 a, __m128 b) {  // m ? a : b
      return _mm_or_ps(_mm_and_ps(m, a), _mm_andnot_ps(m, b));
    };
    for (; s + 4 <= count; s += 4) {
      const __m128 dx = _mm_add_ps(vpdx, _mm_loadu_ps(ox + s));
      const __m128 dy = _mm_add_ps(vpdy, _mm_loadu_ps(oy + s));
      const __m128 wB =
          _mm_add_ps(_mm_mul_ps(_mm_set1_ps(bA), dx), _mm_mul_ps(_mm_set1_ps(bB), dy));
      const __m128 wC =
          _mm_add_ps(_mm_mul_ps(_mm_set1_ps(cA), dx), _mm_mul_ps(_mm_set1_ps(cB), dy));
      const __m128 wA = _mm_sub_ps(_mm_sub_ps(one, wB), wC);
      auto lerp = [&](float a0, float aB, float aC) {
        return _mm_add_ps(_mm_add_ps(_mm_set1_ps(a0), _mm_mul_ps(wB, _mm_set1_ps(aB))),
                          _mm_mul_ps(wC, _mm_set1_ps(aC)));
      };
      const __m128 z = lerp(z0, dzB, dzC);
      const __m128 old = _mm_loadu_ps(depth + s);
      const __m128 in = _mm_and_ps(_mm_and_ps(_mm_cmpge_ps(wA, slack), _mm_cmpge_ps(wB, slack)),
                                   _mm_and_ps(_mm_cmpge_ps(wC, slack), _mm_cmplt_ps(z, old)));
      if (_mm_movemask_ps(in) == 0) continue;
      _mm_storeu_ps(depth + s, blend(in, z, old));
      _mm_storeu_ps(u + s, blend(in, lerp(u0, duB, duC), _mm_loadu_ps(u + s)));
      _mm_storeu_ps(v + s, blend(in, lerp(v0, dvB, dvC), _mm_loadu_ps(v + s)));
      auto blendIds = [&](uint32_t* dst, uint32_t value) {
        const __m128i m = _mm_castps_si128(in);
        const __m128i oldIds = _mm_loadu_si128(reinterpret_cast<const __m128i*>(dst));
        const __m128i ids4 = _mm_or_si128(_mm_and_si128(m, _mm_set1_epi32(int32_t(value))),
                                          _mm_andnot_si128(m, oldIds));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(dst), ids4);
      };
      blendIds(ids + s, id);
      if (tris) blendIds(tris + s, tri);
    }
#endif
    for (; s < count; ++s) One<false>(pdx, pdy, s);
  }
};

}  // namespace

// The pixel's part of the sample hash: (seed, px, py) mixed once per pixel.
inline uint32_t PixelHash(int px, int py, uint32_t seed) {
  uint32_t h = Mix(seed ^ 0x9e3779b9u);
  h = Mix(h ^ uint32_t(px));
  return Mix(h ^ uint32_t(py));
}

// Sample s of a pixel: stratum (column, row) = (s mod strata, s div strata), jittered by
// two hashes of (pixel hash, s); `inv` = 1/strata. Reset's loop spells the same arithmetic
// out with the strata tabulated, so that it vectorizes.
inline glm::vec2 OffsetFromPixelHash(uint32_t pixelHash, int s, float column, float row,
                                     float inv) {
  const uint32_t h = Mix(pixelHash ^ uint32_t(s) * 0x85ebca6bu);
  const float jx = UnitFloat(h), jy = UnitFloat(Mix(h ^ 0xc2b2ae35u));
  const float ox = (column + jx) * inv, oy = (row + jy) * inv;
  // (k + j)/n can round up to 1 in float; keep the sample inside its pixel.
  constexpr float kBelowOne = 1.0f - std::numeric_limits<float>::epsilon() / 2;
  return {std::min(ox, kBelowOne), std::min(oy, kBelowOne)};
}

glm::vec2 SampleOffset(int px, int py, int s, int strata, uint32_t seed) {
  return OffsetFromPixelHash(PixelHash(px, py, seed), s, float(s % strata), float(s / strata),
                             1.0f / float(strata));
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
  // Each sample's stratum, once: the loop below then has no integer division.
  strataColumn.resize(size_t(spp));
  strataRow.resize(size_t(spp));
  for (int s = 0; s < spp; ++s) {
    strataColumn[size_t(s)] = float(s % r.strata);
    strataRow[size_t(s)] = float(s / r.strata);
  }
  const float inv = 1.0f / float(r.strata);
  const float* const column = strataColumn.data();
  const float* const row = strataRow.data();
  float* const sx = x.data();
  float* const sy = y.data();
  size_t k = 0;
  for (int j = 0; j < r.height; ++j) {
    for (int i = 0; i < r.width; ++i, k += size_t(spp)) {
      const uint32_t ph = PixelHash(r.x0 + i, r.y0 + j, seed);
      for (int s = 0; s < spp; ++s) {
        const glm::vec2 o = OffsetFromPixelHash(ph, s, column[s], row[s], inv);
        sx[k + size_t(s)] = o.x;
        sy[k + size_t(s)] = o.y;
      }
    }
  }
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

// floor(x) as an int, x first clamped to [lo, hi]: raster coordinates of points near the eye
// plane can be far outside int's range, where the conversion would be undefined.
int PixelIndex(float x, float lo, float hi) {
  return int(std::floor(std::clamp(x, lo, hi)));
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
  const int spp = r.SamplesPerPixel();
  int64_t touched = 0;
  const float* const ox = ts.x.data();
  const float* const oy = ts.y.data();
  float* const sd = ts.depth.data();
  uint32_t* const sid = ts.id.data();
  float* const su = ts.u.data();
  float* const sv = ts.v.data();
  uint32_t* const stri = ts.tri.empty() ? nullptr : ts.tri.data();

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
    for (uint32_t t = c.first; t < c.first + c.count; ++t) {
      const auto& tri = patch.triangles[t];
      const DicedVertex& A = patch.vertices[tri[0]];
      const DicedVertex& B = patch.vertices[tri[1]];
      const DicedVertex& C = patch.vertices[tri[2]];
      if (!(A.z > nearDepth && B.z > nearDepth && C.z > nearDepth)) continue;
      const float minX = std::min({A.x, B.x, C.x}), maxX = std::max({A.x, B.x, C.x});
      const float minY = std::min({A.y, B.y, C.y}), maxY = std::max({A.y, B.y, C.y});
      if (maxX < fx0 || maxY < fy0 || minX >= fx1 || minY >= fy1) continue;
      // Pixel range, tile-local.
      const int i0 = PixelIndex(minX, fx0, fx1) - r.x0;
      const int i1 = std::min(r.width - 1, PixelIndex(maxX, fx0, fx1) - r.x0);
      const int j0 = PixelIndex(minY, fy0, fy1) - r.y0;
      const int j1 = std::min(r.height - 1, PixelIndex(maxY, fy0, fy1) - r.y0);
      if (i0 > i1 || j0 > j1) continue;
      // Everything is relative to vertex A, from differences of global floats, so a sample's
      // result does not depend on which tile computes it (bit-identical for any tiling).
      const float bx = B.x - A.x, by = B.y - A.y, cx = C.x - A.x, cy = C.y - A.y;
      // Twice the signed area; either sign is fine (two-sided), zero means a collapsed
      // micropolygon (e.g. at a pole) that covers nothing.
      const float area2 = bx * cy - cx * by;
      if (!(std::abs(area2) > 1e-12f)) continue;
      ++touched;
      const float inv = 1.0f / area2;
      // Barycentrics: wB = area(A,P,C)/area, wC = area(A,B,P)/area, wA = 1 − wB − wC.
      const float bA = cy * inv, bB = -cx * inv;
      const float cA = -by * inv, cB = bx * inv;
      const float dzB = B.z - A.z, dzC = C.z - A.z;
      const float duB = B.u - A.u, duC = C.u - A.u;
      const float dvB = B.v - A.v, dvC = C.v - A.v;
      // The buffer pointers are set per pixel below.
      SampleWriter w{bA,  bB,  cA, cB, A.z, dzB, dzC, A.u, duB, duC, A.v,
                     dvB, dvC, id, t,  ox,  oy,  sd,  su,  sv,  sid, stri};
      const bool trimmed = c.trimmed && patch.trimBand[t] >= 0.0f;
      if (trimmed) {
        w.trim = patch.trim;
        w.band = patch.trimBand[t];
      }
      // Per pixel, the largest value each barycentric takes over the pixel's square: a linear
      // function peaks at a corner, at offset (max(0,∂x), max(0,∂y)) from the pixel origin.
      // A pixel where one of them stays below −slack holds no covered sample.
      const float bMax = std::max(bA, 0.0f) + std::max(bB, 0.0f);
      const float cMax = std::max(cA, 0.0f) + std::max(cB, 0.0f);
      const float aMax = std::max(-(bA + cA), 0.0f) + std::max(-(bB + cB), 0.0f);
      // The pixels, with the untrimmed fast loop (Pixel) or the per-sample trim test.
      auto cover = [&]<bool kTrimmed>() {
        for (int j = j0; j <= j1; ++j) {
          // Pixel origin minus A: exact (Sterbenz) for the nearby values that occur here.
          const float pdy = float(r.y0 + j) - A.y;
          size_t k = (size_t(j) * r.width + i0) * spp;
          for (int i = i0; i <= i1; ++i) {
            const float pdx = float(r.x0 + i) - A.x;
            {
              const float wB0 = bA * pdx + bB * pdy, wC0 = cA * pdx + cB * pdy;
              if (wB0 + bMax < -kInsideSlack || wC0 + cMax < -kInsideSlack ||
                  1.0f - wB0 - wC0 + aMax < -kInsideSlack) {
                k += spp;
                continue;
              }
            }
            w.ox = ox + k;
            w.oy = oy + k;
            w.depth = sd + k;
            w.u = su + k;
            w.v = sv + k;
            w.ids = sid + k;
            w.tris = stri ? stri + k : nullptr;
            if constexpr (kTrimmed) {
              for (int s = 0; s < spp; ++s) w.One<true>(pdx, pdy, s);
            } else {
              w.Pixel(pdx, pdy, spp);
            }
            k += spp;
          }
        }
      };
      if (trimmed) {
        cover.template operator()<true>();
      } else {
        cover.template operator()<false>();
      }
    }
  }
  return touched;
}

}  // namespace patchlight
