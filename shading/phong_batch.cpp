// Batched Phong (see phong_batch.h), compiled once per Highway target (foreach_target.h
// re-includes this file with HWY_TARGET set to each instruction set) and dispatched at run time.
//
// Lanes are points. Each operation mirrors one of phong.cpp's LightTerm, Attenuation,
// PreparedSpotFactor and Smoothstep (and of glm::dot and glm::length), in the same order; a
// branch of the scalar code becomes a mask, and a lane the scalar code would leave early adds
// +0, as the scalar `result += vec3(0)` does. Per-light and per-material values are uniform
// over a batch, so their branches (light type, Blinn or Phong, ks = 0, exponent = 0) stay
// branches, taken once per block.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "shading/phong_batch.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "shading/phong_batch.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

HWY_BEFORE_NAMESPACE();
namespace patchlight::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<float>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;

// std::max(0.0f, x): x only where 0 < x (so NaN and −0 give +0, as std::max does).
HWY_INLINE V MaxZero(D d, V x) {
  const V zero = hn::Zero(d);
  return hn::IfThenElse(hn::Lt(zero, x), x, zero);
}

// glm::dot of two vec3: (x·x' + y·y') + z·z'.
HWY_INLINE V Dot(V ax, V ay, V az, V bx, V by, V bz) {
  return hn::Add(hn::Add(hn::Mul(ax, bx), hn::Mul(ay, by)), hn::Mul(az, bz));
}

// patchlight's float power (error: phong_batch.h). Only multiplies, adds, subtractions,
// comparisons, selections and integer operations on the bits, each rounding (or exact) the
// same way on every target: no fused multiply-add (nor Highway's contrib Exp and Log, which
// fuse their multiply-adds on AVX2 and AVX-512 only), so x^n is the same bits on every CPU.
//
// log2: x = 2^e·m with m in [√½, √2) (a subnormal x is first scaled by 2^24, exactly),
// log2 m = (2/ln 2)·atanh t = (2/ln 2)·(t + t³/3 + t⁵/5 + t⁷/7 + t⁹/9) with t = (m−1)/(m+1),
// |t| ≤ 0.1716 (the series' next term is 2e-9 of the sum); m−1 is exact (Sterbenz).
// exp2: y = n·log2 x, clamped to [−250, 250] (beyond, the power is 0 or +∞ anyway), is
// k + f with k = round(y) and |f| ≤ ½ exactly (k from adding and subtracting 1.5·2^23), and
// 2^f = Σ_{i≤7} (f·ln 2)^i / i! (the remainder is 1e-8 of it). 2^k goes in through the
// exponent bits in two exact factors 2^⌊k/2⌋·2^(k−⌊k/2⌋), each a normal float, so a result
// below the normal range rounds once into the subnormals (to +0 below 2^-150), as std::pow's.
namespace pow_constants {
constexpr double kLn2 = std::numbers::ln2;
// (2/ln 2)/(2i+1), i = 0..4.
constexpr float kLog[5] = {float(2.0 / kLn2), float(2.0 / (3.0 * kLn2)), float(2.0 / (5.0 * kLn2)),
                           float(2.0 / (7.0 * kLn2)), float(2.0 / (9.0 * kLn2))};
// 2^f's Taylor coefficients ln2^i / i!, i = 1..7 (evaluated in double, rounded once to float).
constexpr float Exp2Coefficient(int i) {
  double c = 1.0;
  for (int j = 1; j <= i; ++j) c = c * kLn2 / j;
  return float(c);
}
constexpr float kExp[7] = {Exp2Coefficient(1), Exp2Coefficient(2), Exp2Coefficient(3),
                           Exp2Coefficient(4), Exp2Coefficient(5), Exp2Coefficient(6),
                           Exp2Coefficient(7)};
constexpr std::int32_t kSqrtHalfBits = 0x3f3504f3;  // the float nearest √½, just below it
constexpr float kRoundMagic = 12582912.0f;          // 1.5·2^23: y + it has k in its low bits
constexpr std::int32_t kRoundMagicBits = 0x4b400000;
}  // namespace pow_constants

// log2 x for finite x > 0 (other lanes: some finite or NaN value, discarded by Pow).
HWY_INLINE V Log2(D d, V x) {
  namespace c = pow_constants;
  const hn::RebindToSigned<D> di;
  const M tiny = hn::Lt(x, hn::Set(d, std::numeric_limits<float>::min()));
  x = hn::IfThenElse(tiny, hn::Mul(x, hn::Set(d, 16777216.0f)), x);  // ·2^24, exact
  const auto bits = hn::BitCast(di, x);
  const auto e = hn::ShiftRight<23>(hn::Sub(bits, hn::Set(di, c::kSqrtHalfBits)));
  const V m = hn::BitCast(d, hn::Sub(bits, hn::ShiftLeft<23>(e)));
  const V one = hn::Set(d, 1.0f);
  const V t = hn::Div(hn::Sub(m, one), hn::Add(m, one));
  const V t2 = hn::Mul(t, t);
  V s = hn::Set(d, c::kLog[4]);
  for (int i = 3; i >= 0; --i) s = hn::Add(hn::Set(d, c::kLog[i]), hn::Mul(t2, s));
  const V ef = hn::Sub(hn::ConvertTo(d, e), hn::IfThenElseZero(tiny, hn::Set(d, 24.0f)));
  return hn::Add(ef, hn::Mul(t, s));
}

// 2^y for finite y (+0 below −150, +∞ above 128).
HWY_INLINE V Exp2(D d, V y) {
  namespace c = pow_constants;
  const hn::RebindToSigned<D> di;
  y = hn::Min(hn::Max(y, hn::Set(d, -250.0f)), hn::Set(d, 250.0f));
  const V shifted = hn::Add(y, hn::Set(d, c::kRoundMagic));  // rounds y to an integer
  const V k = hn::Sub(shifted, hn::Set(d, c::kRoundMagic));
  const V f = hn::Sub(y, k);
  V p = hn::Set(d, c::kExp[6]);
  for (int i = 5; i >= 0; --i) p = hn::Add(hn::Set(d, c::kExp[i]), hn::Mul(f, p));
  p = hn::Add(hn::Set(d, 1.0f), hn::Mul(f, p));
  const auto ki = hn::Sub(hn::BitCast(di, shifted), hn::Set(di, c::kRoundMagicBits));
  const auto k1 = hn::ShiftRight<1>(ki);  // ⌊k/2⌋
  const auto k2 = hn::Sub(ki, k1);
  const auto bias = hn::Set(di, 127);
  const V s1 = hn::BitCast(d, hn::ShiftLeft<23>(hn::Add(k1, bias)));
  const V s2 = hn::BitCast(d, hn::ShiftLeft<23>(hn::Add(k2, bias)));
  return hn::Mul(hn::Mul(p, s1), s2);
}

// x^n for x ≥ 0 and finite n ≥ 0, as 2^(n·log2 x). Where x ≤ 0 (or NaN) the result is 0, or 1
// for n = 0 (std::pow(0, 0) = 1); log2 of those lanes is computed and discarded.
HWY_INLINE V Pow(D d, V x, V n) {
  const V zero = hn::Zero(d);
  const V y = Exp2(d, hn::Mul(n, Log2(d, x)));
  const V atZero = hn::IfThenElseZero(hn::Eq(n, zero), hn::Set(d, 1.0f));
  return hn::IfThenElse(hn::Lt(zero, x), y, atZero);
}

// phong.cpp's Smoothstep(e0, e1, x): 0 at or below e0, 1 at or above e1 (e0 first, so e0 == e1
// is a hard step), t²·(3 − 2t) between.
HWY_INLINE V Smoothstep(D d, float e0, float e1, V x) {
  const V ve0 = hn::Set(d, e0), ve1 = hn::Set(d, e1);
  const V t = hn::Div(hn::Sub(x, ve0), hn::Set(d, e1 - e0));
  const V s = hn::Mul(hn::Mul(t, t), hn::Sub(hn::Set(d, 3.0f), hn::Mul(hn::Set(d, 2.0f), t)));
  const V high = hn::IfThenElse(hn::Ge(x, ve1), hn::Set(d, 1.0f), s);
  return hn::IfThenElse(hn::Le(x, ve0), hn::Zero(d), high);
}

// The material's per-batch constants, as Shade forms them: ka·C⊙Ia, kd·C, ks·S.
struct MaterialTerms {
  glm::vec3 base, diffuse, specular;
  float ks, n;
  bool blinn;
};

struct Point {
  V px, py, pz, nx, ny, nz, vx, vy, vz;
};

// LightTerm for one light over the block's lanes, added to (r, g, b).
HWY_INLINE void AddLight(D d, const PreparedLight& light, const MaterialTerms& t, const Point& p,
                         V& r, V& g, V& b) {
  const V zero = hn::Zero(d);
  V lx, ly, lz;
  V scale = hn::Set(d, 1.0f);
  M live = hn::Eq(zero, zero);
  if (light.type == LightType::Directional) {
    lx = hn::Neg(hn::Set(d, light.axis.x));
    ly = hn::Neg(hn::Set(d, light.axis.y));
    lz = hn::Neg(hn::Set(d, light.axis.z));
  } else {
    const V tx = hn::Sub(hn::Set(d, light.position.x), p.px);
    const V ty = hn::Sub(hn::Set(d, light.position.y), p.py);
    const V tz = hn::Sub(hn::Set(d, light.position.z), p.pz);
    const V q = hn::Sqrt(Dot(tx, ty, tz, tx, ty, tz));
    live = hn::Lt(hn::Set(d, kMinLightDistance), q);
    lx = hn::Div(tx, q);
    ly = hn::Div(ty, q);
    lz = hn::Div(tz, q);
    // Attenuation: a + q·(b + q·c), raised to the minimum where smaller or NaN.
    const V minDenom = hn::Set(d, kMinAttenuationDenominator);
    V denom = hn::Add(hn::Set(d, light.attenuation.x),
                      hn::Mul(q, hn::Add(hn::Set(d, light.attenuation.y),
                                         hn::Mul(q, hn::Set(d, light.attenuation.z)))));
    denom = hn::IfThenElse(hn::Ge(denom, minDenom), denom, minDenom);
    scale = hn::Div(hn::Set(d, 1.0f), denom);
    if (light.type == LightType::Spot) {
      // cosθ = (−L)·axis; the spot factor multiplies the power in only where edge > 0.
      const V cosTheta = Dot(hn::Neg(lx), hn::Neg(ly), hn::Neg(lz), hn::Set(d, light.axis.x),
                             hn::Set(d, light.axis.y), hn::Set(d, light.axis.z));
      V edge = Smoothstep(d, light.cosOuter, light.cosInner, cosTheta);
      // The power only where some lane is inside the cone (elsewhere edge ≤ 0 stays).
      if (light.exponent != 0.0f && !hn::AllTrue(d, hn::Le(edge, zero))) {
        const V powered = hn::Mul(edge, Pow(d, MaxZero(d, cosTheta), hn::Set(d, light.exponent)));
        edge = hn::IfThenElse(hn::Le(edge, zero), edge, powered);
      }
      scale = hn::Mul(scale, edge);
      live = hn::AndNot(hn::Le(scale, zero), live);
    }
  }
  const V LdotN = Dot(lx, ly, lz, p.nx, p.ny, p.nz);
  live = hn::And(live, hn::Lt(zero, LdotN));

  V spec = zero;
  // A block that this light leaves wholly dark (behind the surface, outside the cone) skips
  // the power: its lanes add +0 whatever spec is.
  if (t.ks != 0.0f && !hn::AllFalse(d, live)) {
    const V n = hn::Set(d, t.n);
    if (!t.blinn) {
      // R = (2·L·N)·N − L; spec = max(0, R·V)^n.
      const V s = hn::Mul(hn::Set(d, 2.0f), LdotN);
      const V rx = hn::Sub(hn::Mul(s, p.nx), lx);
      const V ry = hn::Sub(hn::Mul(s, p.ny), ly);
      const V rz = hn::Sub(hn::Mul(s, p.nz), lz);
      const V rv = Dot(rx, ry, rz, p.vx, p.vy, p.vz);
      // Where R·V ≤ 0 the power is 0^n = 0 (unless n = 0): skip it if no lit lane has R·V > 0.
      if (t.n == 0.0f || !hn::AllFalse(d, hn::And(live, hn::Lt(zero, rv))))
        spec = Pow(d, MaxZero(d, rv), n);
    } else {
      // H = L + V; spec = max(0, N·H / |H|)^n where |H| > 0.
      const V hx = hn::Add(lx, p.vx), hy = hn::Add(ly, p.vy), hz = hn::Add(lz, p.vz);
      const V hLength = hn::Sqrt(Dot(hx, hy, hz, hx, hy, hz));
      const V cosH = hn::Div(Dot(p.nx, p.ny, p.nz, hx, hy, hz), hLength);
      spec = hn::IfThenElseZero(hn::Lt(zero, hLength), Pow(d, MaxZero(d, cosH), n));
    }
  }
  // (f_att·s·Ii) ⊙ (kd·C·(L·N) + ks·S·spec), as glm groups it.
  auto term = [&](float intensity, float diffuse, float specular) {
    const V lit = hn::Add(hn::Mul(hn::Set(d, diffuse), LdotN), hn::Mul(hn::Set(d, specular), spec));
    return hn::IfThenElseZero(live, hn::Mul(hn::Mul(scale, hn::Set(d, intensity)), lit));
  };
  r = hn::Add(r, term(light.intensity.x, t.diffuse.x, t.specular.x));
  g = hn::Add(g, term(light.intensity.y, t.diffuse.y, t.specular.y));
  b = hn::Add(b, term(light.intensity.z, t.diffuse.z, t.specular.z));
}

HWY_INLINE void ShadeBlock(D d, const float* in, size_t stride, const MaterialTerms& t,
                           const PreparedLight* lights, size_t numLights, float* out,
                           size_t outStride) {
  auto row = [&](int c) { return hn::LoadU(d, in + size_t(c) * stride); };
  const Point p{row(kRowPx), row(kRowPy), row(kRowPz), row(kRowNx), row(kRowNy),
                row(kRowNz), row(kRowVx), row(kRowVy), row(kRowVz)};
  V r = hn::Set(d, t.base.x), g = hn::Set(d, t.base.y), b = hn::Set(d, t.base.z);
  for (size_t i = 0; i < numLights; ++i) AddLight(d, lights[i], t, p, r, g, b);
  hn::StoreU(r, d, out);
  hn::StoreU(g, d, out + outStride);
  hn::StoreU(b, d, out + 2 * outStride);
}

void ShadeBatchImpl(const float* points, size_t stride, size_t count, const Material& m,
                    const PreparedLight* lights, size_t numLights, glm::vec3 ambient, float* rgb,
                    size_t rgbStride) {
  const D d;
  const size_t L = hn::Lanes(d);
  const MaterialTerms t{.base = m.ka * m.color * ambient,
                        .diffuse = m.kd * m.color,
                        .specular = m.ks * m.specularColor,
                        .ks = m.ks,
                        .n = m.n,
                        .blinn = m.specular == SpecularModel::Blinn};
  size_t k = 0;
  for (; k + L <= count; k += L)
    ShadeBlock(d, points + k, stride, t, lights, numLights, rgb + k, rgbStride);
  if (k == count) return;
  // The last partial block, padded with a point at the origin facing +z, seen from +z.
  constexpr size_t kMax = hn::MaxLanes(D());
  HWY_ALIGN float pad[kShadingRows * kMax];
  HWY_ALIGN float res[3 * kMax];
  for (int c = 0; c < kShadingRows; ++c)
    for (size_t l = 0; l < L; ++l)
      pad[size_t(c) * L + l] = k + l < count                  ? points[size_t(c) * stride + k + l]
                               : (c == kRowNz || c == kRowVz) ? 1.0f
                                                              : 0.0f;
  ShadeBlock(d, pad, L, t, lights, numLights, res, L);
  for (int c = 0; c < 3; ++c)
    for (size_t l = 0; k + l < count; ++l)
      rgb[size_t(c) * rgbStride + k + l] = res[size_t(c) * L + l];
}

void PowImpl(const float* x, size_t count, float n, float* out) {
  const D d;
  const size_t L = hn::Lanes(d);
  const V vn = hn::Set(d, n);
  size_t k = 0;
  for (; k + L <= count; k += L) hn::StoreU(Pow(d, hn::LoadU(d, x + k), vn), d, out + k);
  if (k == count) return;
  HWY_ALIGN float pad[hn::MaxLanes(D())];
  for (size_t l = 0; l < L; ++l) pad[l] = k + l < count ? x[k + l] : 1.0f;
  hn::Store(Pow(d, hn::Load(d, pad), vn), d, pad);
  for (size_t l = 0; k + l < count; ++l) out[k + l] = pad[l];
}

std::int64_t PhongBatchTarget() {
  return HWY_TARGET;
}

}  // namespace HWY_NAMESPACE
}  // namespace patchlight::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace patchlight {
namespace detail {

HWY_EXPORT(ShadeBatchImpl);
HWY_EXPORT(PowImpl);
HWY_EXPORT(PhongBatchTarget);

namespace {

void ShadeBatchVector(const float* points, std::size_t stride, std::size_t count, const Material& m,
                      std::span<const PreparedLight> lights, glm::vec3 ambient, float* rgb,
                      std::size_t rgbStride) {
  HWY_DYNAMIC_DISPATCH(ShadeBatchImpl)
  (points, stride, count, m, lights.data(), lights.size(), ambient, rgb, rgbStride);
}

}  // namespace

void PowBatch(const float* x, std::size_t count, float n, float* out) {
  HWY_DYNAMIC_DISPATCH(PowImpl)(x, count, n, out);
}

std::vector<std::int64_t> PhongBatchTargets() {
  return hwy::SupportedAndGeneratedTargets();
}

std::int64_t PhongBatchActiveTarget() {
  return HWY_DYNAMIC_DISPATCH(PhongBatchTarget)();
}

std::string PhongBatchTargetName(std::int64_t target) {
  return hwy::TargetName(target);
}

}  // namespace detail

namespace {

// The exponents the vector power takes: finite and ≥ 0.
bool PowerCovered(float exponent) {
  return std::isfinite(exponent) && exponent >= 0.0f;
}

}  // namespace

void ShadeBatch(const float* points, std::size_t stride, std::size_t count, const Material& m,
                std::span<const PreparedLight> lights, glm::vec3 ambient, float* rgb,
                std::size_t rgbStride) {
  bool covered = m.ks == 0.0f || PowerCovered(m.n);
  for (const PreparedLight& light : lights)
    if (light.type == LightType::Spot && light.exponent != 0.0f && !PowerCovered(light.exponent))
      covered = false;
  if (covered) {
    detail::ShadeBatchVector(points, stride, count, m, lights, ambient, rgb, rgbStride);
    return;
  }
  for (std::size_t k = 0; k < count; ++k) {
    auto at = [&](int c) { return points[std::size_t(c) * stride + k]; };
    const ShadingPoint p{{at(kRowPx), at(kRowPy), at(kRowPz)},
                         {at(kRowNx), at(kRowNy), at(kRowNz)},
                         {at(kRowVx), at(kRowVy), at(kRowVz)}};
    const glm::vec3 c = Shade(p, m, lights, ambient);
    for (int i = 0; i < 3; ++i) rgb[std::size_t(i) * rgbStride + k] = c[i];
  }
}

}  // namespace patchlight
#endif  // HWY_ONCE
