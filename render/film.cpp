// The film: an OpenImageIO Filter2D tabulated once, and the per-tile resolve.
#include "render/film.h"

#include <OpenImageIO/filter.h>

#include <cmath>
#include <memory>

namespace patchlight {

bool FilterTable::Create(const std::string& name, float width, FilterTable* out,
                         std::string* error) {
  // The recommended width comes from OpenImageIO's own filter list.
  float w = width;
  if (!(w > 0.0f)) {
    w = 0.0f;
    for (int i = 0; i < OIIO::Filter2D::num_filters(); ++i) {
      OIIO::FilterDesc d;
      OIIO::Filter2D::get_filterdesc(i, &d);
      if (name == d.name) w = d.width;
    }
    if (w <= 0.0f) w = 3.0f;  // aliases (e.g. "catrom") are not listed; 3 px is a sane width
  }
  std::unique_ptr<OIIO::Filter2D, void (*)(OIIO::Filter2D*)> f(OIIO::Filter2D::create(name, w, w),
                                                               &OIIO::Filter2D::destroy);
  if (!f) {
    if (error) *error = "unknown reconstruction filter '" + name + "'";
    return false;
  }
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
      const float value = (*f)(dx, dy);
      t.table_[size_t(j) * t.size_ + i] = std::isfinite(value) ? value : 0.0f;
    }
  }
  *out = std::move(t);
  return true;
}

void ResolvePixels(const TileSamples& samples, const std::vector<glm::vec3>& colour,
                   const FilterTable& filter, int x0, int y0, int x1, int y1, Image* image) {
  const SampleRegion& r = samples.region;
  const int spp = r.SamplesPerPixel();
  const int m = filter.Margin();
  for (int py = y0; py < y1; ++py) {
    for (int px = x0; px < x1; ++px) {
      float sumW = 0.0f, sumA = 0.0f;
      glm::vec3 sumC(0.0f);
      for (int qy = py - m; qy <= py + m; ++qy) {
        // Offset of the sample pixel's origin from this pixel's centre (exact small numbers,
        // so the weight does not depend on the tile).
        const float ddy = float(qy - py) - 0.5f;
        for (int qx = px - m; qx <= px + m; ++qx) {
          const float ddx = float(qx - px) - 0.5f;
          size_t k = (size_t(qy - r.y0) * r.width + size_t(qx - r.x0)) * spp;
          for (int s = 0; s < spp; ++s, ++k) {
            const float w = filter.Weight(ddx + samples.x[k], ddy + samples.y[k]);
            sumW += w;
            if (samples.id[k] != kNoHit) {
              sumA += w;
              sumC += w * colour[k];
            }
          }
        }
      }
      float* out = image->Pixel(px, py);
      // Normalize by Σw (a division, not a multiply by 1/Σw, so full coverage is exactly 1);
      // a negative-lobed filter whose weights cancel gives black.
      if (std::abs(sumW) > 1e-20f) {
        out[0] = sumC.x / sumW;
        out[1] = sumC.y / sumW;
        out[2] = sumC.z / sumW;
        out[3] = sumA / sumW;
      } else {
        out[0] = out[1] = out[2] = out[3] = 0.0f;
      }
    }
  }
}

}  // namespace patchlight
