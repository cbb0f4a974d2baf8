// The film: a reconstruction filter (render/filters.h) tabulated once, and the per-tile resolve.
#include "render/film.h"

#include "render/film_kernels.h"
#include "render/filters.h"

#include <algorithm>
#include <cmath>
#include <memory>

namespace patchlight {

bool FilterTable::Create(const std::string& name, float width, FilterTable* out,
                         std::string* error) {
  // patchlight's own filters (OpenImageIO 2.4's Filter2D family, same values), at the width
  // given or, when it is ≤ 0, the filter's recommended one.
  ReconstructionFilter f;
  if (!ReconstructionFilter::Create(name, width, &f, error)) return false;
  const float w = f.Width();
  FilterTable t;
  t.radius_ = 0.5f * w;
  t.margin_ = std::max(0, int(std::ceil(t.radius_ - 0.5f)));
  t.size_ = std::max(1, int(std::ceil(2.0f * t.radius_ * kCellsPerPixel)));
  t.table_.resize(size_t(t.size_) * t.size_);
  // Each cell holds the filter at the cell's centre.
  for (int j = 0; j < t.size_; ++j) {
    for (int i = 0; i < t.size_; ++i) {
      const float dx = (i + 0.5f) / kCellsPerPixel - t.radius_;
      const float dy = (j + 0.5f) / kCellsPerPixel - t.radius_;
      const float value = f(dx, dy);
      t.table_[size_t(j) * t.size_ + i] = std::isfinite(value) ? value : 0.0f;
    }
  }
  // Separable filters also get fine 1-D tables: the resolve then multiplies two factors per
  // sample instead of indexing a 2-D table.
  t.separable_ = f.Separable();
  if (t.separable_) {
    const int n = std::max(1, int(std::ceil(2.0f * t.radius_ * kCells1DPerPixel)));
    t.xTable_.resize(n);
    t.yTable_.resize(n);
    for (int i = 0; i < n; ++i) {
      const float d = (i + 0.5f) / kCells1DPerPixel - t.radius_;
      const float wx = f.X(d), wy = f.Y(d);
      t.xTable_[i] = std::isfinite(wx) ? wx : 0.0f;
      t.yTable_[i] = std::isfinite(wy) ? wy : 0.0f;
    }
    // The same tables with a pixel of zeros before and zeros after up to 2m+1 pixels, so that
    // every tap Taps() reads is in range (see there) and it needs no bounds test.
    const size_t padded = size_t(2 * t.margin_ + 2) * kCells1DPerPixel;
    t.xTaps_.assign(padded, 0.0f);
    t.yTaps_.assign(padded, 0.0f);
    std::copy(t.xTable_.begin(), t.xTable_.end(), t.xTaps_.begin() + kCells1DPerPixel);
    std::copy(t.yTable_.begin(), t.yTable_.end(), t.yTaps_.begin() + kCells1DPerPixel);
  }
  *out = std::move(t);
  return true;
}

namespace {

// The separable resolve (render/film_kernels.cpp) works on lanes of kLanes samples: each sample
// pixel's samples are copied into a slot of SampleSlots(spp) entries (unused ones weigh 0), so
// the inner loop has a fixed trip count and keeps kLanes partial sums, without reassociating
// anything: the sums, and so the image, are the same for every tiling and every CPU.
constexpr int kLanes = 4;
int SampleSlots(int spp) {
  return (spp + kLanes - 1) / kLanes * kLanes;
}

// A non-separable filter (the 2-D table) over the (2m+1)² sample pixels around (px, py).
void ResolveGeneralPixel(const TileSamples& samples, const std::vector<glm::vec3>& colour,
                         const FilterTable& filter, int px, int py, float* out) {
  const SampleRegion& r = samples.region;
  const int spp = r.SamplesPerPixel();
  const int m = filter.Margin();
  float sumW = 0.0f, sumA = 0.0f;
  glm::vec3 sumC(0.0f);
  for (int qy = py - m; qy <= py + m; ++qy) {
    // Offset of the sample pixel's origin from this pixel's centre.
    const float ddy = float(qy - py) - 0.5f;
    for (int qx = px - m; qx <= px + m; ++qx) {
      const float ddx = float(qx - px) - 0.5f;
      size_t k = (size_t(qy - r.y0) * r.width + size_t(qx - r.x0)) * spp;
      for (int s = 0; s < spp; ++s, ++k) {
        const float w = filter.Weight(ddx + samples.x[k], ddy + samples.y[k]);
        // Branch-free: background samples weigh in Σw only (their colour is 0).
        const float h = samples.id[k] != kNoHit ? w : 0.0f;
        sumW += w;
        sumA += h;
        sumC += h * colour[k];
      }
    }
  }
  detail::WriteNormalized(sumW, sumA, sumC.x, sumC.y, sumC.z, out);
}

}  // namespace

void ResolvePixels(const TileSamples& samples, const std::vector<glm::vec3>& colour,
                   const FilterTable& filter, int x0, int y0, int x1, int y1, FilmScratch& sc,
                   Image* image) {
  const SampleRegion& r = samples.region;
  const int spp = r.SamplesPerPixel();
  const int m = filter.Margin();
  const int taps = 2 * m + 1;

  // Which sample pixels have any hit: pixels with none in reach are background (0).
  const size_t samplePixels = size_t(r.width) * r.height;
  sc.pixelHit.assign(samplePixels, 0);
  for (size_t q = 0, k = 0; q < samplePixels; ++q) {
    int hits = 0;
    for (int s = 0; s < spp; ++s, ++k) hits += samples.id[k] != kNoHit;
    sc.pixelHit[q] = hits > 0;
  }
  auto background = [&](int px, int py) {
    for (int qy = py - m; qy <= py + m; ++qy)
      for (int qx = px - m; qx <= px + m; ++qx)
        if (sc.pixelHit[size_t(qy - r.y0) * r.width + size_t(qx - r.x0)]) return false;
    return true;
  };
  // Which output pixels are filtered (not background), and which sample pixels they read:
  // those within m of a filtered pixel. Only those get weights and colours set up below.
  const int outW = x1 - x0, outH = y1 - y0;
  sc.filtered.assign(size_t(outW) * outH, 0);
  sc.pixelUsed.assign(samplePixels, 0);
  for (int py = y0; py < y1; ++py) {
    for (int px = x0; px < x1; ++px) {
      if (background(px, py)) continue;
      sc.filtered[size_t(py - y0) * outW + (px - x0)] = 1;
      for (int qy = py - m; qy <= py + m; ++qy)
        for (int qx = px - m; qx <= px + m; ++qx)
          sc.pixelUsed[size_t(qy - r.y0) * r.width + size_t(qx - r.x0)] = 1;
    }
  }

  const bool separable = filter.Separable();
  const int slots = SampleSlots(spp);
  if (separable) {
    // A sample in the sample pixel e ∈ [−m, m] pixels right of (below) an output pixel lies
    // e − ½ + offset from that pixel's centre: its weight factor X(e − ½ + offset) is stored
    // as tap e + m (FilterTable::TapsX). The weights depend on the offsets only, not on the
    // tile. Colour is 0 for background samples (ShadeSamples), alpha is 1 for hits.
    // Layout: sample pixel q's slots s (its samples, then padding) in groups of kLanes, each
    // group's coverage, red, green and blue lanes side by side (SeparableResolveJob); its tap e
    // of slot s at (q·taps + e)·slots + s for the weights, so both the setup's writes and the
    // resolve's reads stay within the pixel's own block.
    const size_t totalSlots = samplePixels * slots;
    sc.wx.resize(totalSlots * taps);
    sc.wy.resize(totalSlots * taps);
    sc.channels.resize(totalSlots * 4);
    float* const wx = sc.wx.data();
    float* const wy = sc.wy.data();
    float* const channels = sc.channels.data();
    static_assert(detail::SeparableSetupJob::kBackground == kNoHit);
    static_assert(sizeof(glm::vec3) == 3 * sizeof(float));
    detail::SeparableSetupJob setup;
    setup.x = samples.x.data();
    setup.y = samples.y.data();
    setup.id = samples.id.data();
    setup.rgb = reinterpret_cast<const float*>(colour.data());
    setup.used = sc.pixelUsed.data();
    setup.samplePixels = samplePixels;
    setup.spp = spp;
    setup.slots = slots;
    setup.taps = taps;
    filter.DescribeTaps(&setup);
    setup.wx = wx;
    setup.wy = wy;
    setup.channels = channels;
    detail::SetUpSeparable(setup);
    detail::SeparableResolveJob job;
    job.wx = wx;
    job.wy = wy;
    job.channels = channels;
    job.filtered = sc.filtered.data();
    job.regionWidth = r.width;
    job.slots = slots;
    job.taps = taps;
    job.qx0 = x0 - m - r.x0;
    job.qy0 = y0 - m - r.y0;
    job.width = outW;
    job.height = outH;
    job.out = &image->rgba[image->FrameIndex(x0, y0) * 4];
    job.outStride = size_t(image->width) * 4;
    detail::ResolveSeparable(job);
    return;
  }

  for (int py = y0; py < y1; ++py) {
    for (int px = x0; px < x1; ++px) {
      float* out = &image->rgba[image->FrameIndex(px, py) * 4];
      if (!sc.filtered[size_t(py - y0) * outW + (px - x0)])
        out[0] = out[1] = out[2] = out[3] = 0.0f;
      else
        ResolveGeneralPixel(samples, colour, filter, px, py, out);
    }
  }
}

}  // namespace patchlight
