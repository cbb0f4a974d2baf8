// Batched Bézier evaluation, compiled once per Highway target (foreach_target.h re-includes
// this file with HWY_TARGET set to each instruction set) and dispatched at run time.
//
// Lanes are points: each vector holds one coordinate of `Lanes` points, and every control
// point coordinate is broadcast. Each operation mirrors one scalar operation of
// BezierPatch::EvaluateAt (and of glm::cross, glm::dot, glm::normalize and IsDegenerate),
// in the same order, so a lane's result is the general path's result bit for bit. That is
// also why a − 0 and 0 − a are computed rather than folded: they decide the sign of zero
// results. Each sum starts from its first term, as the general path's do.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "surfaces/bezier_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "surfaces/bezier_kernels.h"
#include "surfaces/normal.h"

#include <algorithm>

HWY_BEFORE_NAMESPACE();
namespace patchlight::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;

// Largest order (degree + 1) per direction: kMaxBezierDegree + 1 of bezier_patch.h.
constexpr int kMaxOrder = 16;

// std::clamp(t, 0, 1) with NaN → 0 (BezierPatch's Clamp01), sign of zero included.
HWY_INLINE V Clamp01(D d, V t) {
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0);
  t = hn::IfThenElse(hn::IsNaN(t), zero, t);
  t = hn::IfThenElse(hn::Lt(t, zero), zero, t);
  return hn::IfThenElse(hn::Lt(one, t), one, t);
}

// Homogeneous sums A = Σ_i B_i(v)·Σ_j B_j(u)·H_ij, Au (B_j'), Av (B_i'), per coordinate.
struct Jet {
  V ax, ay, az, aw, ux, uy, uz, uw, vx, vy, vz, vw;
};

// The per-row sums r = Σ_j B_j(u)·H_ij and ru = Σ_j B_j'(u)·H_ij folded into the jet:
// a += B_i(v)·r, au += B_i(v)·ru, av += B_i'(v)·r; row 0 starts the sums.
template <bool kRational>
HWY_INLINE void FirstRow(V bv, V dv, V rx, V ry, V rz, V rw, V sx, V sy, V sz, V sw, Jet& j) {
  j.ax = hn::Mul(bv, rx), j.ay = hn::Mul(bv, ry), j.az = hn::Mul(bv, rz);
  j.ux = hn::Mul(bv, sx), j.uy = hn::Mul(bv, sy), j.uz = hn::Mul(bv, sz);
  j.vx = hn::Mul(dv, rx), j.vy = hn::Mul(dv, ry), j.vz = hn::Mul(dv, rz);
  j.aw = j.uw = j.vw = rw;
  if constexpr (kRational) j.aw = hn::Mul(bv, rw), j.uw = hn::Mul(bv, sw), j.vw = hn::Mul(dv, rw);
}

template <bool kRational>
HWY_INLINE void FoldRow(V bv, V dv, V rx, V ry, V rz, V rw, V sx, V sy, V sz, V sw, Jet& j) {
  j.ax = hn::Add(j.ax, hn::Mul(bv, rx));
  j.ay = hn::Add(j.ay, hn::Mul(bv, ry));
  j.az = hn::Add(j.az, hn::Mul(bv, rz));
  j.ux = hn::Add(j.ux, hn::Mul(bv, sx));
  j.uy = hn::Add(j.uy, hn::Mul(bv, sy));
  j.uz = hn::Add(j.uz, hn::Mul(bv, sz));
  j.vx = hn::Add(j.vx, hn::Mul(dv, rx));
  j.vy = hn::Add(j.vy, hn::Mul(dv, ry));
  j.vz = hn::Add(j.vz, hn::Mul(dv, rz));
  if constexpr (kRational) {
    j.aw = hn::Add(j.aw, hn::Mul(bv, rw));
    j.uw = hn::Add(j.uw, hn::Mul(bv, sw));
    j.vw = hn::Add(j.vw, hn::Mul(dv, rw));
  }
}

// One row of a net: r = Σ_j b_j·H_j and ru = Σ_j d_j·H_j, j = 0..n, with the basis at b[j·L]
// and d[j·L] (L lanes apart).
template <bool kRational>
HWY_INLINE void RowSums(D d, const glm::dvec4* row, int n, const double* b, const double* db, V& rx,
                        V& ry, V& rz, V& rw, V& sx, V& sy, V& sz, V& sw) {
  const size_t L = hn::Lanes(d);
  {
    const V b0 = hn::Load(d, b), d0 = hn::Load(d, db);
    const V hx = hn::Set(d, row[0].x), hy = hn::Set(d, row[0].y), hz = hn::Set(d, row[0].z);
    rx = hn::Mul(b0, hx), ry = hn::Mul(b0, hy), rz = hn::Mul(b0, hz);
    sx = hn::Mul(d0, hx), sy = hn::Mul(d0, hy), sz = hn::Mul(d0, hz);
    rw = sw = hn::Zero(d);
    if constexpr (kRational) {
      const V hw = hn::Set(d, row[0].w);
      rw = hn::Mul(b0, hw), sw = hn::Mul(d0, hw);
    }
  }
  for (int j = 1; j <= n; ++j) {
    const V bj = hn::Load(d, b + j * L), dj = hn::Load(d, db + j * L);
    const V hx = hn::Set(d, row[j].x), hy = hn::Set(d, row[j].y), hz = hn::Set(d, row[j].z);
    rx = hn::Add(rx, hn::Mul(bj, hx));
    ry = hn::Add(ry, hn::Mul(bj, hy));
    rz = hn::Add(rz, hn::Mul(bj, hz));
    sx = hn::Add(sx, hn::Mul(dj, hx));
    sy = hn::Add(sy, hn::Mul(dj, hy));
    sz = hn::Add(sz, hn::Mul(dj, hz));
    if constexpr (kRational) {
      const V hw = hn::Set(d, row[j].w);
      rw = hn::Add(rw, hn::Mul(bj, hw));
      sw = hn::Add(sw, hn::Mul(dj, hw));
    }
  }
}

// Bernstein basis of degree n at t and its derivative, into b[i·L] and db[i·L], i = 0..n:
// the triangular recurrence B^k_i = (1−t)·B^{k−1}_i + t·B^{k−1}_{i−1} of the general path, then
// B^n_i' = n·(B^{n−1}_{i−1} − B^{n−1}_i). The general path's "+ 0.0" at i = 0 and its
// "s·0 +" at i = k add a zero to a non-negative value, which changes no bit, so they are left
// out; the derivative's zero operands are kept (0 − x is +0 where −x would be −0).
HWY_INLINE void Bernstein(D d, int n, V t, double* b, double* db) {
  const size_t L = hn::Lanes(d);
  HWY_ALIGN double lower[kMaxOrder * hn::MaxLanes(D())];
  const V s = hn::Sub(hn::Set(d, 1.0), t);
  hn::Store(hn::Set(d, 1.0), d, b);
  for (int k = 1; k <= n; ++k) {
    if (k == n)
      for (int i = 0; i < k; ++i) hn::Store(hn::Load(d, b + i * L), d, lower + i * L);
    hn::Store(hn::Mul(t, hn::Load(d, b + (k - 1) * L)), d, b + k * L);
    for (int i = k - 1; i >= 1; --i) {
      const V cur = hn::Mul(s, hn::Load(d, b + i * L));
      hn::Store(hn::Add(cur, hn::Mul(t, hn::Load(d, b + (i - 1) * L))), d, b + i * L);
    }
    hn::Store(hn::Mul(s, hn::Load(d, b)), d, b);
  }
  const V zero = hn::Zero(d), nn = hn::Set(d, static_cast<double>(n));
  for (int i = 0; i <= n; ++i) {
    const V a = i >= 1 ? hn::Load(d, lower + (i - 1) * L) : zero;
    const V c = i <= n - 1 ? hn::Load(d, lower + i * L) : zero;
    hn::Store(hn::Mul(nn, hn::Sub(a, c)), d, db + i * L);
  }
}

// The cubic basis, Bernstein(3) in closed form with the recurrence's operations:
// B^2 = [s², s·t + t·s, t²], B^3_i = s·B^2_i + t·B^2_{i−1}, B^3_i' = 3·(B^2_{i−1} − B^2_i).
// (At degree 3 the recurrence computes s·t + t·s for B^2_1 and skips only zero terms.)
struct CubicBasis {
  V b0, b1, b2, b3, d0, d1, d2, d3;
};

HWY_INLINE CubicBasis Cubic(D d, V t) {
  const V s = hn::Sub(hn::Set(d, 1.0), t), zero = hn::Zero(d), three = hn::Set(d, 3.0);
  const V q0 = hn::Mul(s, s), q1 = hn::Add(hn::Mul(s, t), hn::Mul(t, s)), q2 = hn::Mul(t, t);
  return {hn::Mul(s, q0),
          hn::Add(hn::Mul(s, q1), hn::Mul(t, q0)),
          hn::Add(hn::Mul(s, q2), hn::Mul(t, q1)),
          hn::Mul(t, q2),
          hn::Mul(three, hn::Sub(zero, q0)),
          hn::Mul(three, hn::Sub(q0, q1)),
          hn::Mul(three, hn::Sub(q1, q2)),
          hn::Mul(three, hn::Sub(q2, zero))};
}

// One row of a bicubic net, the basis in registers.
template <bool kRational>
HWY_INLINE void CubicRowSums(D d, const glm::dvec4* row, const CubicBasis& c, V& rx, V& ry, V& rz,
                             V& rw, V& sx, V& sy, V& sz, V& sw) {
  const V b[4] = {c.b0, c.b1, c.b2, c.b3}, db[4] = {c.d0, c.d1, c.d2, c.d3};
  rw = sw = hn::Zero(d);
  for (int j = 0; j < 4; ++j) {
    const V hx = hn::Set(d, row[j].x), hy = hn::Set(d, row[j].y), hz = hn::Set(d, row[j].z);
    if (j == 0) {
      rx = hn::Mul(b[0], hx), ry = hn::Mul(b[0], hy), rz = hn::Mul(b[0], hz);
      sx = hn::Mul(db[0], hx), sy = hn::Mul(db[0], hy), sz = hn::Mul(db[0], hz);
    } else {
      rx = hn::Add(rx, hn::Mul(b[j], hx));
      ry = hn::Add(ry, hn::Mul(b[j], hy));
      rz = hn::Add(rz, hn::Mul(b[j], hz));
      sx = hn::Add(sx, hn::Mul(db[j], hx));
      sy = hn::Add(sy, hn::Mul(db[j], hy));
      sz = hn::Add(sz, hn::Mul(db[j], hz));
    }
    if constexpr (kRational) {
      const V hw = hn::Set(d, row[j].w);
      rw = j == 0 ? hn::Mul(b[0], hw) : hn::Add(rw, hn::Mul(b[j], hw));
      sw = j == 0 ? hn::Mul(db[0], hw) : hn::Add(sw, hn::Mul(db[j], hw));
    }
  }
}

// glm::dot of a dvec3 with itself: (x·x + y·y) + z·z.
HWY_INLINE V Dot3(V x, V y, V z) {
  return hn::Add(hn::Add(hn::Mul(x, x), hn::Mul(y, y)), hn::Mul(z, z));
}

// Where the kernel's result stands: finite derivatives, not degenerate (IsDegenerate's
// squared tests against tol²·Lu², tol²·Lv² and tol²·|Su|²·|Sv|²), and not on a cone apex's edge.
struct Finished {
  V nx, ny, nz;
  M regular;
};

HWY_INLINE Finished Normal(D d, const BezierNetView& net, V u, V v, V sux, V suy, V suz, V svx,
                           V svy, V svz) {
  constexpr double kTol2 = kDegenerateTolerance * kDegenerateTolerance;
  const V scaleU2 = hn::Set(d, kTol2 * net.lengthScales.x * net.lengthScales.x);
  const V scaleV2 = hn::Set(d, kTol2 * net.lengthScales.y * net.lengthScales.y);
  // glm::cross(Su, Sv).
  const V cx = hn::Sub(hn::Mul(suy, svz), hn::Mul(svy, suz));
  const V cy = hn::Sub(hn::Mul(suz, svx), hn::Mul(svz, sux));
  const V cz = hn::Sub(hn::Mul(sux, svy), hn::Mul(svx, suy));
  const V lu2 = Dot3(sux, suy, suz), lv2 = Dot3(svx, svy, svz), c2 = Dot3(cx, cy, cz);
  M ok = hn::And(hn::Lt(scaleU2, lu2), hn::Lt(scaleV2, lv2));
  ok = hn::And(ok, hn::Lt(hn::Mul(hn::Mul(hn::Set(d, kTol2), lu2), lv2), c2));
  ok = hn::And(ok, hn::And(hn::IsFinite(sux), hn::And(hn::IsFinite(suy), hn::IsFinite(suz))));
  ok = hn::And(ok, hn::And(hn::IsFinite(svx), hn::And(hn::IsFinite(svy), hn::IsFinite(svz))));
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0);
  if (net.apex[0]) ok = hn::AndNot(hn::Eq(v, zero), ok);
  if (net.apex[1]) ok = hn::AndNot(hn::Eq(u, one), ok);
  if (net.apex[2]) ok = hn::AndNot(hn::Eq(v, one), ok);
  if (net.apex[3]) ok = hn::AndNot(hn::Eq(u, zero), ok);
  // glm::normalize: c · (1 / sqrt(c·c)).
  const V inv = hn::Div(one, hn::Sqrt(c2));
  return {hn::Mul(cx, inv), hn::Mul(cy, inv), hn::Mul(cz, inv), ok};
}

// One block of Lanes points: the jet of the net at (u,v), then the quotient rule. The results
// go to soa[c·stride], c = P.xyz, dPdu.xyz, dPdv.xyz, then u and v (the normal pass's input).
template <bool kRational, bool kBicubic>
HWY_INLINE void Block(D d, const BezierNetView& net, V u, V v, double* soa, size_t stride) {
  const V zero = hn::Zero(d);  // every member is assigned by FirstRow; this only quiets GCC
  Jet j{zero, zero, zero, zero, zero, zero, zero, zero, zero, zero, zero, zero};
  if constexpr (kBicubic) {
    const CubicBasis cu = Cubic(d, u), cv = Cubic(d, v);
    const V bv[4] = {cv.b0, cv.b1, cv.b2, cv.b3}, dv[4] = {cv.d0, cv.d1, cv.d2, cv.d3};
    for (int i = 0; i < 4; ++i) {
      V rx, ry, rz, rw, sx, sy, sz, sw;
      CubicRowSums<kRational>(d, net.hom + 4 * i, cu, rx, ry, rz, rw, sx, sy, sz, sw);
      if (i == 0)
        FirstRow<kRational>(bv[0], dv[0], rx, ry, rz, rw, sx, sy, sz, sw, j);
      else
        FoldRow<kRational>(bv[i], dv[i], rx, ry, rz, rw, sx, sy, sz, sw, j);
    }
  } else {
    const size_t L = hn::Lanes(d);
    constexpr size_t kL = hn::MaxLanes(D());
    HWY_ALIGN double bu[kMaxOrder * kL], du[kMaxOrder * kL], bv[kMaxOrder * kL], dv[kMaxOrder * kL];
    const int nu = net.degreeU, nv = net.degreeV;
    Bernstein(d, nu, u, bu, du);
    Bernstein(d, nv, v, bv, dv);
    for (int i = 0; i <= nv; ++i) {
      V rx, ry, rz, rw, sx, sy, sz, sw;
      RowSums<kRational>(d, net.hom + i * (nu + 1), nu, bu, du, rx, ry, rz, rw, sx, sy, sz, sw);
      const V bvi = hn::Load(d, bv + i * L), dvi = hn::Load(d, dv + i * L);
      if (i == 0)
        FirstRow<kRational>(bvi, dvi, rx, ry, rz, rw, sx, sy, sz, sw, j);
      else
        FoldRow<kRational>(bvi, dvi, rx, ry, rz, rw, sx, sy, sz, sw, j);
    }
  }
  V px = j.ax, py = j.ay, pz = j.az, sux = j.ux, suy = j.uy, suz = j.uz, svx = j.vx, svy = j.vy,
    svz = j.vz;
  if constexpr (kRational) {
    // Quotient rule: S = a/w, Su = (au − wu·S)/w, Sv = (av − wv·S)/w.
    const V w = j.aw;
    px = hn::Div(j.ax, w);
    py = hn::Div(j.ay, w);
    pz = hn::Div(j.az, w);
    sux = hn::Div(hn::Sub(j.ux, hn::Mul(j.uw, px)), w);
    suy = hn::Div(hn::Sub(j.uy, hn::Mul(j.uw, py)), w);
    suz = hn::Div(hn::Sub(j.uz, hn::Mul(j.uw, pz)), w);
    svx = hn::Div(hn::Sub(j.vx, hn::Mul(j.vw, px)), w);
    svy = hn::Div(hn::Sub(j.vy, hn::Mul(j.vw, py)), w);
    svz = hn::Div(hn::Sub(j.vz, hn::Mul(j.vw, pz)), w);
  }
  const V parts[11] = {px, py, pz, sux, suy, suz, svx, svy, svz, u, v};
  for (int c = 0; c < 11; ++c) hn::Store(parts[c], d, soa + c * stride);
}

// Lanes (u,v) from interleaved pairs, clamped into the domain.
HWY_INLINE void LoadUV(D d, const double* pairs, V& u, V& v) {
  hn::LoadInterleaved2(d, pairs, u, v);
  u = Clamp01(d, u);
  v = Clamp01(d, v);
}

// The whole batch in structure-of-arrays form first, in two passes: the jets (long sums,
// throughput-bound), then the normals (short, with a square root and a division on the
// critical path, so independent blocks overlap in the pipeline); then one pass that writes
// the caller's SurfaceSample array, whose transposing loads read stores long retired, never
// ones still in flight (which would stall store-to-load forwarding from wide stores).
template <bool kRational, bool kBicubic>
size_t Run(const BezierNetView& net, const glm::dvec2* uv, size_t n, SurfaceSample* out,
           std::uint32_t* fallback) {
  const D d;
  const size_t L = hn::Lanes(d);
  constexpr size_t kStride = kBezierKernelMaxBatch + hn::MaxLanes(D());
  // Rows: P.xyz, dPdu.xyz, dPdv.xyz, u, v, then N.xyz; irregular: 1 where the general path
  // must redo the point.
  HWY_ALIGN double soa[14 * kStride];
  HWY_ALIGN double irregular[kStride];
  size_t k = 0;
  for (; k + L <= n; k += L) {
    V u, v;
    LoadUV(d, &uv[k].x, u, v);
    Block<kRational, kBicubic>(d, net, u, v, soa + k, kStride);
  }
  if (k < n) {
    // The last partial block, padded with the patch centre.
    HWY_ALIGN double pad[2 * hn::MaxLanes(D())];
    for (size_t l = 0; l < L; ++l) {
      pad[2 * l] = k + l < n ? uv[k + l].x : 0.5;
      pad[2 * l + 1] = k + l < n ? uv[k + l].y : 0.5;
    }
    V u, v;
    LoadUV(d, pad, u, v);
    Block<kRational, kBicubic>(d, net, u, v, soa + k, kStride);
  }
  for (size_t b = 0; b < n; b += L) {
    const double* in = soa + b;
    auto row = [&](int c) { return hn::Load(d, in + c * kStride); };
    const Finished f =
        Normal(d, net, row(9), row(10), row(3), row(4), row(5), row(6), row(7), row(8));
    hn::Store(f.nx, d, soa + 11 * kStride + b);
    hn::Store(f.ny, d, soa + 12 * kStride + b);
    hn::Store(f.nz, d, soa + 13 * kStride + b);
    hn::Store(hn::IfThenZeroElse(f.regular, hn::Set(d, 1.0)), d, irregular + b);
  }
  // Rows in SurfaceSample's member order: P, dPdu, dPdv, N.
  static constexpr int kRow[12] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 11, 12, 13};
  size_t i = 0;
#if HWY_TARGET != HWY_SCALAR
  // Two points at a time: 128-bit pairs of adjacent members (x,y), (z,x), ... taken from two
  // rows and interleaved, so every store writes two doubles.
  const hn::Full128<double> d2;
  for (; i + 2 <= n; i += 2) {
    double* a = &out[i].P.x;
    double* b = &out[i + 1].P.x;
    for (int c = 0; c < 12; c += 2) {
      const auto lo = hn::LoadU(d2, soa + kRow[c] * kStride + i);
      const auto hi = hn::LoadU(d2, soa + kRow[c + 1] * kStride + i);
      hn::StoreU(hn::InterleaveLower(d2, lo, hi), d2, a + c);
      hn::StoreU(hn::InterleaveUpper(d2, lo, hi), d2, b + c);
    }
    out[i].normalDefined = out[i + 1].normalDefined = true;
  }
#endif
  for (; i < n; ++i) {
    double* a = &out[i].P.x;
    for (int c = 0; c < 12; ++c) a[c] = soa[kRow[c] * kStride + i];
    out[i].normalDefined = true;
  }
  size_t numFallback = 0;
  for (size_t j = 0; j < n; ++j)
    if (irregular[j] != 0.0) fallback[numFallback++] = static_cast<std::uint32_t>(j);
  return numFallback;
}

size_t EvaluateRegular(const BezierNetView& net, const glm::dvec2* uv, size_t n, SurfaceSample* out,
                       std::uint32_t* fallback) {
  if (n > kBezierKernelMaxBatch) {  // the callers chunk; this keeps the stack buffers bounded
    size_t redo = 0;
    for (size_t first = 0; first < n; first += kBezierKernelMaxBatch) {
      const size_t m = std::min(kBezierKernelMaxBatch, n - first);
      const size_t r = EvaluateRegular(net, uv + first, m, out + first, fallback + redo);
      for (size_t i = 0; i < r; ++i) fallback[redo + i] += static_cast<std::uint32_t>(first);
      redo += r;
    }
    return redo;
  }
  const bool bicubic = net.degreeU == 3 && net.degreeV == 3;
  if (net.rational)
    return bicubic ? Run<true, true>(net, uv, n, out, fallback)
                   : Run<true, false>(net, uv, n, out, fallback);
  return bicubic ? Run<false, true>(net, uv, n, out, fallback)
                 : Run<false, false>(net, uv, n, out, fallback);
}

std::int64_t ThisTarget() {
  return HWY_TARGET;
}

}  // namespace HWY_NAMESPACE
}  // namespace patchlight::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace patchlight::detail {

HWY_EXPORT(EvaluateRegular);
HWY_EXPORT(ThisTarget);

std::size_t EvaluateBezierRegular(const BezierNetView& net, const glm::dvec2* uv, std::size_t n,
                                  SurfaceSample* out, std::uint32_t* fallback) {
  return HWY_DYNAMIC_DISPATCH(EvaluateRegular)(net, uv, n, out, fallback);
}

std::vector<std::int64_t> BezierKernelTargets() {
  return hwy::SupportedAndGeneratedTargets();
}

std::int64_t BezierKernelActiveTarget() {
  return HWY_DYNAMIC_DISPATCH(ThisTarget)();
}

std::string BezierKernelTargetName(std::int64_t target) {
  return hwy::TargetName(target);
}

}  // namespace patchlight::detail
#endif  // HWY_ONCE
