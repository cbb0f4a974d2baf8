// Batched Bézier evaluation, compiled once per Highway target (foreach_target.h re-includes this
// file with HWY_TARGET set to each instruction set) and dispatched at run time.
//
// Lanes are points: each vector holds one coordinate of `Lanes` points, and every control point
// coordinate is broadcast. Each operation mirrors one scalar operation of BezierPatch::EvaluateAt
// (and of glm::cross, glm::dot, glm::normalize and IsDegenerate), in the same order, so a lane's
// result is the general path's result bit for bit. That is also why a − 0 and 0 − a are computed
// rather than folded: they decide the sign of zero results. Each sum starts from its first term, as
// the general path's do.
//
// One pass per block of Lanes points, everything in registers: the bases, the jet, the quotient
// rule, the normal, then either a transpose of the twelve result vectors into the caller's
// SurfaceSample array (full-width stores of whole samples), or, for the shading's rows entry
// point, P and N rounded to float and stored as they are, one row per coordinate (no transpose
// either way). The shading rows of a bicubic polynomial net are computed in float lanes instead
// (the same sums, twice the points per vector), where the normal is well-conditioned; the
// double kernel redoes the other points (surfaces/bezier_kernels.h has the rule and bounds).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "surfaces/bezier_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "surfaces/bezier_kernels.h"
#include "surfaces/normal.h"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

HWY_BEFORE_NAMESPACE();
namespace patchlight::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;

// Largest order (degree + 1) per direction: kMaxBezierDegree + 1 of bezier_patch.h.
constexpr int kMaxOrder = 16;
constexpr size_t kMaxLanes = hn::MaxLanes(D());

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

// The per-row sums r = Σ_j B_j(u)·H_ij and ru = Σ_j B_j'(u)·H_ij folded into the jet: a +=
// B_i(v)·r, au += B_i(v)·ru, av += B_i'(v)·r; row 0 starts the sums.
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

// One row of a net: r = Σ_j b_j·H_j and ru = Σ_j d_j·H_j, j = 0..n, with the basis at b[j·L] and
// d[j·L] (L lanes apart).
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

// Bernstein basis of degree N at t and its derivative, into b[i·L] and db[i·L], i = 0..N: the
// triangular recurrence B^k_i = (1−t)·B^{k−1}_i + t·B^{k−1}_{i−1} of the general path, then B^N_i'
// = N·(B^{N−1}_{i−1} − B^{N−1}_i). The general path's "+ 0.0" at i = 0 and its "s·0 +" at i = k add
// a zero to a non-negative value, which changes no bit, so they are left out; the derivative's zero
// operands are kept (0 − x is +0 where −x would be −0). N is a compile-time constant so the
// triangle stays in registers (a loop through memory would put a store-to-load round trip on every
// level of the recurrence's critical path).
template <int N>
HWY_INLINE void BernsteinN(D d, V t, double* b, double* db) {
  const size_t L = hn::Lanes(d);
  const V s = hn::Sub(hn::Set(d, 1.0), t);
  V cur[N + 1], lower[N];
  cur[0] = hn::Set(d, 1.0);
  HWY_UNROLL(16)
  for (int k = 1; k <= N; ++k) {
    if (k == N) {
      HWY_UNROLL(16)
      for (int i = 0; i < N; ++i) lower[i] = cur[i];
    }
    cur[k] = hn::Mul(t, cur[k - 1]);
    HWY_UNROLL(16)
    for (int i = k - 1; i >= 1; --i) cur[i] = hn::Add(hn::Mul(s, cur[i]), hn::Mul(t, cur[i - 1]));
    cur[0] = hn::Mul(s, cur[0]);
  }
  const V zero = hn::Zero(d), nn = hn::Set(d, static_cast<double>(N));
  HWY_UNROLL(16)
  for (int i = 0; i <= N; ++i) {
    const V a = i >= 1 ? lower[i - 1] : zero;
    const V c = i <= N - 1 ? lower[i] : zero;
    hn::Store(cur[i], d, b + i * L);
    hn::Store(hn::Mul(nn, hn::Sub(a, c)), d, db + i * L);
  }
}

template <int... kN>
HWY_INLINE void BernsteinSwitch(D d, int n, V t, double* b, double* db,
                                std::integer_sequence<int, kN...>) {
  // Exactly one N matches (1 ≤ n ≤ kMaxBezierDegree, checked by BezierPatch).
  ((n == kN + 1 ? BernsteinN<kN + 1>(d, t, b, db) : void()), ...);
}

// Not inlined: one copy of the fifteen degrees per target, called once per direction and block.
HWY_NOINLINE void Bernstein(D d, int n, V t, double* b, double* db) {
  BernsteinSwitch(d, n, t, b, db, std::make_integer_sequence<int, kMaxOrder - 1>());
}

// The cubic basis, Bernstein(3) in closed form with the recurrence's operations: B^2 = [s², s·t +
// t·s, t²], B^3_i = s·B^2_i + t·B^2_{i−1}, B^3_i' = 3·(B^2_{i−1} − B^2_i). (At degree 3 the
// recurrence computes s·t + t·s for B^2_1 and skips only zero terms.)
// In double for the exact kernels, in float for the shading rows' (DT is the lane type's tag).
template <class DT>
struct CubicBasisOf {
  hn::Vec<DT> b[4], d[4];
};
using CubicBasis = CubicBasisOf<D>;

template <class DT, class VT = hn::Vec<DT>>
HWY_INLINE CubicBasisOf<DT> Cubic(DT d, VT t) {
  const VT s = hn::Sub(hn::Set(d, 1), t), zero = hn::Zero(d), three = hn::Set(d, 3);
  const VT q0 = hn::Mul(s, s), q1 = hn::Add(hn::Mul(s, t), hn::Mul(t, s)), q2 = hn::Mul(t, t);
  return {{hn::Mul(s, q0), hn::Add(hn::Mul(s, q1), hn::Mul(t, q0)),
           hn::Add(hn::Mul(s, q2), hn::Mul(t, q1)), hn::Mul(t, q2)},
          {hn::Mul(three, hn::Sub(zero, q0)), hn::Mul(three, hn::Sub(q0, q1)),
           hn::Mul(three, hn::Sub(q1, q2)), hn::Mul(three, hn::Sub(q2, zero))}};
}

// One coordinate c (0..3 = x, y, z, w) of the jets of a bicubic net at B blocks, row by row:
// the row sums r = Σ_j B_j(u)·H_ij.c and ru = Σ_j B_j'(u)·H_ij.c, folded into a = Σ_i B_i(v)·r,
// au = Σ_i B_i(v)·ru and av = Σ_i B_i'(v)·r. One coordinate at a time keeps few sums live
// (3 + 2 per block), so two blocks' bases fit in the registers beside them. The net is glm::dvec4
// (double lanes) or glm::vec3 (float lanes).
template <int B, class DT, class Net, class VT = hn::Vec<DT>>
HWY_INLINE void CubicCoordinate(DT d, const Net* hom, int c, const CubicBasisOf<DT>* cu,
                                const CubicBasisOf<DT>* cv, VT* a, VT* au, VT* av) {
  HWY_UNROLL(4)
  for (int i = 0; i < 4; ++i) {
    VT r[B], ru[B];
    HWY_UNROLL(4)
    for (int j = 0; j < 4; ++j) {
      const VT h = hn::Set(d, hom[4 * i + j][c]);
      HWY_UNROLL(2)
      for (int k = 0; k < B; ++k) {
        r[k] = j == 0 ? hn::Mul(cu[k].b[0], h) : hn::Add(r[k], hn::Mul(cu[k].b[j], h));
        ru[k] = j == 0 ? hn::Mul(cu[k].d[0], h) : hn::Add(ru[k], hn::Mul(cu[k].d[j], h));
      }
    }
    HWY_UNROLL(2)
    for (int k = 0; k < B; ++k) {
      if (i == 0) {
        a[k] = hn::Mul(cv[k].b[0], r[k]);
        au[k] = hn::Mul(cv[k].b[0], ru[k]);
        av[k] = hn::Mul(cv[k].d[0], r[k]);
      } else {
        a[k] = hn::Add(a[k], hn::Mul(cv[k].b[i], r[k]));
        au[k] = hn::Add(au[k], hn::Mul(cv[k].b[i], ru[k]));
        av[k] = hn::Add(av[k], hn::Mul(cv[k].d[i], r[k]));
      }
    }
  }
}

// A general-degree net's Bernstein bases and their derivatives at one block, in u and in v.
struct GeneralBases {
  HWY_ALIGN double bu[kMaxOrder * kMaxLanes], du[kMaxOrder * kMaxLanes];
  HWY_ALIGN double bv[kMaxOrder * kMaxLanes], dv[kMaxOrder * kMaxLanes];
  GeneralBases(D d, const BezierNetView& net, V u, V v) {
    Bernstein(d, net.degreeU, u, bu, du);
    Bernstein(d, net.degreeV, v, bv, dv);
  }
};

// The jets of the net at B blocks of points (u[k], v[k]).
template <bool kRational, bool kBicubic, int B>
HWY_INLINE void JetsAt(D d, const BezierNetView& net, const V* u, const V* v, Jet* j) {
  if constexpr (kBicubic) {
    CubicBasis cu[B], cv[B];
    HWY_UNROLL(2)
    for (int k = 0; k < B; ++k) cu[k] = Cubic(d, u[k]), cv[k] = Cubic(d, v[k]);
    V a[B], au[B], av[B];
    CubicCoordinate<B>(d, net.hom, 0, cu, cv, a, au, av);
    HWY_UNROLL(2)
    for (int k = 0; k < B; ++k) j[k].ax = a[k], j[k].ux = au[k], j[k].vx = av[k];
    CubicCoordinate<B>(d, net.hom, 1, cu, cv, a, au, av);
    HWY_UNROLL(2)
    for (int k = 0; k < B; ++k) j[k].ay = a[k], j[k].uy = au[k], j[k].vy = av[k];
    CubicCoordinate<B>(d, net.hom, 2, cu, cv, a, au, av);
    HWY_UNROLL(2)
    for (int k = 0; k < B; ++k) j[k].az = a[k], j[k].uz = au[k], j[k].vz = av[k];
    if constexpr (kRational) {
      CubicCoordinate<B>(d, net.hom, 3, cu, cv, a, au, av);
      HWY_UNROLL(2)
      for (int k = 0; k < B; ++k) j[k].aw = a[k], j[k].uw = au[k], j[k].vw = av[k];
    }
  } else {
    static_assert(B == 1);
    const size_t L = hn::Lanes(d);
    const GeneralBases bases(d, net, u[0], v[0]);
    const double *bu = bases.bu, *du = bases.du, *bv = bases.bv, *dv = bases.dv;
    const int nu = net.degreeU, nv = net.degreeV;
    for (int i = 0; i <= nv; ++i) {
      V rx, ry, rz, rw, sx, sy, sz, sw;
      RowSums<kRational>(d, net.hom + i * (nu + 1), nu, bu, du, rx, ry, rz, rw, sx, sy, sz, sw);
      const V bvi = hn::Load(d, bv + i * L), dvi = hn::Load(d, dv + i * L);
      if (i == 0)
        FirstRow<kRational>(bvi, dvi, rx, ry, rz, rw, sx, sy, sz, sw, j[0]);
      else
        FoldRow<kRational>(bvi, dvi, rx, ry, rz, rw, sx, sy, sz, sw, j[0]);
    }
  }
}

// glm::dot of a vector with itself: (x·x + y·y) + z·z, in double or float lanes.
template <class VT>
HWY_INLINE VT Dot3(VT x, VT y, VT z) {
  return hn::Add(hn::Add(hn::Mul(x, x), hn::Mul(y, y)), hn::Mul(z, z));
}

// glm::cross(Su, Sv) into c, in double or float lanes.
template <class VT>
HWY_INLINE void Cross3(const VT* su, const VT* sv, VT* c) {
  c[0] = hn::Sub(hn::Mul(su[1], sv[2]), hn::Mul(sv[1], su[2]));
  c[1] = hn::Sub(hn::Mul(su[2], sv[0]), hn::Mul(sv[2], su[0]));
  c[2] = hn::Sub(hn::Mul(su[0], sv[1]), hn::Mul(sv[0], su[1]));
}

// One block's results in SurfaceSample's member order: P, dPdu, dPdv, N (xyz each), and where the
// kernel finished the point: finite derivatives, not degenerate (IsDegenerate's squared tests
// against tol²·Lu², tol²·Lv² and tol²·|Su|²·|Sv|²), and not on a cone apex's edge.
struct Results {
  V r[12];
  M regular;
};

// `ok` without the lanes on a cone apex's edge (net.apex, QuadEdge order: v = 0, u = 1, v = 1,
// u = 0), in double or float lanes.
template <class DT, class VT = hn::Vec<DT>, class MT = hn::Mask<DT>>
HWY_INLINE MT OffApexEdges(DT d, const BezierNetView& net, VT u, VT v, MT ok) {
  const VT zero = hn::Zero(d), one = hn::Set(d, 1);
  if (net.apex[0]) ok = hn::AndNot(hn::Eq(v, zero), ok);
  if (net.apex[1]) ok = hn::AndNot(hn::Eq(u, one), ok);
  if (net.apex[2]) ok = hn::AndNot(hn::Eq(v, one), ok);
  if (net.apex[3]) ok = hn::AndNot(hn::Eq(u, zero), ok);
  return ok;
}

HWY_INLINE void Normal(D d, const BezierNetView& net, V u, V v, Results& out) {
  const V sux = out.r[3], suy = out.r[4], suz = out.r[5];
  const V svx = out.r[6], svy = out.r[7], svz = out.r[8];
  constexpr double kTol2 = kDegenerateTolerance * kDegenerateTolerance;
  const V scaleU2 = hn::Set(d, kTol2 * net.lengthScales.x * net.lengthScales.x);
  const V scaleV2 = hn::Set(d, kTol2 * net.lengthScales.y * net.lengthScales.y);
  V c[3];
  Cross3(out.r + 3, out.r + 6, c);
  const V cx = c[0], cy = c[1], cz = c[2];
  const V lu2 = Dot3(sux, suy, suz), lv2 = Dot3(svx, svy, svz), c2 = Dot3(cx, cy, cz);
  M ok = hn::And(hn::Lt(scaleU2, lu2), hn::Lt(scaleV2, lv2));
  ok = hn::And(ok, hn::Lt(hn::Mul(hn::Mul(hn::Set(d, kTol2), lu2), lv2), c2));
  ok = hn::And(ok, hn::And(hn::IsFinite(sux), hn::And(hn::IsFinite(suy), hn::IsFinite(suz))));
  ok = hn::And(ok, hn::And(hn::IsFinite(svx), hn::And(hn::IsFinite(svy), hn::IsFinite(svz))));
  ok = OffApexEdges(d, net, u, v, ok);
  const V one = hn::Set(d, 1.0);
  // glm::normalize: c · (1 / sqrt(c·c)).
  const V inv = hn::Div(one, hn::Sqrt(c2));
  out.r[9] = hn::Mul(cx, inv);
  out.r[10] = hn::Mul(cy, inv);
  out.r[11] = hn::Mul(cz, inv);
  out.regular = ok;
}

// B blocks of Lanes points: the jets of the net at (u,v), the quotient rule, the normals.
template <bool kRational, bool kBicubic, int B>
HWY_INLINE void Blocks(D d, const BezierNetView& net, const V* u, const V* v, Results* out) {
  const V zero = hn::Zero(d);  // a polynomial net's w sums stay zero (and unread)
  Jet jets[B];
  HWY_UNROLL(2)
  for (int k = 0; k < B; ++k)
    jets[k] = Jet{zero, zero, zero, zero, zero, zero, zero, zero, zero, zero, zero, zero};
  JetsAt<kRational, kBicubic, B>(d, net, u, v, jets);
  HWY_UNROLL(2)
  for (int k = 0; k < B; ++k) {
    const Jet& j = jets[k];
    V* r = out[k].r;
    if constexpr (kRational) {
      // Quotient rule: S = a/w, Su = (au − wu·S)/w, Sv = (av − wv·S)/w.
      const V w = j.aw;
      r[0] = hn::Div(j.ax, w);
      r[1] = hn::Div(j.ay, w);
      r[2] = hn::Div(j.az, w);
      r[3] = hn::Div(hn::Sub(j.ux, hn::Mul(j.uw, r[0])), w);
      r[4] = hn::Div(hn::Sub(j.uy, hn::Mul(j.uw, r[1])), w);
      r[5] = hn::Div(hn::Sub(j.uz, hn::Mul(j.uw, r[2])), w);
      r[6] = hn::Div(hn::Sub(j.vx, hn::Mul(j.vw, r[0])), w);
      r[7] = hn::Div(hn::Sub(j.vy, hn::Mul(j.vw, r[1])), w);
      r[8] = hn::Div(hn::Sub(j.vz, hn::Mul(j.vw, r[2])), w);
    } else {
      r[0] = j.ax, r[1] = j.ay, r[2] = j.az;
      r[3] = j.ux, r[4] = j.uy, r[5] = j.uz;
      r[6] = j.vx, r[7] = j.vy, r[8] = j.vz;
    }
    Normal(d, net, u[k], v[k], out[k]);
  }
}

// Any vector width: through a buffer, one double at a time.
template <class DD>
HWY_INLINE void StoreSamplesScalar(DD d, const V* r, SurfaceSample* out) {
  HWY_ALIGN double rows[12][kMaxLanes];
  for (int c = 0; c < 12; ++c) hn::Store(r[c], d, rows[c]);
  for (size_t p = 0; p < hn::Lanes(d); ++p)
    for (int c = 0; c < 12; ++c) reinterpret_cast<double*>(out + p)[c] = rows[c][p];
}

// The twelve result vectors of a block transposed into Lanes consecutive SurfaceSamples (12
// doubles, then normalDefined): whole samples written with full-width stores.
template <class DD>
HWY_INLINE void StoreSamples(DD d, const Results& res, SurfaceSample* out) {
  const V* r = res.r;
  [[maybe_unused]] auto at = [out](size_t p) { return reinterpret_cast<double*>(out + p); };
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
  // 8×8 transpose of rows 0..7 (unpack pairs of rows, then two rounds of 128-bit block shuffles),
  // 4×8 of rows 8..11 (unpack, then a two-table permutation of 128-bit blocks).
  __m512d a[4], b[4];
  for (int c = 0; c < 4; ++c) {
    a[c] = _mm512_unpacklo_pd(r[2 * c].raw, r[2 * c + 1].raw);  // lanes 0, 2, 4, 6
    b[c] = _mm512_unpackhi_pd(r[2 * c].raw, r[2 * c + 1].raw);  // lanes 1, 3, 5, 7
  }
  // Lanes (0,4), (2,6) of rows 0-3 and 4-7, then (1,5), (3,7).
  const __m512d c04 = _mm512_shuffle_f64x2(a[0], a[1], 0x88),
                c26 = _mm512_shuffle_f64x2(a[0], a[1], 0xDD);
  const __m512d e04 = _mm512_shuffle_f64x2(a[2], a[3], 0x88),
                e26 = _mm512_shuffle_f64x2(a[2], a[3], 0xDD);
  const __m512d c15 = _mm512_shuffle_f64x2(b[0], b[1], 0x88),
                c37 = _mm512_shuffle_f64x2(b[0], b[1], 0xDD);
  const __m512d e15 = _mm512_shuffle_f64x2(b[2], b[3], 0x88),
                e37 = _mm512_shuffle_f64x2(b[2], b[3], 0xDD);
  _mm512_storeu_pd(at(0), _mm512_shuffle_f64x2(c04, e04, 0x88));
  _mm512_storeu_pd(at(4), _mm512_shuffle_f64x2(c04, e04, 0xDD));
  _mm512_storeu_pd(at(2), _mm512_shuffle_f64x2(c26, e26, 0x88));
  _mm512_storeu_pd(at(6), _mm512_shuffle_f64x2(c26, e26, 0xDD));
  _mm512_storeu_pd(at(1), _mm512_shuffle_f64x2(c15, e15, 0x88));
  _mm512_storeu_pd(at(5), _mm512_shuffle_f64x2(c15, e15, 0xDD));
  _mm512_storeu_pd(at(3), _mm512_shuffle_f64x2(c37, e37, 0x88));
  _mm512_storeu_pd(at(7), _mm512_shuffle_f64x2(c37, e37, 0xDD));
  const __m512d a8 = _mm512_unpacklo_pd(r[8].raw, r[9].raw),
                b8 = _mm512_unpackhi_pd(r[8].raw, r[9].raw);
  const __m512d a10 = _mm512_unpacklo_pd(r[10].raw, r[11].raw),
                b10 = _mm512_unpackhi_pd(r[10].raw, r[11].raw);
  const __m512i lo = _mm512_set_epi64(11, 10, 3, 2, 9, 8, 1, 0);
  const __m512i hi = _mm512_set_epi64(15, 14, 7, 6, 13, 12, 5, 4);
  const __m512d q02 = _mm512_permutex2var_pd(a8, lo, a10),
                q46 = _mm512_permutex2var_pd(a8, hi, a10);
  const __m512d q13 = _mm512_permutex2var_pd(b8, lo, b10),
                q57 = _mm512_permutex2var_pd(b8, hi, b10);
  _mm256_storeu_pd(at(0) + 8, _mm512_castpd512_pd256(q02));
  _mm256_storeu_pd(at(2) + 8, _mm512_extractf64x4_pd(q02, 1));
  _mm256_storeu_pd(at(4) + 8, _mm512_castpd512_pd256(q46));
  _mm256_storeu_pd(at(6) + 8, _mm512_extractf64x4_pd(q46, 1));
  _mm256_storeu_pd(at(1) + 8, _mm512_castpd512_pd256(q13));
  _mm256_storeu_pd(at(3) + 8, _mm512_extractf64x4_pd(q13, 1));
  _mm256_storeu_pd(at(5) + 8, _mm512_castpd512_pd256(q57));
  _mm256_storeu_pd(at(7) + 8, _mm512_extractf64x4_pd(q57, 1));
  (void)d;
#elif HWY_ARCH_X86 && HWY_TARGET == HWY_AVX2
  // Three 4×4 transposes (unpack pairs of rows, then swap 128-bit halves).
  for (int g = 0; g < 3; ++g) {
    const __m256d l01 = _mm256_unpacklo_pd(r[4 * g].raw, r[4 * g + 1].raw);
    const __m256d h01 = _mm256_unpackhi_pd(r[4 * g].raw, r[4 * g + 1].raw);
    const __m256d l23 = _mm256_unpacklo_pd(r[4 * g + 2].raw, r[4 * g + 3].raw);
    const __m256d h23 = _mm256_unpackhi_pd(r[4 * g + 2].raw, r[4 * g + 3].raw);
    _mm256_storeu_pd(at(0) + 4 * g, _mm256_permute2f128_pd(l01, l23, 0x20));
    _mm256_storeu_pd(at(1) + 4 * g, _mm256_permute2f128_pd(h01, h23, 0x20));
    _mm256_storeu_pd(at(2) + 4 * g, _mm256_permute2f128_pd(l01, l23, 0x31));
    _mm256_storeu_pd(at(3) + 4 * g, _mm256_permute2f128_pd(h01, h23, 0x31));
  }
  (void)d;
#elif HWY_TARGET != HWY_SCALAR
  if constexpr (hn::MaxLanes(DD()) == 2) {
    // Pairs of adjacent members from two rows, interleaved.
    for (int c = 0; c < 12; c += 2) {
      hn::StoreU(hn::InterleaveLower(d, r[c], r[c + 1]), d, at(0) + c);
      hn::StoreU(hn::InterleaveUpper(d, r[c], r[c + 1]), d, at(1) + c);
    }
  } else {
    StoreSamplesScalar(d, r, out);
  }
#else
  StoreSamplesScalar(d, r, out);
#endif
  for (size_t p = 0; p < hn::Lanes(d); ++p) out[p].normalDefined = true;
}

// The rows output (the double path of EvaluateBezierShadingRows): P and N of a block rounded to
// float straight into their rows, and 1 in the defined row (the caller overwrites the points it
// redoes); no transpose. A partial block writes its `count` lanes only.
struct RowsOut {
  float* rows;
  size_t stride;
};

HWY_INLINE void StoreRows(D d, const Results& res, const RowsOut& o, size_t first, size_t count) {
  const hn::Rebind<float, D> df;
  const V r[kSampleRows] = {res.r[0],  res.r[1],  res.r[2],       res.r[9],
                            res.r[10], res.r[11], hn::Set(d, 1.0)};
  if (count == hn::Lanes(d)) {
    for (int c = 0; c < kSampleRows; ++c)
      hn::StoreU(hn::DemoteTo(df, r[c]), df, o.rows + c * o.stride + first);
    return;
  }
  HWY_ALIGN float lanes[kMaxLanes];
  for (int c = 0; c < kSampleRows; ++c) {
    hn::Store(hn::DemoteTo(df, r[c]), df, lanes);
    std::copy(lanes, lanes + count, o.rows + c * o.stride + first);
  }
}

// Lanes (u,v) from interleaved pairs, clamped into the domain.
HWY_INLINE void LoadUV(D d, const double* pairs, V& u, V& v) {
  hn::LoadInterleaved2(d, pairs, u, v);
  u = Clamp01(d, u);
  v = Clamp01(d, v);
}

// A block of `count` ≤ Lanes points from uv, clamped; a partial block is padded with the patch
// centre through `pad` (2·Lanes doubles).
HWY_INLINE void LoadBlockUV(D d, const glm::dvec2* uv, size_t count, double* pad, V& u, V& v) {
  const size_t L = hn::Lanes(d);
  const double* pairs = &uv[0].x;
  if (count < L) {
    for (size_t l = 0; l < L; ++l) {
      pad[2 * l] = l < count ? uv[l].x : 0.5;
      pad[2 * l + 1] = l < count ? uv[l].y : 0.5;
    }
    pairs = pad;
  }
  LoadUV(d, pairs, u, v);
}

// Appends to `fallback` the indices first + l (l < count) of the lanes not finished.
HWY_INLINE size_t Unfinished(D d, M regular, size_t first, size_t count, std::uint32_t* fallback) {
  if (hn::AllTrue(d, regular)) return 0;
  HWY_ALIGN double irregular[kMaxLanes];
  hn::Store(hn::IfThenZeroElse(regular, hn::Set(d, 1.0)), d, irregular);
  size_t num = 0;
  for (size_t l = 0; l < count; ++l)
    if (irregular[l] != 0.0) fallback[num++] = static_cast<std::uint32_t>(first + l);
  return num;
}

// Blocks of Lanes points straight into `out` (SurfaceSample* or RowsOut), kBlocks at a time while
// they last; the last partial block is padded with the patch centre and goes through a local
// buffer.
template <bool kRational, bool kBicubic, int kBlocks, class Out>
size_t Run(const BezierNetView& net, const glm::dvec2* uv, size_t n, Out out,
           std::uint32_t* fallback) {
  constexpr bool kRows = std::is_same_v<Out, RowsOut>;
  const D d;
  const size_t L = hn::Lanes(d);
  size_t numFallback = 0, k = 0;
  if constexpr (kBlocks > 1) {
    for (; k + kBlocks * L <= n; k += kBlocks * L) {
      V u[kBlocks], v[kBlocks];
      HWY_UNROLL(2)
      for (int b = 0; b < kBlocks; ++b) LoadUV(d, &uv[k + b * L].x, u[b], v[b]);
      Results res[kBlocks];
      Blocks<kRational, kBicubic, kBlocks>(d, net, u, v, res);
      HWY_UNROLL(2)
      for (int b = 0; b < kBlocks; ++b) {
        if constexpr (kRows)
          StoreRows(d, res[b], out, k + b * L, L);
        else
          StoreSamples(d, res[b], out + k + b * L);
        numFallback += Unfinished(d, res[b].regular, k + b * L, L, fallback + numFallback);
      }
    }
  }
  HWY_ALIGN double pad[2 * kMaxLanes];
  // Uninitialized room for one block (SurfaceSample's member initializers would zero it on
  // every call, a tenth of a one-point batch's time); StoreSamples writes every member.
  alignas(SurfaceSample) unsigned char tailBytes[sizeof(SurfaceSample) * kMaxLanes];
  [[maybe_unused]] SurfaceSample* tail = reinterpret_cast<SurfaceSample*>(tailBytes);
  for (; k < n; k += L) {
    const size_t count = std::min(L, n - k);
    V u, v;
    LoadBlockUV(d, uv + k, count, pad, u, v);
    Results res;
    Blocks<kRational, kBicubic, 1>(d, net, &u, &v, &res);
    if constexpr (kRows) {
      StoreRows(d, res, out, k, count);
    } else if (count < L) {
      StoreSamples(d, res, tail);
      std::copy(tail, tail + count, out + k);
    } else {
      StoreSamples(d, res, out + k);
    }
    numFallback += Unfinished(d, res.regular, k, count, fallback + numFallback);
  }
  return numFallback;
}

// Positions only (EvaluateBezierPositions): the jets' a sums alone, the same operations in the
// same order as JetsAt's (CubicCoordinate's r and a, RowSums' and FoldRow's r and a), so P is
// the full kernels' and the general path's bit for bit; no derivatives, normals or hand-backs.
template <int B>
HWY_INLINE void CubicPositionCoordinate(D d, const glm::dvec4* hom, int c, const CubicBasis* cu,
                                        const CubicBasis* cv, V* a) {
  HWY_UNROLL(4)
  for (int i = 0; i < 4; ++i) {
    V r[B];
    HWY_UNROLL(4)
    for (int j = 0; j < 4; ++j) {
      const V h = hn::Set(d, hom[4 * i + j][c]);
      HWY_UNROLL(2)
      for (int k = 0; k < B; ++k)
        r[k] = j == 0 ? hn::Mul(cu[k].b[0], h) : hn::Add(r[k], hn::Mul(cu[k].b[j], h));
    }
    HWY_UNROLL(2)
    for (int k = 0; k < B; ++k)
      a[k] = i == 0 ? hn::Mul(cv[k].b[0], r[k]) : hn::Add(a[k], hn::Mul(cv[k].b[i], r[k]));
  }
}

// P = a.xyz (÷ a.w for a rational net) at B blocks: p[3k + c] is coordinate c of block k.
template <bool kRational, bool kBicubic, int B>
HWY_INLINE void PositionsAt(D d, const BezierNetView& net, const V* u, const V* v, V* p) {
  V w[B];
  for (int k = 0; k < B; ++k) w[k] = hn::Set(d, 1.0);  // a polynomial net's (unread)
  if constexpr (kBicubic) {
    CubicBasis cu[B], cv[B];
    HWY_UNROLL(2)
    for (int k = 0; k < B; ++k) cu[k] = Cubic(d, u[k]), cv[k] = Cubic(d, v[k]);
    for (int c = 0; c < (kRational ? 4 : 3); ++c) {
      V a[B];
      CubicPositionCoordinate<B>(d, net.hom, c, cu, cv, a);
      HWY_UNROLL(2)
      for (int k = 0; k < B; ++k) (c < 3 ? p[3 * k + c] : w[k]) = a[k];
    }
  } else {
    static_assert(B == 1);
    const size_t L = hn::Lanes(d);
    const GeneralBases bases(d, net, u[0], v[0]);
    const double *bu = bases.bu, *bv = bases.bv;  // positions need no derivatives
    const int nu = net.degreeU, nv = net.degreeV;
    constexpr int kC = kRational ? 4 : 3;  // a polynomial net's w is not needed
    // Row 0 overwrites the zeros (they only keep the compiler from seeing a read before a write).
    V a[4] = {hn::Zero(d), hn::Zero(d), hn::Zero(d), hn::Zero(d)};
    for (int i = 0; i <= nv; ++i) {
      const glm::dvec4* row = net.hom + i * (nu + 1);
      V r[4] = {hn::Zero(d), hn::Zero(d), hn::Zero(d), hn::Zero(d)};
      const V b0 = hn::Load(d, bu);
      for (int c = 0; c < kC; ++c) r[c] = hn::Mul(b0, hn::Set(d, row[0][c]));
      for (int j = 1; j <= nu; ++j) {
        const V bj = hn::Load(d, bu + j * L);
        for (int c = 0; c < kC; ++c) r[c] = hn::Add(r[c], hn::Mul(bj, hn::Set(d, row[j][c])));
      }
      const V bvi = hn::Load(d, bv + i * L);
      for (int c = 0; c < kC; ++c)
        a[c] = i == 0 ? hn::Mul(bvi, r[c]) : hn::Add(a[c], hn::Mul(bvi, r[c]));
    }
    p[0] = a[0], p[1] = a[1], p[2] = a[2];
    if constexpr (kRational) w[0] = a[3];
  }
  if constexpr (kRational) {
    HWY_UNROLL(2)
    for (int k = 0; k < B; ++k)
      for (int c = 0; c < 3; ++c) p[3 * k + c] = hn::Div(p[3 * k + c], w[k]);
  }
}

template <bool kRational, bool kBicubic, int kBlocks>
void RunPositions(const BezierNetView& net, const glm::dvec2* uv, size_t n, glm::dvec3* out) {
  static_assert(sizeof(glm::dvec3) == 3 * sizeof(double));
  const D d;
  const size_t L = hn::Lanes(d);
  size_t k = 0;
  if constexpr (kBlocks > 1) {
    for (; k + kBlocks * L <= n; k += kBlocks * L) {
      V u[kBlocks], v[kBlocks], p[3 * kBlocks];
      HWY_UNROLL(2)
      for (int b = 0; b < kBlocks; ++b) LoadUV(d, &uv[k + b * L].x, u[b], v[b]);
      PositionsAt<kRational, kBicubic, kBlocks>(d, net, u, v, p);
      HWY_UNROLL(2)
      for (int b = 0; b < kBlocks; ++b)
        hn::StoreInterleaved3(p[3 * b], p[3 * b + 1], p[3 * b + 2], d, &out[k + b * L].x);
    }
  }
  HWY_ALIGN double pad[2 * kMaxLanes], tail[3 * kMaxLanes];
  for (; k < n; k += L) {
    const size_t count = std::min(L, n - k);
    V u, v, p[3];
    LoadBlockUV(d, uv + k, count, pad, u, v);
    PositionsAt<kRational, kBicubic, 1>(d, net, &u, &v, p);
    if (count == L) {
      hn::StoreInterleaved3(p[0], p[1], p[2], d, &out[k].x);
    } else {
      hn::StoreInterleaved3(p[0], p[1], p[2], d, tail);
      std::copy(tail, tail + 3 * count, &out[k].x);
    }
  }
}

// Blocks per iteration of the bicubic kernels: two on AVX-512 (32 registers), and on AVX2 (16)
// for polynomial nets; one where the second block's bases and quotient rule would only spill
// (rational AVX2: 12% slower with two, polynomial 8% faster, interleaved runs).
template <bool kRational>
constexpr int CubicBlocks() {
  if (HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3) return 2;
  if (HWY_ARCH_X86 && HWY_TARGET == HWY_AVX2) return kRational ? 1 : 2;
  return 1;
}

template <class Out>
size_t Dispatch(const BezierNetView& net, const glm::dvec2* uv, size_t n, Out out,
                std::uint32_t* fallback) {
  const bool bicubic = net.degreeU == 3 && net.degreeV == 3;
  if (net.rational)
    return bicubic ? Run<true, true, CubicBlocks<true>()>(net, uv, n, out, fallback)
                   : Run<true, false, 1>(net, uv, n, out, fallback);
  return bicubic ? Run<false, true, CubicBlocks<false>()>(net, uv, n, out, fallback)
                 : Run<false, false, 1>(net, uv, n, out, fallback);
}

void EvaluatePositions(const BezierNetView& net, const glm::dvec2* uv, size_t n, glm::dvec3* out) {
  const bool bicubic = net.degreeU == 3 && net.degreeV == 3;
  if (net.rational)
    return bicubic ? RunPositions<true, true, CubicBlocks<true>()>(net, uv, n, out)
                   : RunPositions<true, false, 1>(net, uv, n, out);
  return bicubic ? RunPositions<false, true, CubicBlocks<false>()>(net, uv, n, out)
                 : RunPositions<false, false, 1>(net, uv, n, out);
}

// The shading rows of a bicubic polynomial net in float (EvaluateBezierShadingRows): the same
// sums as the double kernel's, in float lanes (twice as many per vector), over the net less its
// first control point. The derivatives do not see that shift, and without it a net far from the
// origin would lose its differences to cancellation: the rounding errors scale with the net's
// own size M (its largest local coordinate), not with its distance from the origin.
using DF = hn::ScalableTag<float>;
using VF = hn::Vec<DF>;
using MF = hn::Mask<DF>;
constexpr size_t kMaxFloatLanes = hn::MaxLanes(DF());

struct FloatCubicNet {
  glm::vec3 p[16];       // hom[i].xyz − hom[0].xyz, rounded to float
  glm::vec3 origin;      // hom[0].xyz, rounded to float
  float length2 = 0.0f;  // (kFloatRowsTolerance·M)², the float rule's floor for |Su|² and |Sv|²
};

FloatCubicNet FloatNet(const BezierNetView& net) {
  FloatCubicNet f;
  const glm::dvec3 origin(net.hom[0]);
  double largest = 0.0;
  for (int i = 0; i < 16; ++i) {
    const glm::dvec3 local = glm::dvec3(net.hom[i]) - origin;
    f.p[i] = glm::vec3(local);
    largest = std::max({largest, std::abs(local.x), std::abs(local.y), std::abs(local.z)});
  }
  f.origin = glm::vec3(origin);
  // A NaN or ∞ in the net (or a coordinate beyond float's range) makes the sums non-finite or
  // the floor infinite: no lane passes the rule, the double path takes them all.
  const double floor = double(kFloatRowsTolerance) * largest;
  f.length2 = float(floor * floor);
  return f;
}

// The float rule, per lane: the derivatives finite, |Su|² and |Sv|² above length2, and
// |Su×Sv|² above kFloatRowsTolerance²·|Su|²·|Sv|² (the derivatives at least that far from
// parallel), and not on a cone apex's edge; and the unit normal (Su×Sv)·(1/|Su×Sv|). A lane
// that fails goes to the double kernel, so float handles only points whose normal is
// well-conditioned (bezier_kernels.h has the bounds). A product that overflows or underflows
// fails the rule, it does not pass it.
HWY_INLINE MF FloatNormal(DF d, const BezierNetView& net, float length2, VF u, VF v, const VF* su,
                          const VF* sv, VF* n) {
  VF c[3];
  Cross3(su, sv, c);
  const VF cx = c[0], cy = c[1], cz = c[2];
  const VF lu2 = Dot3(su[0], su[1], su[2]), lv2 = Dot3(sv[0], sv[1], sv[2]), c2 = Dot3(cx, cy, cz);
  constexpr float kTol2 = kFloatRowsTolerance * kFloatRowsTolerance;
  const VF floor = hn::Set(d, length2);
  MF ok = hn::And(hn::Lt(floor, lu2), hn::Lt(floor, lv2));
  ok = hn::And(ok, hn::Lt(hn::Mul(hn::Mul(hn::Set(d, kTol2), lu2), lv2), c2));
  ok = hn::And(ok, hn::IsFinite(c2));
  ok = OffApexEdges(d, net, u, v, ok);
  const VF one = hn::Set(d, 1.0f);
  const VF inv = hn::Div(one, hn::Sqrt(c2));
  n[0] = hn::Mul(cx, inv), n[1] = hn::Mul(cy, inv), n[2] = hn::Mul(cz, inv);
  return ok;
}

// B blocks of float lanes from us/vs (already clamped) at `first`: P, N and 1 into the rows
// (`count` ≤ B·Lanes of them; a partial block through a local buffer), and the indices of the
// lanes the rule leaves into `redo`.
template <int B>
HWY_INLINE size_t FloatCubicPass(DF d, const BezierNetView& net, const FloatCubicNet& f,
                                 const float* us, const float* vs, size_t first, size_t count,
                                 float* rows, size_t stride, std::uint32_t* redo) {
  const size_t L = hn::Lanes(d);
  VF u[B], v[B];
  CubicBasisOf<DF> cu[B], cv[B];
  HWY_UNROLL(2)
  for (int k = 0; k < B; ++k) {
    u[k] = hn::Load(d, us + first + k * L), v[k] = hn::Load(d, vs + first + k * L);
    cu[k] = Cubic(d, u[k]), cv[k] = Cubic(d, v[k]);
  }
  VF a[3][B], au[3][B], av[3][B];
  for (int c = 0; c < 3; ++c) CubicCoordinate<B>(d, f.p, c, cu, cv, a[c], au[c], av[c]);
  size_t numRedo = 0;
  HWY_UNROLL(2)
  for (int k = 0; k < B; ++k) {
    const VF su[3] = {au[0][k], au[1][k], au[2][k]}, sv[3] = {av[0][k], av[1][k], av[2][k]};
    VF n[3];
    const MF ok = FloatNormal(d, net, f.length2, u[k], v[k], su, sv, n);
    const VF r[kSampleRows] = {hn::Add(a[0][k], hn::Set(d, f.origin.x)),
                               hn::Add(a[1][k], hn::Set(d, f.origin.y)),
                               hn::Add(a[2][k], hn::Set(d, f.origin.z)),
                               n[0],
                               n[1],
                               n[2],
                               hn::Set(d, 1.0f)};
    const size_t at = first + k * L;  // < count: the caller's blocks start inside the batch
    const size_t lanes = std::min(L, count - at);
    if (lanes == L) {
      for (int c = 0; c < kSampleRows; ++c) hn::StoreU(r[c], d, rows + c * stride + at);
    } else {
      HWY_ALIGN float part[kMaxFloatLanes];
      for (int c = 0; c < kSampleRows; ++c) {
        hn::Store(r[c], d, part);
        std::copy(part, part + lanes, rows + c * stride + at);
      }
    }
    if (hn::AllTrue(d, ok)) continue;
    HWY_ALIGN float left[kMaxFloatLanes];
    hn::Store(hn::IfThenZeroElse(ok, hn::Set(d, 1.0f)), d, left);
    for (size_t l = 0; l < lanes; ++l)
      if (left[l] != 0.0f) redo[numRedo++] = static_cast<std::uint32_t>(at + l);
  }
  return numRedo;
}

// n ≤ kBezierKernelMaxBatch points of a bicubic polynomial net in float; returns how many it
// leaves, their indices in `redo`.
template <int kBlocks>
size_t RunFloatCubicRows(const BezierNetView& net, const glm::dvec2* uv, size_t n, float* rows,
                         size_t stride, std::uint32_t* redo) {
  const DF d;
  const size_t L = hn::Lanes(d);
  const FloatCubicNet f = FloatNet(net);
  // (u,v) loaded and clamped as the double kernels do it (NaN → 0), then rounded; the last
  // block padded with the patch centre.
  HWY_ALIGN float us[kBezierKernelMaxBatch + kMaxFloatLanes];
  HWY_ALIGN float vs[kBezierKernelMaxBatch + kMaxFloatLanes];
  const D dd;
  const hn::Rebind<float, D> dh;
  const size_t Ld = hn::Lanes(dd);
  HWY_ALIGN double pad[2 * kMaxLanes];
  size_t loaded = 0;
  for (; loaded < n; loaded += Ld) {
    V u, v;
    LoadBlockUV(dd, uv + loaded, std::min(Ld, n - loaded), pad, u, v);
    hn::StoreU(hn::DemoteTo(dh, u), dh, us + loaded);
    hn::StoreU(hn::DemoteTo(dh, v), dh, vs + loaded);
  }
  const size_t padded = (n + L - 1) / L * L;
  for (; loaded < padded; ++loaded) us[loaded] = vs[loaded] = 0.5f;
  size_t numRedo = 0, k = 0;
  if constexpr (kBlocks > 1)
    for (; k + kBlocks * L <= padded; k += kBlocks * L)
      numRedo += FloatCubicPass<kBlocks>(d, net, f, us, vs, k, n, rows, stride, redo + numRedo);
  for (; k < padded; k += L)
    numRedo += FloatCubicPass<1>(d, net, f, us, vs, k, n, rows, stride, redo + numRedo);
  return numRedo;
}

size_t EvaluateRegular(const BezierNetView& net, const glm::dvec2* uv, size_t n, SurfaceSample* out,
                       std::uint32_t* fallback) {
  return Dispatch(net, uv, n, out, fallback);
}

// Blocks per iteration of the float kernel: two on AVX-512 (256 points of the teapot: 391 M/s
// against 356 M/s with one), one elsewhere (AVX2: 212 M/s against 173 M/s with two, whose
// sums spill); BM_BezierShadingRows, one build of each.
constexpr int FloatCubicBlocks() {
  return HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3 ? 2 : 1;
}

// EvaluateBezierShadingRows: a bicubic polynomial net in float, the points the float rule leaves
// through the double kernel (in one batch, into a local buffer, then into their rows), and the
// points that one leaves to the caller; any other net through the double kernel alone.
size_t ShadingRows(const BezierNetView& net, const glm::dvec2* uv, size_t n, float* rows,
                   size_t stride, std::uint32_t* fallback) {
  if (net.rational || net.degreeU != 3 || net.degreeV != 3)
    return Dispatch(net, uv, n, RowsOut{rows, stride}, fallback);
  constexpr size_t kChunk = kBezierKernelMaxBatch;
  size_t numFallback = 0;
  for (size_t first = 0; first < n; first += kChunk) {
    const size_t m = std::min(kChunk, n - first);
    std::uint32_t redo[kChunk];
    const size_t numRedo =
        RunFloatCubicRows<FloatCubicBlocks()>(net, uv + first, m, rows + first, stride, redo);
    if (numRedo == 0) continue;
    glm::dvec2 again[kChunk];
    for (size_t i = 0; i < numRedo; ++i) again[i] = uv[first + redo[i]];
    HWY_ALIGN float exact[kSampleRows * kChunk];
    std::uint32_t general[kChunk];
    const size_t numGeneral = Run<false, true, CubicBlocks<false>()>(
        net, again, numRedo, RowsOut{exact, kChunk}, general);
    for (size_t i = 0; i < numRedo; ++i)
      for (int c = 0; c < kSampleRows; ++c)
        rows[c * stride + first + redo[i]] = exact[c * kChunk + i];
    for (size_t g = 0; g < numGeneral; ++g)
      fallback[numFallback++] = static_cast<std::uint32_t>(first + redo[general[g]]);
  }
  return numFallback;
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
HWY_EXPORT(ShadingRows);
HWY_EXPORT(EvaluatePositions);
HWY_EXPORT(ThisTarget);

std::size_t EvaluateBezierRegular(const BezierNetView& net, const glm::dvec2* uv, std::size_t n,
                                  SurfaceSample* out, std::uint32_t* fallback) {
  return HWY_DYNAMIC_DISPATCH(EvaluateRegular)(net, uv, n, out, fallback);
}

std::size_t EvaluateBezierShadingRows(const BezierNetView& net, const glm::dvec2* uv, std::size_t n,
                                      float* rows, std::size_t stride, std::uint32_t* fallback) {
  return HWY_DYNAMIC_DISPATCH(ShadingRows)(net, uv, n, rows, stride, fallback);
}

void EvaluateBezierPositions(const BezierNetView& net, const glm::dvec2* uv, std::size_t n,
                             glm::dvec3* out) {
  HWY_DYNAMIC_DISPATCH(EvaluatePositions)(net, uv, n, out);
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
