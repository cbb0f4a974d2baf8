// patchlight — render: the film's separable resolve as a vector kernel (render/film_kernels.cpp),
// compiled by Google Highway once per instruction set and chosen at run time. The film
// (render/film.cpp) lays the samples out and calls it; the results are the same bits on
// every target (see the .cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace patchlight::detail {

/// The samples of each sample pixel sit in `slots` slots (a multiple of 4: its samples, then
/// padding that weighs 0). Slots go in groups of 4 ("lanes"), and each output pixel keeps 4
/// partial sums per quantity, one per lane, added up at the end in lane order.
struct SeparableResolveJob {
  /// Sample pixel q's weight factor toward the output pixel e − m pixels before it (its tap e),
  /// for slot s: wx[(q·taps + e)·slots + s], and likewise wy. 16-byte aligned per group.
  const float* wx = nullptr;
  const float* wy = nullptr;
  /// Per group of 4 slots, 16 floats: coverage (1 hit, 0 not) of the 4 slots, then their red,
  /// green and blue; group g of sample pixel q at (q·slots + 4g)·4.
  const float* channels = nullptr;
  /// Per output pixel (row-major, `width` per row): 0 background (written as 0), else filtered.
  const std::uint8_t* filtered = nullptr;
  int regionWidth = 0;  ///< sample pixels per row of the tile's sample region
  int slots = 0, taps = 0;
  /// The sample pixel of the first output pixel's first tap (its x − m and y − m in the region).
  int qx0 = 0, qy0 = 0;
  int width = 0, height = 0;  ///< output pixels
  float* out = nullptr;       ///< premultiplied RGBA of the first output pixel
  std::size_t outStride = 0;  ///< floats from one output row to the next
};

/// The separable resolve's set-up for one tile: each used sample pixel's taps and channels in
/// the layout SeparableResolveJob reads. Sample k = q·spp + s (sample pixel q, its sample s) has
/// offsets x[k], y[k] ∈ [0,1) inside its pixel, patch id[k] (kNoHit: background) and colour
/// rgb[3k..3k+2] (0 for background). Its tap e reads the padded 1-D table at cell
/// Floor((offset − ½ − margin + radius)·cellsPerPixel) + cellsPerPixel + e·cellsPerPixel, the
/// expression evaluated left to right as FilterTable::TapsX does, so the weights are the same
/// bits as its own. Slots from spp up to `slots` get weight 0 and channels 0.
struct SeparableSetupJob {
  static constexpr std::uint32_t kBackground = UINT32_MAX;  ///< id of a sample that hit nothing
  const float* x = nullptr;
  const float* y = nullptr;
  const std::uint32_t* id = nullptr;
  const float* rgb = nullptr;
  const std::uint8_t* used = nullptr;  ///< per sample pixel: 0 skips it (nothing written)
  std::size_t samplePixels = 0;
  int spp = 0, slots = 0, taps = 0;
  /// The padded tables, the margin m and the radius (FilterTable::DescribeTaps fills them).
  const float* xTable = nullptr;
  const float* yTable = nullptr;
  float margin = 0.0f, radius = 0.0f;
  int cellsPerPixel = 0;
  float* wx = nullptr;
  float* wy = nullptr;
  float* channels = nullptr;
};

void SetUpSeparable(const SeparableSetupJob& job);

/// Normalizes by Σw (a division, not a multiply by 1/Σw, so full coverage is exactly 1); a
/// negative-lobed filter whose weights cancel gives black.
inline void WriteNormalized(float sumW, float sumA, float sumR, float sumG, float sumB,
                            float* out) {
  if (sumW > 1e-20f || sumW < -1e-20f) {
    out[0] = sumR / sumW;
    out[1] = sumG / sumW;
    out[2] = sumB / sumW;
    out[3] = sumA / sumW;
  } else {
    out[0] = out[1] = out[2] = out[3] = 0.0f;
  }
}

/// Resolves every output pixel of `job`: Σw, Σw·coverage and Σw·colour over the taps² sample
/// pixels in reach, each sample's weight wx·wy, normalized by Σw (0 when |Σw| ≤ 1e-20).
void ResolveSeparable(const SeparableResolveJob& job);

/// The Highway targets this build has a kernel for and this CPU runs, best first (tests force
/// each with ForceVectorTargetsForTest (surfaces/vector_targets.h)), and the one a call uses now.
std::vector<std::int64_t> FilmKernelTargets();
std::int64_t FilmKernelActiveTarget();

}  // namespace patchlight::detail
