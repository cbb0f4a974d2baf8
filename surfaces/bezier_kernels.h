// patchlight — surfaces: batched structure-of-arrays evaluation of Bézier patches, one kernel
// per instruction set (AVX-512, AVX2, SSE4, SSSE3 and a portable 128-bit one for plain SSE2
// x86-64), chosen at run time by Google Highway for the CPU the program runs on.
//
// Principles:
//  - The kernels compute P, dPdu, dPdv and the unit normal of regular points with the same
//    IEEE operations, in the same order, as BezierPatch's general (scalar) path: no fused
//    multiply-add (the file is compiled with -ffp-contract=off), correctly rounded division
//    and square root. So every point they finish is bit for bit what the general path gives,
//    on every target.
//  - Points the kernels do not finish: a non-finite derivative, a degenerate Jacobian (the
//    normal comes from second derivatives, surfaces/normal.h) or a point on a cone apex's
//    edge. Their indices are returned; the caller evaluates them the general way.
//  - Double precision, but for the shading rows of bicubic polynomial nets: geometry is double by
//    convention, and the degeneracy rule's tolerance (1.5e-8 relative) is below float's
//    resolution. Per-sample lighting reads float rows (EvaluateBezierShadingRows), and float
//    evaluates them where the normal is well-conditioned, at twice the points per vector.
//  - Internal to surfaces/: BezierPatch::Evaluate is the public door. Thread-safe.
#pragma once

#include "surfaces/surface.h"

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace patchlight::detail {

// The kernels write SurfaceSample's four vectors as 12 consecutive doubles.
static_assert(offsetof(SurfaceSample, dPdu) == 3 * sizeof(double) &&
              offsetof(SurfaceSample, dPdv) == 6 * sizeof(double) &&
              offsetof(SurfaceSample, N) == 9 * sizeof(double));

/// A Bézier net as the kernels read it (a view into a BezierPatch).
struct BezierNetView {
  const glm::dvec4* hom = nullptr;  ///< (w·P, w), row-major, (degreeV+1)·(degreeU+1) entries
  int degreeU = 3;
  int degreeV = 3;
  bool rational = false;
  glm::dvec2 lengthScales{1.0};  ///< the normal rule's length scales along u and v
  std::array<bool, 4> apex{};    ///< cone apex per edge, QuadEdge order (v=0, u=1, v=1, u=0)
};

/// Points per call as the callers chunk them (their fallback index buffers have this size); the
/// kernels themselves take any n.
inline constexpr std::size_t kBezierKernelMaxBatch = 256;

/// Evaluates the points uv[0..n) of `net` (clamped into [0,1]², NaN to 0) into out[0..n) and
/// writes to `fallback` the indices of the points the general path must redo (see above);
/// returns how many. `fallback` has room for n indices.
std::size_t EvaluateBezierRegular(const BezierNetView& net, const glm::dvec2* uv, std::size_t n,
                                  SurfaceSample* out, std::uint32_t* fallback);

/// The float rule's tolerance (EvaluateBezierShadingRows): the float kernel finishes a point
/// only where |Su| and |Sv| exceed this fraction of the net's size M and the angle between
/// them has a sine above it.
inline constexpr float kFloatRowsTolerance = 1.0f / 64.0f;

/// The float rows' P lies within kFloatRowsPositionBound·M of the double path's, plus two float
/// roundings of |P| (the origin's and its addition). A priori: P is a sum of 16 terms whose
/// weights sum to 1, each coordinate at most M, so ~20 roundings of M, 1.2e-6·M, at worst; the
/// shift to the first control point is done in double.
inline constexpr double kFloatRowsPositionBound = 2e-6;
/// The float rows' N lies within this angle (rad) of the double path's on every net and point
/// the tests try (tests/bezier_kernels_test.cpp: the teapot's poles and collapsed edges, random
/// nets with collapsed edges, nets far from the origin, every target), where the largest error
/// measured is 5.0e-6 rad: the bound is 8 times that. It is not a worst case. A priori, Su's
/// error is up to ~20 roundings of its terms, whose weights' magnitudes sum to at most 6: 7e-6·M.
/// At the rule's limits (|Su|, |Sv| = M/64, sine 1/64) every rounding aligned the same way
/// would turn N by ~3e-2 rad. Roundings of independent terms do not align (their sum grows like
/// the square root of their number), which is why the measured errors sit far below that.
inline constexpr double kFloatRowsNormalBound = 4e-5;

/// What per-sample shading reads, P, N and normalDefined as float rows in the SampleRow layout
/// of PatchSet::EvaluateRows: rows[c·stride + k], k < n (stride ≥ n; nothing else is written).
/// kSampleDefined is 1 at every point; the caller redoes the `fallback` points and writes them.
///  - Rational and general-degree nets: EvaluateBezierRegular's values (double), each rounded
///    to float.
///  - Bicubic polynomial nets (the teapot's, regular subdivision faces'): evaluated in float,
///    the same operations in float lanes, twice as many per vector, over the net less its
///    first control point (so the rounding scales with the net's size M, its largest local
///    coordinate, not with its distance from the origin). Float finishes only the points whose
///    normal is well-conditioned: |Su|, |Sv| > kFloatRowsTolerance·M and the derivatives'
///    angle's sine above kFloatRowsTolerance; the double kernel takes the rest, bit for bit
///    as above, and hands back the degenerate ones. The bounds against the double path are
///    kFloatRowsPositionBound and kFloatRowsNormalBound (tests/bezier_kernels_test.cpp holds
///    every target to them). The lighting that reads the rows is float, and the per-sample
///    (u,v) are float micropolygon coordinates, whose own rounding moves the point by up to
///    6e-8 of the patch's parameter range.
std::size_t EvaluateBezierShadingRows(const BezierNetView& net, const glm::dvec2* uv, std::size_t n,
                                      float* rows, std::size_t stride, std::uint32_t* fallback);

/// The positions alone of the points uv[0..n) (clamped as above) into out[0..n): the same sums
/// as EvaluateBezierRegular's P, so the same bits, at every point (nothing is handed back: a
/// degenerate Jacobian matters to the normal only), but for the sign of a zero coordinate at
/// the points EvaluateBezierRegular hands back, whose P the general path computes (the rational
/// sphere's pole at v = −0.0: +0 here, −0 there). What dicing needs, at a third of the work.
void EvaluateBezierPositions(const BezierNetView& net, const glm::dvec2* uv, std::size_t n,
                             glm::dvec3* out);

/// The Highway targets (HWY_AVX3, HWY_AVX2, ...) this build has kernels for and this CPU runs,
/// best first. Tests and benchmarks force each with ForceVectorTargetsForTest
/// (surfaces/vector_targets.h).
std::vector<std::int64_t> BezierKernelTargets();
/// The target EvaluateBezierRegular dispatches to now, and its name ("AVX3", "AVX2", ...).
std::int64_t BezierKernelActiveTarget();
std::string BezierKernelTargetName(std::int64_t target);

}  // namespace patchlight::detail
