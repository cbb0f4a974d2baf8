// The reconstruction filters: OpenImageIO 2.4's Filter2D family without OpenImageIO.
//
// The definitions follow OpenImageIO 2.4's src/libutil/filter.cpp (and fast_exp from its
// fmath.h) operation for operation, so images do not change when the film stops using
// OpenImageIO's objects: each constant is rounded to float where OpenImageIO rounds it, and
// each expression keeps OpenImageIO's association order. This file is compiled with
// -ffp-contract=off (render/CMakeLists.txt) so that a build for a CPU with FMA does not fuse
// a·b + c differently from Debian's baseline x86-64 build of OpenImageIO.

#include "render/filters.h"

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace patchlight {
namespace {

// OpenImageIO writes float(M_PI); std::numbers::pi is the same double.
constexpr float kPi = static_cast<float>(std::numbers::pi);

// The table: name, canonical name, recommended width, separable, formula. Widths are those of
// OpenImageIO's filter2d_list, an alias taking its filter's. Separability is that of the
// object Filter2D::create returns (which the film has always used); the one place this
// differs from filter2d_list is nuke-lanczos6, listed there as not separable although create
// returns the (separable) lanczos3 filter for it.
constexpr std::array<FilterInfo, 20> kFilters = {{
    {"box", "box", 1.0f, true, FilterShape::Box},
    {"triangle", "triangle", 2.0f, true, FilterShape::Triangle},
    {"gaussian", "gaussian", 3.0f, true, FilterShape::Gaussian},
    {"sharp-gaussian", "sharp-gaussian", 2.0f, true, FilterShape::SharpGaussian},
    {"catmull-rom", "catmull-rom", 4.0f, true, FilterShape::CatmullRom},
    {"catrom", "catmull-rom", 4.0f, true, FilterShape::CatmullRom},
    {"blackman-harris", "blackman-harris", 3.0f, true, FilterShape::BlackmanHarris},
    {"sinc", "sinc", 4.0f, true, FilterShape::Sinc},
    {"lanczos3", "lanczos3", 6.0f, true, FilterShape::Lanczos3},
    {"lanczos", "lanczos3", 6.0f, true, FilterShape::Lanczos3},
    {"nuke-lanczos6", "lanczos3", 6.0f, true, FilterShape::Lanczos3},
    {"radial-lanczos3", "radial-lanczos3", 6.0f, false, FilterShape::RadialLanczos3},
    {"mitchell", "mitchell", 4.0f, true, FilterShape::Mitchell},
    {"bspline", "b-spline", 4.0f, true, FilterShape::BSpline},
    {"b-spline", "b-spline", 4.0f, true, FilterShape::BSpline},
    {"disk", "disk", 1.0f, false, FilterShape::Disk},
    {"cubic", "cubic", 4.0f, true, FilterShape::Cubic},
    {"keys", "keys", 4.0f, true, FilterShape::Keys},
    {"simon", "simon", 4.0f, true, FilterShape::Simon},
    {"rifman", "rifman", 4.0f, true, FilterShape::Rifman},
}};

// The names alone, derived from the table (not a second list).
constexpr std::array<std::string_view, kFilters.size()> kNames = [] {
  std::array<std::string_view, kFilters.size()> names{};
  for (size_t i = 0; i < kFilters.size(); ++i) names[i] = kFilters[i].name;
  return names;
}();

// OpenImageIO's fast_exp2: a degree-5 polynomial for 2^frac (Horner, a·b + c steps) with the
// integer part added to the exponent bits. Up to ~230 ulp from exp2f, so the Gaussians must use
// it, not std::exp, to keep OpenImageIO's values.
float FastExp2(float value) {
  const float x0 = value < -126.0f ? -126.0f : (value > 126.0f ? 126.0f : value);
  const int m = int(x0);
  float x = x0 - float(m);
  x = 1.0f - (1.0f - x);  // crushes denormals, as OpenImageIO does
  float r = 1.33336498402e-3f;
  r = x * r + 9.810352697968e-3f;
  r = x * r + 5.551834031939e-2f;
  r = x * r + 0.2401793301105f;
  r = x * r + 0.693144857883f;
  r = x * r + 1.0f;
  return std::bit_cast<float>(std::bit_cast<uint32_t>(r) + (uint32_t(m) << 23));
}

// fast_exp(x) = fast_exp2(x · float(1/ln 2)).
float FastExp(float x) {
  return FastExp2(x * static_cast<float>(1.0 / std::numbers::ln2));
}

// The 1-D formulas over their own normalized domains (OpenImageIO's static helpers).

// Triangle on [−1, 1]: 1 − |x|.
float Triangle(float x) {
  x = std::fabs(x);
  return x < 1.0f ? 1.0f - x : 0.0f;
}

// Gaussian on [−1, 1]: e^(−k·x²), k = 2 (gaussian) or 4 (sharp-gaussian).
float Gaussian(float x, float k) {
  x = std::fabs(x);
  return x < 1.0f ? FastExp(-k * (x * x)) : 0.0f;
}

// Catmull-Rom on [−2, 2]: (3|x|³ − 5x² + 2) inside 1, (−|x|³ + 5x² − 8|x| + 4) beyond (both ×2).
float CatmullRom(float x) {
  x = std::fabs(x);
  const float x2 = x * x;
  const float x3 = x * x2;
  if (x >= 2.0f) return 0.0f;
  return x < 1.0f ? (3.0f * x3 - 5.0f * x2 + 2.0f) : (-x3 + 5.0f * x2 - 8.0f * x + 4.0f);
}

// Blackman-Harris on [−1, 1], moved to [0, 1]: a0 + a1·cos 2πt + a2·cos 4πt + a3·cos 6πt, with
// cos 4πt = 2c² − 1 and cos 6πt = c·(2·cos 4πt − 1) from c = cos 2πt (one cosine).
float BlackmanHarris(float x) {
  if (x < -1.0f || x > 1.0f) return 0.0f;
  x = (x + 1.0f) * 0.5f;
  const float a0 = 0.35875f, a1 = -0.48829f, a2 = 0.14128f, a3 = -0.01168f;
  const float cos2 = std::cos(2.0f * kPi * x);
  const float cos4 = 2.0f * cos2 * cos2 - 1.0f;
  const float cos6 = cos2 * (2.0f * cos4 - 1.0f);
  return a0 + a1 * cos2 + a2 * cos4 + a3 * cos6;
}

// sinc(x) = sin(πx)/(πx) within `radius` pixels, 1 near 0.
float Sinc(float x, float radius) {
  x = std::fabs(x);
  if (x > radius) return 0.0f;
  return x < 0.0001f ? 1.0f : std::sin(kPi * x) / (kPi * x);
}

// Lanczos-3 on [−3, 3]: a/(π²x²)·sin(πx/a)·sin(πx), a = 3, with sin(πx) = sin(3·πx/a) =
// (3 − 4s²)·s from s = sin(πx/a) (one sine).
float Lanczos3(float x) {
  const float a = 3.0f;
  const float aInv = 1.0f / a;
  x = std::fabs(x);
  if (x > a) return 0.0f;
  if (x < 0.0001f) return 1.0f;
  const float s1 = std::sin(x * aInv * kPi);
  const float s3 = (-4.0f * s1 * s1 + 3.0f) * s1;
  return a / (x * x * (kPi * kPi)) * s1 * s3;
}

// Mitchell-Netravali (B = C = 1/3) on [−1, 1], its paper's [−2, 2] scaled by 2.
float Mitchell(float x) {
  x = std::fabs(x);
  if (x > 1.0f) return 0.0f;
  x *= 2.0f;
  const float x2 = x * x;
  const float b = 1.0f / 3.0f;
  const float c = 1.0f / 3.0f;
  const float sixth = 1.0f / 6.0f;
  if (x >= 1.0f) {
    return ((-b - 6.0f * c) * x * x2 + (6.0f * b + 30.0f * c) * x2 + (-12.0f * b - 48.0f * c) * x +
            (8.0f * b + 24.0f * c)) *
           sixth;
  }
  return ((12.0f - 9.0f * b - 6.0f * c) * x * x2 + (-18.0f + 12.0f * b + 6.0f * c) * x2 +
          (6.0f - 2.0f * b)) *
         sixth;
}

// Uniform cubic B-spline on [−2, 2] (Stark et al., JGT 10(1)): b1(1 − |x|) inside 1,
// b0(2 − |x|) beyond, b0(t) = t³/6, b1(t) = ½t(t(1 − t) + 1) + 1/6.
float BSpline(float x) {
  x = std::fabs(x);
  if (x <= 1.0f) {
    const float t = 1.0f - x;
    return 0.5f * t * (t * (1.0f - t) + 1.0f) + 1.0f / 6.0f;
  }
  if (x < 2.0f) {
    const float t = 2.0f - x;
    return t * t * t / 6.0f;
  }
  return 0.0f;
}

// Keys' cubic convolution family on [−1, 1] (its [−2, 2] scaled by 2), parameter a:
// (a+2)|x|³ − (a+3)x² + 1 inside 1, a(|x|³ − 5x² + 8|x| − 4) beyond. cubic a = 0, keys −½,
// simon −¾, rifman −1.
float Cubic(float x, float a) {
  x = std::fabs(x);
  if (x > 1.0f) return 0.0f;
  x *= 2.0f;
  if (x >= 1.0f) return a * (x * (x * (x - 5.0f) + 8.0f) - 4.0f);
  return x * x * ((a + 2.0f) * x - (a + 3.0f)) + 1.0f;
}

}  // namespace

std::span<const FilterInfo> ReconstructionFilters() {
  return kFilters;
}

std::span<const std::string_view> ReconstructionFilterNames() {
  return kNames;
}

const FilterInfo* FindReconstructionFilter(std::string_view name) {
  for (const FilterInfo& f : kFilters) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

bool ReconstructionFilter::Create(std::string_view name, float width, ReconstructionFilter* out,
                                  std::string* error) {
  const FilterInfo* info = FindReconstructionFilter(name);
  if (!info) {
    if (error) *error = "unknown reconstruction filter '" + std::string(name) + "'";
    return false;
  }
  ReconstructionFilter f;
  f.info_ = info;
  f.width_ = width > 0.0f ? width : info->recommendedWidth;
  const float w = f.width_;
  // The per-width constant of each OpenImageIO constructor.
  switch (info->shape) {
    case FilterShape::Box:
    case FilterShape::Disk:
      f.scale_ = w * 0.5f;
      break;  // half width (compared, or divided by)
    case FilterShape::Sinc:
      f.scale_ = w / 2.0f;
      break;  // radius
    case FilterShape::CatmullRom:
    case FilterShape::BSpline:
      f.scale_ = 4.0f / w;
      break;  // onto [−2, 2]
    case FilterShape::Lanczos3:
    case FilterShape::RadialLanczos3:
      f.scale_ = 6.0f / w;
      break;  // onto [−3, 3]
    default:
      f.scale_ = 2.0f / w;
      break;  // onto [−1, 1]
  }
  *out = f;
  return true;
}

float ReconstructionFilter::X(float x) const {
  switch (info_->shape) {
    case FilterShape::Box:
      return std::fabs(x) <= scale_ ? 1.0f : 0.0f;
    case FilterShape::Triangle:
      return Triangle(x * scale_);
    case FilterShape::Gaussian:
      return Gaussian(x * scale_, 2.0f);
    case FilterShape::SharpGaussian:
      return Gaussian(x * scale_, 4.0f);
    case FilterShape::CatmullRom:
      return CatmullRom(x * scale_);
    case FilterShape::BlackmanHarris:
      return BlackmanHarris(x * scale_);
    case FilterShape::Sinc:
      return Sinc(x, scale_);
    case FilterShape::Lanczos3:
      return Lanczos3(x * scale_);
    case FilterShape::Mitchell:
      return Mitchell(x * scale_);
    case FilterShape::BSpline:
      return BSpline(x * scale_);
    case FilterShape::Cubic:
      return Cubic(x * scale_, 0.0f);
    case FilterShape::Keys:
      return Cubic(x * scale_, -0.5f);
    case FilterShape::Simon:
      return Cubic(x * scale_, -0.75f);
    case FilterShape::Rifman:
      return Cubic(x * scale_, -1.0f);
    // Not separable: the value along the axis, as OpenImageIO's default xfilt.
    case FilterShape::RadialLanczos3:
    case FilterShape::Disk:
      return (*this)(x, 0.0f);
  }
  return 0.0f;
}

float ReconstructionFilter::operator()(float x, float y) const {
  switch (info_->shape) {
    // Radial Lanczos-3: lanczos3(|(x, y)|) with both offsets scaled onto [−3, 3].
    case FilterShape::RadialLanczos3: {
      x *= scale_;
      y *= scale_;
      return Lanczos3(std::sqrt(x * x + y * y));
    }
    // Disk: 1 strictly inside the circle of radius w/2.
    case FilterShape::Disk: {
      x /= scale_;
      y /= scale_;
      return (x * x + y * y) < 1.0f ? 1.0f : 0.0f;
    }
    default:
      return X(x) * X(y);
  }
}

}  // namespace patchlight
