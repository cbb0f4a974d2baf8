// patchlight — shading: the Phong model of phong.h over a batch of points in
// structure-of-arrays form, compiled once per instruction set by Google Highway (AVX-512,
// AVX2, SSE4, SSSE3, a portable 128-bit one) and chosen at run time, as the Bézier kernels are.
//
// Principles:
//  - Float, as the scalar Shade: colours end in 8- or 16-bit codes or half floats, whose steps
//    (1/255, 1/65535, 2^-11 relative) are far above float's rounding (2^-24 relative).
//  - Every operation repeats the scalar Shade's, in the same order, without fused multiply-adds
//    (the file is compiled with -ffp-contract=off, as is phong.cpp) and with correctly rounded
//    division and square root. The one difference is the power x^n (specular, spot exponent):
//    here patchlight's own 2^(n·log2 x) (phong_batch.cpp) instead of std::pow. So a batch with
//    no power to take (ks = 0, no spot exponent) equals Shade bit for bit, and otherwise
//    |ShadeBatch − Shade| ≤ kShadeBatchPowError per unit of what multiplies the power
//    (see kPowRelativeErrorPerLog below and tests/phong_batch_test.cpp).
//  - The same bits on every CPU: the power, like the rest, is made of multiplies, adds,
//    subtractions, divisions, square roots, comparisons and bit operations only, each correctly
//    rounded or exact on every target (no fused multiply-add, no Highway contrib math), so a
//    render farm of mixed machines shades alike, as the film and Bézier kernels do.
//  - Materials or lights the vector power does not cover (n or a spot exponent negative,
//    infinite or NaN, which the scene reader and the command line reject anyway) are shaded by
//    the scalar Shade, point by point: the result is always Shade's within the bound.
//  - Pure and thread-safe; no allocation.
#pragma once

#include "shading/phong.h"

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace patchlight {

/// A light closer than this to the shaded point has no defined direction L; it contributes
/// nothing rather than a NaN from normalizing a zero vector (Shade and ShadeBatch alike).
inline constexpr float kMinLightDistance = 1e-12f;

/// Rows of a batch: point k's coordinate c is points[c·stride + k].
enum ShadingRow : int { kRowPx, kRowPy, kRowPz, kRowNx, kRowNy, kRowNz, kRowVx, kRowVy, kRowVz };
inline constexpr int kShadingRows = 9;

/// Relative error of the vector power against the exact x^n, per unit of |n·ln x|, for a
/// result in float's normal range. With u = 2^-24 (half an ulp, relative) and the steps of
/// phong_batch.cpp's Pow:
///  - t = (m−1)/(m+1): m−1 is exact, m+1 and the quotient round: 2u.
///  - s = (2/ln 2)·(1 + t²/3 + t⁴/5 + t⁶/7 + t⁸/9) by Horner: 2/ln 2 rounds by 0.23u; the terms
///    after it are ≤ 1% of s (|t| ≤ 0.1716), so their ~8u weigh 0.08u; the last add rounds by
///    at most 0.69u (s ≥ 2.885, half an ulp 2^-23); the series' remainder is 0.03u: 1.04u.
///  - log2 m = t·s rounds once more: 4.04u. log2 x = e + log2 m: for e = 0 it is exact; else
///    |log2 m| ≤ ½ ≤ |log2 x|, so the error stays 4.04u of log2 x, and the add rounds: 5.04u.
///  - y = n·log2 x rounds: 6.04u. An error δ·|y| in y scales 2^y by 2^(δ·|y|) ≈ 1 + δ·|n·ln x|
///    (|n·ln x| ≤ 104 for a result above 2^-150, so the second order is below 1e-9 of it).
/// Hence 6.04u = 3.6e-7, rounded up to 3.7e-7.
inline constexpr double kPowRelativeErrorPerLog = 3.7e-7;
/// The relative error of 2^y given y, split as y = k + f, k = round(y), |f| ≤ ½ exactly:
/// 2^f = 1 + f·S with S = ln 2 + f·(ln²2/2 + …) (Taylor, to f⁷): S ∈ [0.586, 0.828] carries
/// 1.58u (the inner part, ≤ 0.134 with 3u, and the add's half ulp u/2); f·S adds u; the last
/// add rounds by u/2 below 1 (u above). Worst at f = −½: (2.58u·0.293 + u/2)/0.707 = 1.78u, at
/// f = ½: 1.46u; the Taylor remainder adds 0.17u: 1.95u = 1.16e-7. Multiplying by 2^k is exact
/// in the normal range; a result below it rounds once more, by at most 2^-150 absolute.
inline constexpr double kPowRelativeErrorExp = 1.2e-7;

/// For x ≤ 1, x^n = e^-Y with Y = |n·ln x|, so the power is within e^-Y·(a·Y + b) of x^n
/// (a, b the two errors above), whose maximum over Y ≥ 0 is a·e^-(1 − b/a) = 1.88e-7 (at
/// Y = 0.68). std::pow (within 1 ulp, ≤ 1.2e-7 at values ≤ 1) is as close: the two powers
/// differ by at most 3.08e-7 < kShadeBatchPowError. A light's term multiplies its power by
/// f_att·s·Ii·ks·S (specular) or by f_att·Ii·(kd·C·L·N + ks·S·spec) (spot exponent), so that is
/// how far a colour moves, per light, per unit of those factors.
inline constexpr double kShadeBatchPowError = 3.1e-7;

/// Shades points[0..count) (rows above) with the model of Shade(ShadingPoint, m, lights,
/// ambient): colour channel c of point k goes to rgb[c·rgbStride + k]. N and V must be unit
/// vectors, N already facing the viewer, as for Shade. Within the bound above of Shade.
void ShadeBatch(const float* points, std::size_t stride, std::size_t count, const Material& m,
                std::span<const PreparedLight> lights, glm::vec3 ambient, float* rgb,
                std::size_t rgbStride);

namespace detail {

/// The vector power alone, for its test: out[k] = x[k]^n for x[k] ≥ 0 and finite n ≥ 0
/// (0^0 = 1, as std::pow), with the error bound above.
void PowBatch(const float* x, std::size_t count, float n, float* out);

/// The Highway targets this build has kernels for and this CPU runs, best first; tests force
/// each with ForceVectorTargetsForTest (surfaces/vector_targets.h). The one dispatched to now, and
/// a target's name.
std::vector<std::int64_t> PhongBatchTargets();
std::int64_t PhongBatchActiveTarget();
std::string PhongBatchTargetName(std::int64_t target);

}  // namespace detail
}  // namespace patchlight
