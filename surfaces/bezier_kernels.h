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
//  - Double precision throughout: geometry is double by convention, and the degeneracy rule's
//    tolerance (1.5e-8 relative) is below float's resolution.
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

/// EvaluateBezierRegular's P, N and normalDefined as rows, the SampleRow layout of
/// PatchSet::EvaluateRows: rows[c·stride + k], k < n (stride ≥ n; nothing else is written).
/// kSampleDefined is 1 at every point; the caller redoes the `fallback` points and writes them.
std::size_t EvaluateBezierRegularRows(const BezierNetView& net, const glm::dvec2* uv, std::size_t n,
                                      double* rows, std::size_t stride, std::uint32_t* fallback);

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
