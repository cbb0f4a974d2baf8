// patchlight — render: the rasterizer's two inner loops (render/rasterizer.h), compiled once per
// Highway target (render/raster_kernels.cpp) and picked at run time for the CPU: the coverage,
// depth test and writes of a chunk of micropolygons, one pixel's samples per vector (16 lanes
// with AVX-512: all of a 16-spp pixel), and the stratified jitter of a tile's samples.
//
// Every target does the same IEEE float operations in the same order per sample as the scalar
// rule spelled out here (OffsetFromPixelHash, and SampleCoverage in the kernel file), with no
// fused multiply-add (the file is compiled with -ffp-contract=off), so the visibility buffer
// and the image are the same bits on every CPU of a render farm (tests/raster_kernels_test.cpp).
#pragma once

#include "render/rasterizer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace patchlight::detail {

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

// The pixel's part of the sample hash: (seed, px, py) mixed once per pixel.
inline uint32_t PixelHash(int px, int py, uint32_t seed) {
  uint32_t h = Mix(seed ^ 0x9e3779b9u);
  h = Mix(h ^ uint32_t(px));
  return Mix(h ^ uint32_t(py));
}

// The multiplier of the sample index in the sample hash, and the tweak of the second hash.
inline constexpr uint32_t kSampleMultiplier = 0x85ebca6bu, kSecondHash = 0xc2b2ae35u;
// (k + j)/n can round up to 1 in float; offsets are clamped to the float below 1.
inline constexpr float kBelowOne = 1.0f - std::numeric_limits<float>::epsilon() / 2;

// Sample s of a pixel: stratum (column, row) = (s mod strata, s div strata), jittered by
// two hashes of (pixel hash, s); `inv` = 1/strata. The jitter kernel computes the same, lane
// by lane.
inline glm::vec2 OffsetFromPixelHash(uint32_t pixelHash, int s, float column, float row,
                                     float inv) {
  const uint32_t h = Mix(pixelHash ^ uint32_t(s) * kSampleMultiplier);
  const float jx = UnitFloat(h), jy = UnitFloat(Mix(h ^ kSecondHash));
  const float ox = (column + jx) * inv, oy = (row + jy) * inv;
  return {std::min(ox, kBelowOne), std::min(oy, kBelowOne)};
}

// Barycentric slack, in units of the micropolygon: neighbouring patches evaluate their shared
// boundary points separately, so the same point can differ by an ulp of its float raster
// coordinate (≈6e-5 px at x ≈ 1000). Accepting samples up to 2e-4 outside closes such
// slivers; a sample claimed twice is resolved by the depth test, and the silhouette grows by
// at most 2e-4 of a micropolygon.
inline constexpr float kInsideSlack = 2e-4f;

// floor(x) as an int, x first clamped to [lo, hi]: raster coordinates of points near the eye
// plane can be far outside int's range, where the conversion would be undefined.
inline int PixelIndex(float x, float lo, float hi) {
  return int(std::floor(std::clamp(x, lo, hi)));
}

/// Places the samples of `samples.region` (sizes already set): x, y from OffsetFromPixelHash
/// with the strata of samples.strataColumn / strataRow.
void JitterSamples(TileSamples& samples, uint32_t seed);

/// Rasterizes the micropolygons of chunk `chunk` of `patch` (its culling already done) into
/// `samples` (RasterizePatch's loop body); returns how many of them were rasterized.
int64_t RasterizeChunk(const DicedPatch& patch, const MicropolygonChunk& chunk, uint32_t id,
                       float nearDepth, TileSamples& samples);

/// The Highway targets this build has kernels for and this CPU runs, and the one in use.
std::vector<int64_t> RasterKernelTargets();
int64_t RasterKernelActiveTarget();

}  // namespace patchlight::detail
