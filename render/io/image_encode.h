// patchlight — render: the conversion of a linear, premultiplied float image to the stored
// values of the 8- and 16-bit formats, and attribute values as text. Header-only so that both
// the render library (the PNG writer, render/io/png_writer.cpp) and the OpenImageIO module
// (render/io/oiio/oiio_module_impl.cpp, a separate shared object that links no patchlight
// archive) encode with the same code and the same rounding, bit for bit.
//
// Principles: un-premultiply (c/α, 0 where α = 0), clamp to [0,1], sRGB-encode the colour
// (IEC 61966-2-1), keep alpha linear, round to the nearest code. 8-bit goes through a table
// that gives exactly round(255·encode(c)); 16-bit uses the formula.
#pragma once

#include "render/io/image_io.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <variant>

namespace patchlight::detail {

/// sRGB transfer (IEC 61966-2-1): 12.92·c for c ≤ 0.0031308, else 1.055·c^(1/2.4) − 0.055;
/// input clamped to [0,1] first.
inline float SrgbEncode(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

/// 8-bit sRGB by table. The code of a linear value c is the number of decision levels
/// t_k = decode((k − ½)/255), k = 1..255, at or below c (decode: e/12.92 for e ≤ 0.04045, else
/// ((e + 0.055)/1.055)^2.4): the rounding of round(255·SrgbEncode(c)) without a pow.
/// The count is std::upper_bound over the levels; to make it O(1), a table over kBins equal
/// bins of [0,1) holds the count at each bin's left end, and a short scan adds the levels
/// inside the bin (the closest two levels are 1/(255·12.92) ≈ 3e-4 apart, wider than a bin,
/// so the scan takes at most one step).
class Srgb8Table {
 public:
  static constexpr int kBins = 4096;

  Srgb8Table() {
    for (int k = 1; k <= 255; ++k) {
      const double e = (k - 0.5) / 255.0;
      levels_[size_t(k - 1)] = float(e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4));
    }
    levels_[255] = std::numeric_limits<float>::infinity();  // no 256th level
    for (int b = 0; b < kBins; ++b) {
      // b/kBins is exact in float (a power-of-two denominator), the same value Code() computes.
      const float left = float(b) / float(kBins);
      start_[size_t(b)] =
          uint8_t(std::upper_bound(levels_.begin(), levels_.begin() + 255, left) - levels_.begin());
    }
  }

  /// round(255·SrgbEncode(c)) for a linear value c (NaN and c ≤ 0: 0; c ≥ 1: 255).
  uint8_t operator()(float c) const {
    if (!(c > 0.0f)) return 0;  // also NaN, which never reaches here by contract
    if (c >= 1.0f) return 255;  // every level is below decode(254.5/255) < 1
    // c·kBins is exact (power-of-two scale), so bin b's left end is ≤ c. A bin holds at most
    // one level (above), so one comparison, without a branch, finishes the count.
    const int k = start_[size_t(int(c * float(kBins)))];
    return uint8_t(k + int(levels_[size_t(k)] <= c));
  }

  /// The same count by binary search over the levels: the reference the table must match.
  uint8_t BySearch(float c) const {
    if (!(c > 0.0f)) return 0;
    return uint8_t(std::upper_bound(levels_.begin(), levels_.begin() + 255, c) - levels_.begin());
  }

 private:
  std::array<float, 256> levels_{};  // the 255 levels, then +∞
  std::array<uint8_t, kBins> start_{};
};

/// One run of `pixels` RGBA pixels to stored codes (T = uint8_t or uint16_t, native order):
/// un-premultiply, sRGB-encode the colour (16-bit: the formula; 8-bit: the table, same
/// rounding), keep alpha linear, round to the nearest code.
template <typename T>
void EncodePixels(const float* rgba, size_t pixels, const Srgb8Table& table, T* out) {
  constexpr float kMax = float(std::numeric_limits<T>::max());
  for (size_t p = 0; p < pixels; ++p) {
    const float* in = rgba + p * 4;
    const float a = std::clamp(in[3], 0.0f, 1.0f);
    if (a == 0.0f) {  // background, most of many images: every code is 0, as below
      for (int c = 0; c < 4; ++c) out[p * 4 + c] = 0;
      continue;
    }
    for (int c = 0; c < 3; ++c) {
      const float straight = a > 0.0f ? in[c] / a : 0.0f;
      if constexpr (sizeof(T) == 1)
        out[p * 4 + c] = table(straight);
      else
        out[p * 4 + c] = T(SrgbEncode(straight) * kMax + 0.5f);
    }
    out[p * 4 + 3] = T(a * kMax + 0.5f);
  }
}

/// An attribute's value as text, the way the text-only formats (PNG tEXt chunks) hold it:
/// strings as they are, numbers in the default stream notation ("0.5", "16"), vectors as three
/// numbers separated by spaces ("0 -10 5").
inline std::string AttributeText(const ImageAttribute& a) {
  return std::visit(
      [](const auto& v) -> std::string {
        using V = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<V, std::string>) {
          return v;
        } else if constexpr (std::is_same_v<V, glm::vec3>) {
          std::ostringstream s;
          s << v.x << " " << v.y << " " << v.z;
          return s.str();
        } else {
          std::ostringstream s;
          s << v;
          return s.str();
        }
      },
      a.value);
}

}  // namespace patchlight::detail
