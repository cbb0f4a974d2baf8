// patchlight — render: the reconstruction filters the film may tabulate.
//
// Principles:
// - The family, names, aliases, recommended widths and formulas are OpenImageIO 2.4's
//   Filter2D family (src/libutil/filter.cpp), re-implemented here so that the film does not
//   load OpenImageIO. Every value is computed with the same float operations in the same order
//   (including OpenImageIO's polynomial fast_exp for the Gaussians), so a filter table, and so
//   an image, is the same as with OpenImageIO's own filter objects.
// - (x, y) are offsets in pixels from the filter's centre; a filter of width w is non-zero
//   within w/2 of it (the disk within a circle of radius w/2). Weights are not normalized.
// - Filters are square (the same width along x and y), small values with no virtual calls and
//   no shared state: safe to copy and to evaluate from any number of threads.
// - Errors: an unknown name gives false and the one line "unknown reconstruction filter 'NAME'".
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace patchlight {

/// The formula of a filter (aliases share one).
enum class FilterShape : uint8_t {
  Box,
  Triangle,
  Gaussian,
  SharpGaussian,
  CatmullRom,
  BlackmanHarris,
  Sinc,
  Lanczos3,
  RadialLanczos3,
  Mitchell,
  BSpline,
  Disk,
  Cubic,
  Keys,
  Simon,
  Rifman,
};

/// One name a render may give for its reconstruction filter.
struct FilterInfo {
  std::string_view name;       ///< as given, alias included ("catrom")
  std::string_view canonical;  ///< the filter's own name ("catmull-rom")
  float recommendedWidth;      ///< pixels: the width used when a render gives none
  bool separable;              ///< value(x, y) = X(x)·Y(y)
  FilterShape shape;           ///< the formula
};

/// Every filter name, aliases included, in OpenImageIO's order: box, triangle, gaussian,
/// sharp-gaussian, catmull-rom, catrom, blackman-harris, sinc, lanczos3, lanczos,
/// nuke-lanczos6, radial-lanczos3, mitchell, bspline, b-spline, disk, cubic, keys, simon, rifman.
std::span<const FilterInfo> ReconstructionFilters();
/// The same names alone, in the same order (for option lists and messages).
std::span<const std::string_view> ReconstructionFilterNames();
/// The entry called `name` (exact, case-sensitive), or nullptr.
const FilterInfo* FindReconstructionFilter(std::string_view name);

/// A reconstruction filter of a given width, evaluated at offsets from its centre. Made by
/// Create (a default-constructed one has no formula and must not be evaluated).
class ReconstructionFilter {
 public:
  /// Filter `name` of width `width` pixels (≤ 0 or NaN: its recommended width). False with
  /// "unknown reconstruction filter 'NAME'" in *error for a name not in ReconstructionFilters().
  static bool Create(std::string_view name, float width, ReconstructionFilter* out,
                     std::string* error);

  /// The entry it was created from.
  const FilterInfo& Info() const { return *info_; }
  float Width() const { return width_; }
  bool Separable() const { return info_->separable; }
  /// The 2-D value at (x, y) pixels from the centre.
  float operator()(float x, float y) const;
  /// The 1-D factors (OpenImageIO's xfilt/yfilt): for a separable filter value(x, y) =
  /// X(x)·Y(y); for a non-separable one X(x) = value(x, 0) and Y(y) = value(0, y).
  float X(float x) const;
  float Y(float y) const { return X(y); }

 private:
  const FilterInfo* info_ = nullptr;
  float width_ = 0.0f;
  // Per-width constants, computed once as OpenImageIO's constructors do (e.g. 2/w, 4/w, w/2),
  // so each evaluation rounds exactly as OpenImageIO's does.
  float scale_ = 0.0f;
};

}  // namespace patchlight
