// patchlight — render: the film. A reconstruction filter (render/filters.h, OpenImageIO's
// Filter2D family with the same values; tabulated once per render) turns a tile's samples into
// its pixels: pixel = Σ w·c / Σ w over the samples within the filter radius of its centre,
// premultiplied, alpha = Σ w·coverage / Σ w (the weights are normalized by their sum here;
// the filters' own are not).
#pragma once

#include "render/film_kernels.h"
#include "render/image.h"
#include "render/options.h"
#include "render/rasterizer.h"
#include "render/scene/scene.h"

#include <glm/vec3.hpp>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace patchlight {

/// A filter tabulated over [−radius, radius]², read-only once built (shareable by threads).
class FilterTable {
 public:
  /// Builds the table of filter `name` (a ReconstructionFilters() name) of width `width` pixels
  /// (≤ 0: the filter's recommended width). False with a one-line message for an unknown name.
  static bool Create(const std::string& name, float width, FilterTable* out, std::string* error);

  float Radius() const { return radius_; }
  /// True when Weight(dx, dy) = WeightX(dx)·WeightY(dy) (the separable filters).
  bool Separable() const { return separable_; }
  /// The 1-D factors of a separable filter; 0 outside (−radius, radius).
  float WeightX(float dx) const { return Lookup1D(xTable_, dx); }
  float WeightY(float dy) const { return Lookup1D(yTable_, dy); }
  /// A separable filter's 1-D factors for a sample at `offset` ∈ [0,1) inside its pixel:
  /// out[(e + Margin())·stride] = X(e − ½ + offset), its weight toward the pixel e whole pixels
  /// before its own (left or above), e = −Margin()..Margin(). One table lookup per tap.
  void TapsX(float offset, float* out, size_t stride) const { Taps(xTaps_, offset, out, stride); }
  void TapsY(float offset, float* out, size_t stride) const { Taps(yTaps_, offset, out, stride); }
  /// Gives the resolve's vector set-up (render/film_kernels.h) what it needs to compute the
  /// same taps itself: the padded tables TapsX and TapsY read, their cells per pixel, the
  /// margin and the radius.
  void DescribeTaps(detail::SeparableSetupJob* job) const {
    job->xTable = xTaps_.data();
    job->yTable = yTaps_.data();
    job->margin = float(margin_);
    job->radius = radius_;
    job->cellsPerPixel = kCells1DPerPixel;
  }
  /// Sample pixels a tile needs beyond its own on each side: ceil(radius − ½).
  int Margin() const { return margin_; }
  /// The (unnormalized) weight at offset (dx, dy) pixels from a pixel centre; 0 outside.
  float Weight(float dx, float dy) const {
    const float fx = (dx + radius_) * kCellsPerPixel, fy = (dy + radius_) * kCellsPerPixel;
    if (!(fx >= 0.0f && fy >= 0.0f && fx < float(size_) && fy < float(size_))) return 0.0f;
    return table_[size_t(int(fy)) * size_ + size_t(int(fx))];
  }

 private:
  static constexpr int kCellsPerPixel = 32;
  static constexpr int kCells1DPerPixel = 256;
  float Lookup1D(const std::vector<float>& t, float d) const {
    const float f = (d + radius_) * kCells1DPerPixel;
    if (!(f >= 0.0f && f < float(t.size()))) return 0.0f;
    return t[size_t(int(f))];
  }
  // Consecutive taps are one pixel, kCells1DPerPixel cells, apart: the first cell index is
  // computed once and the others follow by integer steps. The resolve computes the same cells
  // in its vector set-up (render/film_kernels.cpp); this is the reference its test holds it to.
  // floor(f) without a libm call or SSE4.1's roundss: truncate, then step down for negative
  // non-integers (f is within a few thousand of 0 here, far inside int's range).
  static int Floor(float f) {
    const int i = int(f);
    return i - int(f < float(i));
  }
  // `padded` is a 1-D table with kCells1DPerPixel zeros before it and zeros after it up to
  // (2m+2)·kCells1DPerPixel entries. With m = ceil(r − ½), the shift −½ − m + r lies in
  // (−1, 0], so for an offset in [0,1) the first cell is in [−kCells1DPerPixel,
  // kCells1DPerPixel) and the last, 2m pixels on, below (2m+1)·kCells1DPerPixel: every read
  // is in the padded range, and cells past the filter read 0 as they should.
  void Taps(const std::vector<float>& padded, float offset, float* out, size_t stride) const {
    // (offset − ½ − m + r) evaluated left to right, as every earlier version did: the cell a
    // sample falls in, and so the image, must not depend on how the sum is grouped.
    const float m = float(margin_);
    const int first = Floor((offset - 0.5f - m + radius_) * kCells1DPerPixel) + kCells1DPerPixel;
    for (int e = 0; e <= 2 * margin_; ++e)
      out[size_t(e) * stride] = padded[size_t(first + e * kCells1DPerPixel)];
  }
  bool separable_ = false;
  std::vector<float> xTable_, yTable_;
  std::vector<float> xTaps_, yTaps_;  // the same, padded for Taps
  float radius_ = 0.5f;
  int margin_ = 0;
  int size_ = 0;  // cells per side
  std::vector<float> table_;
};

/// Reusable per-thread buffers of the resolve.
struct FilmScratch {
  /// Separable filters: each sample's 1-D weights per tap, and its coverage and colour, in
  /// slots padded per sample pixel to whole vector lanes (render/film_kernels.h has the layout).
  std::vector<float> wx, wy, channels;
  std::vector<uint8_t> pixelHit;   ///< per sample pixel: 1 when some sample hit, else 0
  std::vector<uint8_t> pixelUsed;  ///< per sample pixel: read by a filtered output pixel
  std::vector<uint8_t> filtered;   ///< per output pixel: not background (a hit within reach)
};

/// Resolves image pixels [x0,x1)×[y0,y1) from `samples` (whose region must cover them plus
/// the filter margin). `colour[k]` is sample k's un-premultiplied colour (must be 0 where
/// samples.id[k] is kNoHit, as ShadeSamples leaves it). Writes premultiplied RGBA into `image`.
/// Pixels with no hit within the filter radius are written as 0 without filtering.
void ResolvePixels(const TileSamples& samples, const std::vector<glm::vec3>& colour,
                   const FilterTable& filter, int x0, int y0, int x1, int y1, FilmScratch& scratch,
                   Image* image);

}  // namespace patchlight
