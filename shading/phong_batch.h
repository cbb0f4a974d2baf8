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
//    here exp(n·ln x) from Highway's vector Exp and Log instead of std::pow. So a batch with no
//    power to take (ks = 0, no spot exponent) equals Shade bit for bit, and otherwise
//    |ShadeBatch − Shade| ≤ kShadeBatchPowError per unit of what multiplies the power
//    (see kPowRelativeErrorPerLog below and tests/phong_batch_test.cpp).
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

/// Relative error of the vector power against the exact x^n, per unit of |y| = |n·ln x|:
/// Highway's Log is within 4 ulp and the product n·ln x adds half an ulp, so y carries a
/// relative error of 4.5·2^-23 ≈ 5.4e-7, and e^y inherits it times |y|; Highway's Exp adds
/// 1 ulp (2^-23 ≈ 1.2e-7) of the result. So |pow − x^n| ≤ x^n·(5.4e-7·|y| + 1.2e-7).
inline constexpr double kPowRelativeErrorPerLog = 5.4e-7;
inline constexpr double kPowRelativeErrorExp = 1.2e-7;

/// Since x^n·|y| = e^-|y|·|y| ≤ 1/e for x ≤ 1, the power is within 0.37·5.4e-7 + 1.2e-7
/// < 3.2e-7 of x^n in absolute terms, and std::pow (within 1 ulp, ≤ 1.2e-7 at values ≤ 1) is
/// as close: the two powers differ by at most kShadeBatchPowError. A light's term multiplies
/// its power by f_att·s·Ii·ks·S (specular) or by f_att·Ii·(kd·C·L·N + ks·S·spec) (spot
/// exponent), so that is how far a colour moves, per light, per unit of those factors.
inline constexpr double kShadeBatchPowError = 4.4e-7;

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
/// each with hwy::SetSupportedTargetsForTest. The one dispatched to now, and a target's name.
std::vector<std::int64_t> PhongBatchTargets();
std::int64_t PhongBatchActiveTarget();
std::string PhongBatchTargetName(std::int64_t target);

}  // namespace detail
}  // namespace patchlight
