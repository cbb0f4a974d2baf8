// patchlight — surfaces: tensor-product Bézier patches of any degree, plain or rational.
//
// Principles:
//  - Degree degreeU × degreeV, 1 ≤ each ≤ kMaxBezierDegree. Control points P[i][j] are stored
//    row-major: i = row (0..degreeV, the v direction, slow index in a .bpt file), j = column
//    (0..degreeU, the u direction, fast index). dPdu differentiates along a row.
//  - A rational patch has one positive weight per control point; points are Cartesian (not
//    premultiplied). All exact operations (de Casteljau, degree elevation, splitting) work in
//    homogeneous coordinates (w·x, w·y, w·z, w), so they are exact for rational patches too.
//  - Derivatives are analytic: Bernstein derivatives, and the quotient rule for rational
//    patches (first and second order). Normals follow surfaces/normal.h, with the patch's
//    extents along u and v as length scales (LengthScales); along a collapsed
//    boundary edge whose limit normals fan out (a cone apex) normalDefined is false.
//  - Orientation is N = dPdu × dPdv, whatever that means for the model (teapot: outward).
//  - Immutable after construction; Evaluate is const and thread-safe.
#pragma once

#include "surfaces/surface.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <array>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace patchlight {

namespace detail {
struct BezierNetView;  // surfaces/bezier_kernels.h
}  // namespace detail

/// Highest degree per direction (the .bpt format's limit, and the size of the basis buffers).
inline constexpr int kMaxBezierDegree = 15;

/// The four boundary edges of a quad patch, named by the parameter that is constant on them.
enum class QuadEdge { V0 = 0, U1 = 1, V1 = 2, U0 = 3 };

/// One tensor-product Bézier patch.
class BezierPatch {
 public:
  /// `points` has (degreeV+1)·(degreeU+1) entries, row-major (index i·(degreeU+1) + j);
  /// `weights` is empty (polynomial) or the same size with every weight > 0 (rational).
  /// Invalid arguments are invariant violations (checked, abort); readers validate user input.
  BezierPatch(int degreeU, int degreeV, std::vector<glm::dvec3> points,
              std::vector<double> weights = {});

  /// Degree in u (along a row: DegreeU()+1 points per row).
  int DegreeU() const { return degreeU_; }
  /// Degree in v (DegreeV()+1 rows).
  int DegreeV() const { return degreeV_; }
  /// True if the patch has weights (a rational patch).
  bool IsRational() const { return !weights_.empty(); }
  /// Control point P[i][j] (i = row, v direction; j = column, u direction).
  const glm::dvec3& Point(int i, int j) const { return points_[i * (degreeU_ + 1) + j]; }
  /// Weight of P[i][j]; 1 for a polynomial patch.
  double Weight(int i, int j) const {
    return weights_.empty() ? 1.0 : weights_[i * (degreeU_ + 1) + j];
  }
  /// All control points, row-major (index i·(DegreeU()+1) + j).
  const std::vector<glm::dvec3>& Points() const { return points_; }
  /// All weights in the same order; empty for a polynomial patch.
  const std::vector<double>& Weights() const { return weights_; }

  /// Bounds of the control net (the patch lies in its convex hull, weights being positive).
  const Bounds3& ControlBounds() const { return bounds_; }
  /// The patch's length scale for relative tolerances: the control-net diagonal (1 if zero).
  double LengthScale() const { return lengthScale_; }
  /// The patch's geometric extents along u and along v: the largest diagonal of one row's
  /// (resp. one column's) control points (LengthScale() where that is zero), and never below
  /// the coordinates' rounding over kDegenerateTolerance (≈ 1e-6 of the largest). The degeneracy
  /// rule measures dPdu and dPdv against these, so it does not depend on how wide the patch is
  /// in its parent's parameters (a sliver split off a patch is judged like the patch).
  glm::dvec2 LengthScales() const { return lengthScales_; }
  /// True when the boundary edge's control points all coincide (a pole or an apex).
  bool EdgeCollapsed(QuadEdge e) const { return collapsed_[static_cast<int>(e)]; }
  /// True when the edge is collapsed and its limit normals disagree (a cone apex): points on
  /// that edge evaluate with normalDefined = false.
  bool EdgeIsApex(QuadEdge e) const { return apex_[static_cast<int>(e)]; }

  /// Evaluates P, dPdu, dPdv and N at every uv[k] (clamped into [0,1]²; NaN maps to 0).
  /// `second`, if not empty, has uv.size() entries and receives Suu, Suv, Svv.
  /// Without `second` the batch goes through the vector kernels (surfaces/bezier_kernels.h),
  /// whose results are bit for bit those of EvaluateOne, on every instruction set.
  void Evaluate(std::span<const glm::dvec2> uv, std::span<SurfaceSample> out,
                std::span<SecondDerivatives> second = {}) const;
  /// P, N and normalDefined as float rows, the layout of PatchSet::EvaluateRows: Evaluate's
  /// values rounded, but for a bicubic polynomial net, evaluated in float within the bounds of
  /// EvaluateBezierShadingRows (surfaces/bezier_kernels.h).
  void EvaluateRows(std::span<const glm::dvec2> uv, float* rows, std::size_t stride) const;
  /// Evaluate's P alone (the same bits but perhaps the sign of a zero: EvaluateBezierPositions).
  void EvaluatePositions(std::span<const glm::dvec2> uv, std::span<glm::dvec3> out) const;
  /// One point, with second derivatives.
  SurfaceSample EvaluateOne(glm::dvec2 uv, SecondDerivatives* second = nullptr) const;

  /// Position by repeated linear interpolation (de Casteljau) in homogeneous coordinates: an
  /// independent oracle for Evaluate.
  glm::dvec3 EvaluateDeCasteljau(glm::dvec2 uv) const;

  /// The same surface with degree raised by one in u (resp. v). Requires degree < max.
  BezierPatch ElevateU() const;
  BezierPatch ElevateV() const;

  /// Splits at u = t (resp. v = t), 0 < t < 1: first covers [0,t], second [t,1] in that
  /// parameter, each reparameterized to [0,1].
  std::pair<BezierPatch, BezierPatch> SplitU(double t) const;
  std::pair<BezierPatch, BezierPatch> SplitV(double t) const;

 private:
  BezierPatch(int degreeU, int degreeV, const std::vector<glm::dvec4>& homogeneous, bool rational);
  void Init();
  std::vector<glm::dvec4> Homogeneous() const;
  SurfaceSample EvaluateAt(glm::dvec2 uv, bool wantSecond, SecondDerivatives* second) const;
  void EvaluateBatched(std::span<const glm::dvec2> uv, std::span<SurfaceSample> out) const;
  /// The net as the vector kernels read it (surfaces/bezier_kernels.h).
  detail::BezierNetView NetView() const;

  int degreeU_ = 1;
  int degreeV_ = 1;
  std::vector<glm::dvec3> points_;
  std::vector<double> weights_;
  std::vector<glm::dvec4> hom_;  // (w·P, w), row-major, for evaluation
  Bounds3 bounds_;
  double lengthScale_ = 1.0;
  glm::dvec2 lengthScales_{1.0};
  std::array<bool, 4> collapsed_{};
  std::array<bool, 4> apex_{};
};

/// A list of Bézier patches: what the .bpt reader and the built-in models return.
class BezierPatchSet final : public PatchSet {
 public:
  /// An empty set; fill it with Add.
  BezierPatchSet() = default;
  /// A set of the given patches, in order (patch k is patches[k]).
  explicit BezierPatchSet(std::vector<BezierPatch> patches) : patches_(std::move(patches)) {}

  int NumPatches() const override { return static_cast<int>(patches_.size()); }
  PatchDomain Domain(int) const override { return PatchDomain::Quad; }
  void Evaluate(int patch, std::span<const glm::dvec2> uv, std::span<SurfaceSample> out,
                std::span<SecondDerivatives> second = {}) const override;
  void EvaluateRows(int patch, std::span<const glm::dvec2> uv, float* rows,
                    std::size_t stride) const override;
  void EvaluatePositions(int patch, std::span<const glm::dvec2> uv,
                         std::span<glm::dvec3> out) const override;
  Bounds3 PatchBounds(int patch) const override;

  /// Patch `patch` (0 ≤ patch < NumPatches()).
  const BezierPatch& Patch(int patch) const { return patches_[patch]; }
  /// Every patch, in index order.
  const std::vector<BezierPatch>& Patches() const { return patches_; }
  /// Appends a patch; it gets index NumPatches()−1. Not thread-safe against Evaluate.
  void Add(BezierPatch p) { patches_.push_back(std::move(p)); }

  /// True if any patch is rational.
  bool AnyRational() const;
  /// "bicubic", "biquadratic", "degree 2×1", or "mixed degrees (2×1, 3×3)".
  std::string DegreeSummary() const;
  /// For `patchlight info`: e.g. "32 patches, bicubic, polynomial" or
  /// "8 patches, biquadratic, rational".
  std::string Describe() const;

 private:
  std::vector<BezierPatch> patches_;
};

}  // namespace patchlight
