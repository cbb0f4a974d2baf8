// The rasterizer's kernels (render/raster_kernels.h), compiled once per Highway target
// (foreach_target.h re-includes this file with HWY_TARGET set to each instruction set) and
// dispatched at run time once per chunk of micropolygons and once per tile's jitter.
//
// A pixel's samples are taken a whole vector at a time (16 with AVX-512, 8 with AVX2, 4 with
// SSE4), what is left in 4-lane vectors, the last few one by one with the scalar rule
// (SampleCoverage, OffsetFromPixelHash); each lane does exactly the scalar rule's operations,
// in its order, so the results are the same bits whichever way a sample is reached. The file
// is compiled without FMA contraction (a fused multiply-add rounds once, a multiply then an add
// twice: the bits would depend on the target).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/raster_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "render/raster_kernels.h"
#include "surfaces/trim_patch_set.h"

HWY_BEFORE_NAMESPACE();
namespace patchlight::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// One micropolygon, relative to its first vertex A: barycentrics wB = bA·dx + bB·dy,
// wC = cA·dx + cB·dy, wA = 1 − wB − wC of the offset (dx, dy) from A, and the interpolation
// q = q0 + wB·dqB + wC·dqC of depth z and patch parameters u, v (the slack lets (u,v) stray a
// hair outside the domain; Evaluate clamps it back).
struct Micropolygon {
  float bA, bB, cA, cB;
  float z0, dzB, dzC;
  float u0, duB, duC;
  float v0, dvB, dvC;
  uint32_t id, tri;
  // A micropolygon straddling a trim curve: the kept side and its band (dicer.h); else null.
  const PatchTrim* trim;
  double band;
};

// The buffers of one pixel, at its first sample.
struct PixelBuffers {
  const float *ox, *oy;
  float *depth, *u, *v;
  uint32_t *ids, *tris;  // tris may be null
};

// The scalar rule for sample s: covered (wA, wB, wC ≥ −slack) and nearer than the depth
// stored there (ties keep the earlier micropolygon), it takes the micropolygon's depth, id,
// interpolated (u,v) and (if kept) index. Trimmed, the sample is first tested at its own
// (u,v), before anything is written, so that what lies behind a hole stays visible through it.
template <bool kTrimmed>
HWY_INLINE void SampleCoverage(const Micropolygon& m, const PixelBuffers& p, float pdx, float pdy,
                               int s) {
  const float dx = pdx + p.ox[s], dy = pdy + p.oy[s];
  const float wB = m.bA * dx + m.bB * dy;
  const float wC = m.cA * dx + m.cB * dy;
  const float wA = 1.0f - wB - wC;
  const float z = m.z0 + wB * m.dzB + wC * m.dzC;
  if ((wA >= -kInsideSlack) & (wB >= -kInsideSlack) & (wC >= -kInsideSlack) & (z < p.depth[s])) {
    const float su = m.u0 + wB * m.duB + wC * m.duC;
    const float sv = m.v0 + wB * m.dvB + wC * m.dvC;
    if constexpr (kTrimmed)
      if (!m.trim->ContainsGrown(glm::dvec2(su, sv), m.band)) return;
    p.depth[s] = z;
    p.ids[s] = m.id;
    p.u[s] = su;
    p.v[s] = sv;
    if (p.tris) p.tris[s] = m.tri;
  }
}

// A micropolygon's constants broadcast to vectors of D, once per micropolygon.
template <class D>
struct Broadcast {
  using V = hn::Vec<D>;
  using VU = hn::Vec<hn::RebindToUnsigned<D>>;
  V bA, bB, cA, cB, z0, dzB, dzC, u0, duB, duC, v0, dvB, dvC, one, slack;
  VU id, tri;
  Broadcast() = default;  // unused: the pixels have no vector of this width
  Broadcast(D d, const Micropolygon& m)
      : bA(hn::Set(d, m.bA)),
        bB(hn::Set(d, m.bB)),
        cA(hn::Set(d, m.cA)),
        cB(hn::Set(d, m.cB)),
        z0(hn::Set(d, m.z0)),
        dzB(hn::Set(d, m.dzB)),
        dzC(hn::Set(d, m.dzC)),
        u0(hn::Set(d, m.u0)),
        duB(hn::Set(d, m.duB)),
        duC(hn::Set(d, m.duC)),
        v0(hn::Set(d, m.v0)),
        dvB(hn::Set(d, m.dvB)),
        dvC(hn::Set(d, m.dvC)),
        one(hn::Set(d, 1.0f)),
        slack(hn::Set(d, -kInsideSlack)),
        id(hn::Set(hn::RebindToUnsigned<D>(), m.id)),
        tri(hn::Set(hn::RebindToUnsigned<D>(), m.tri)) {}
};

// q0 + wB·qB + wC·qC, the scalar rule's order.
template <class V>
HWY_INLINE V Interpolate(V q0, V wB, V qB, V wC, V qC) {
  return hn::Add(hn::Add(q0, hn::Mul(wB, qB)), hn::Mul(wC, qC));
}

// Samples [s, count) of the pixel, Lanes(d) at a time while a whole vector remains; advances s.
// Each lane computes SampleCoverage's values; the covered and nearer lanes take the writes,
// the others are stored back unchanged. Trimmed, a vector with any such lane is handed to the
// scalar rule sample by sample (its trim test is scalar), which decides the same.
template <bool kTrimmed, class D>
HWY_INLINE void CoverVectors(D d, const Broadcast<D>& b, const Micropolygon& m,
                             const PixelBuffers& p, float pdx, float pdy, int& s, int count) {
  const hn::RebindToUnsigned<D> du;
  const int n = int(hn::Lanes(d));
  const auto vpdx = hn::Set(d, pdx), vpdy = hn::Set(d, pdy);
  for (; s + n <= count; s += n) {
    const auto dx = hn::Add(vpdx, hn::LoadU(d, p.ox + s));
    const auto dy = hn::Add(vpdy, hn::LoadU(d, p.oy + s));
    const auto wB = hn::Add(hn::Mul(b.bA, dx), hn::Mul(b.bB, dy));
    const auto wC = hn::Add(hn::Mul(b.cA, dx), hn::Mul(b.cB, dy));
    const auto wA = hn::Sub(hn::Sub(b.one, wB), wC);
    const auto z = Interpolate(b.z0, wB, b.dzB, wC, b.dzC);
    const auto old = hn::LoadU(d, p.depth + s);
    const auto in = hn::And(hn::And(hn::Ge(wA, b.slack), hn::Ge(wB, b.slack)),
                            hn::And(hn::Ge(wC, b.slack), hn::Lt(z, old)));
    if (hn::AllFalse(d, in)) continue;
    if constexpr (kTrimmed) {
      for (int k = s; k < s + n; ++k) SampleCoverage<true>(m, p, pdx, pdy, k);
    } else {
      hn::StoreU(hn::IfThenElse(in, z, old), d, p.depth + s);
      hn::StoreU(hn::IfThenElse(in, Interpolate(b.u0, wB, b.duB, wC, b.duC), hn::LoadU(d, p.u + s)),
                 d, p.u + s);
      hn::StoreU(hn::IfThenElse(in, Interpolate(b.v0, wB, b.dvB, wC, b.dvC), hn::LoadU(d, p.v + s)),
                 d, p.v + s);
      const auto inU = hn::RebindMask(du, in);
      hn::StoreU(hn::IfThenElse(inU, b.id, hn::LoadU(du, p.ids + s)), du, p.ids + s);
      if (p.tris) hn::StoreU(hn::IfThenElse(inU, b.tri, hn::LoadU(du, p.tris + s)), du, p.tris + s);
    }
  }
}

using DFull = hn::ScalableTag<float>;
using DQuarter = hn::CappedTag<float, 4>;  // what is left of a pixel after the full vectors

// Rasterizes one micropolygon (index t) into the pixels [i0,i1]×[j0,j1] of the tile. kFull:
// a pixel holds at least one whole vector of samples; kQuarters: it has 4-lane vectors left
// after the whole ones. Each kind of vector gets the micropolygon's constants only when the
// pixel has some (a 4-spp pixel never fills a 16-lane vector, 16 spp leaves no quarters).
template <bool kTrimmed, bool kFull, bool kQuarters>
HWY_INLINE void CoverMicropolygon(const Micropolygon& m, const TileSamples& ts, int i0, int i1,
                                  int j0, int j1, float ax, float ay, const PixelBuffers& base) {
  const SampleRegion& r = ts.region;
  const int spp = r.SamplesPerPixel();
  const DFull d;
  const DQuarter d4;
  const Broadcast<DFull> b = kFull ? Broadcast<DFull>(d, m) : Broadcast<DFull>();
  const Broadcast<DQuarter> b4 = kQuarters ? Broadcast<DQuarter>(d4, m) : Broadcast<DQuarter>();
  // Per pixel, the largest value each barycentric takes over the pixel's square: a linear
  // function peaks at a corner, at offset (max(0,∂x), max(0,∂y)) from the pixel origin.
  // A pixel where one of them stays below −slack holds no covered sample.
  const float bMax = std::max(m.bA, 0.0f) + std::max(m.bB, 0.0f);
  const float cMax = std::max(m.cA, 0.0f) + std::max(m.cB, 0.0f);
  const float aMax = std::max(-(m.bA + m.cA), 0.0f) + std::max(-(m.bB + m.cB), 0.0f);
  for (int j = j0; j <= j1; ++j) {
    // Pixel origin minus A: exact (Sterbenz) for the nearby values that occur here.
    const float pdy = float(r.y0 + j) - ay;
    size_t k = (size_t(j) * r.width + i0) * spp;
    for (int i = i0; i <= i1; ++i, k += size_t(spp)) {
      const float pdx = float(r.x0 + i) - ax;
      const float wB0 = m.bA * pdx + m.bB * pdy, wC0 = m.cA * pdx + m.cB * pdy;
      if (wB0 + bMax < -kInsideSlack || wC0 + cMax < -kInsideSlack ||
          1.0f - wB0 - wC0 + aMax < -kInsideSlack)
        continue;
      const PixelBuffers p{base.ox + k,
                           base.oy + k,
                           base.depth + k,
                           base.u + k,
                           base.v + k,
                           base.ids + k,
                           base.tris ? base.tris + k : nullptr};
      int s = 0;
      if constexpr (kFull) CoverVectors<kTrimmed>(d, b, m, p, pdx, pdy, s, spp);
      if constexpr (kQuarters) CoverVectors<kTrimmed>(d4, b4, m, p, pdx, pdy, s, spp);
      for (; s < spp; ++s) SampleCoverage<kTrimmed>(m, p, pdx, pdy, s);
    }
  }
}

// CoverMicropolygon with the vector widths a pixel of `spp` samples uses.
template <bool kTrimmed>
HWY_INLINE void CoverWithWidths(bool full, bool quarters, const Micropolygon& m,
                                const TileSamples& ts, int i0, int i1, int j0, int j1, float ax,
                                float ay, const PixelBuffers& base) {
  if (full && quarters)
    CoverMicropolygon<kTrimmed, true, true>(m, ts, i0, i1, j0, j1, ax, ay, base);
  else if (full)
    CoverMicropolygon<kTrimmed, true, false>(m, ts, i0, i1, j0, j1, ax, ay, base);
  else if (quarters)
    CoverMicropolygon<kTrimmed, false, true>(m, ts, i0, i1, j0, j1, ax, ay, base);
  else
    CoverMicropolygon<kTrimmed, false, false>(m, ts, i0, i1, j0, j1, ax, ay, base);
}

int64_t RasterizeChunkImpl(const DicedPatch& patch, const MicropolygonChunk& c, uint32_t id,
                           float nearDepth, TileSamples& ts) {
  const SampleRegion& r = ts.region;
  const float fx0 = float(r.x0), fy0 = float(r.y0);
  const float fx1 = float(r.x0 + r.width), fy1 = float(r.y0 + r.height);
  const PixelBuffers base{ts.x.data(),
                          ts.y.data(),
                          ts.depth.data(),
                          ts.u.data(),
                          ts.v.data(),
                          ts.id.data(),
                          ts.tri.empty() ? nullptr : ts.tri.data()};
  // Whole vectors per pixel, then 4-lane ones for what is left (CoverVectors' loops).
  const int spp = r.SamplesPerPixel();
  const int lanes = int(hn::Lanes(DFull())), quarter = int(hn::Lanes(DQuarter()));
  const bool full = spp >= lanes;
  const bool quarters = lanes > quarter && spp % lanes >= quarter;
  int64_t touched = 0;
  for (uint32_t t = c.first; t < c.first + c.count; ++t) {
    const auto& tri = patch.triangles[t];
    const DicedVertex& A = patch.vertices[tri[0]];
    const DicedVertex& B = patch.vertices[tri[1]];
    const DicedVertex& C = patch.vertices[tri[2]];
    if (!(A.z > nearDepth && B.z > nearDepth && C.z > nearDepth)) continue;
    const float minX = std::min({A.x, B.x, C.x}), maxX = std::max({A.x, B.x, C.x});
    const float minY = std::min({A.y, B.y, C.y}), maxY = std::max({A.y, B.y, C.y});
    if (maxX < fx0 || maxY < fy0 || minX >= fx1 || minY >= fy1) continue;
    // Pixel range, tile-local.
    const int i0 = PixelIndex(minX, fx0, fx1) - r.x0;
    const int i1 = std::min(r.width - 1, PixelIndex(maxX, fx0, fx1) - r.x0);
    const int j0 = PixelIndex(minY, fy0, fy1) - r.y0;
    const int j1 = std::min(r.height - 1, PixelIndex(maxY, fy0, fy1) - r.y0);
    if (i0 > i1 || j0 > j1) continue;
    // Everything is relative to vertex A, from differences of global floats, so a sample's
    // result does not depend on which tile computes it (bit-identical for any tiling).
    const float bx = B.x - A.x, by = B.y - A.y, cx = C.x - A.x, cy = C.y - A.y;
    // Twice the signed area; either sign is fine (two-sided), zero means a collapsed
    // micropolygon (e.g. at a pole) that covers nothing.
    const float area2 = bx * cy - cx * by;
    if (!(std::abs(area2) > 1e-12f)) continue;
    ++touched;
    const float inv = 1.0f / area2;
    // Barycentrics: wB = area(A,P,C)/area, wC = area(A,B,P)/area, wA = 1 − wB − wC.
    Micropolygon m{.bA = cy * inv,
                   .bB = -cx * inv,
                   .cA = -by * inv,
                   .cB = bx * inv,
                   .z0 = A.z,
                   .dzB = B.z - A.z,
                   .dzC = C.z - A.z,
                   .u0 = A.u,
                   .duB = B.u - A.u,
                   .duC = C.u - A.u,
                   .v0 = A.v,
                   .dvB = B.v - A.v,
                   .dvC = C.v - A.v,
                   .id = id,
                   .tri = t,
                   .trim = nullptr,
                   .band = 0.0};
    if (c.trimmed && patch.trimBand[t] >= 0.0f) {
      m.trim = patch.trim;
      m.band = patch.trimBand[t];
      CoverWithWidths<true>(full, quarters, m, ts, i0, i1, j0, j1, A.x, A.y, base);
    } else {
      CoverWithWidths<false>(full, quarters, m, ts, i0, i1, j0, j1, A.x, A.y, base);
    }
  }
  return touched;
}

// The lowbias32 mix (Mix), lane by lane.
template <class VU>
HWY_INLINE VU MixLanes(VU x, VU m1, VU m2) {
  x = hn::Xor(x, hn::ShiftRight<16>(x));
  x = hn::Mul(x, m1);
  x = hn::Xor(x, hn::ShiftRight<15>(x));
  x = hn::Mul(x, m2);
  return hn::Xor(x, hn::ShiftRight<16>(x));
}

// 0, 1, 2, ... in the lanes, as a constant: hn::Iota(d, first) with a first known only at run
// time stores the lanes one by one and reloads them as a vector, which cannot forward from
// those stores and stalls (perf put 20% of the jitter there); adding first to this is the same.
template <class DU>
HWY_INLINE hn::Vec<DU> LaneIndices(DU du) {
  return hn::Iota(du, 0);
}

// Samples [s, count) of a pixel with hash `ph`, Lanes(d) at a time while a whole vector
// remains (OffsetFromPixelHash per lane); advances s.
template <class D>
HWY_INLINE void JitterVectors(D d, uint32_t ph, const float* column, const float* row, float inv,
                              float* x, float* y, int& s, int count) {
  const hn::RebindToUnsigned<D> du;
  const hn::RebindToSigned<D> di;
  const int n = int(hn::Lanes(d));
  const auto m1 = hn::Set(du, 0x7feb352du), m2 = hn::Set(du, 0x846ca68bu);
  const auto vph = hn::Set(du, ph), multiplier = hn::Set(du, kSampleMultiplier);
  const auto second = hn::Set(du, kSecondHash);
  const auto unit = hn::Set(d, 1.0f / 16777216.0f), vinv = hn::Set(d, inv);
  const auto below = hn::Set(d, kBelowOne);
  // UnitFloat: the top 24 bits, converted exactly (they fit a signed lane), then scaled.
  auto unitFloat = [&](auto h) {
    return hn::Mul(hn::ConvertTo(d, hn::BitCast(di, hn::ShiftRight<8>(h))), unit);
  };
  for (; s + n <= count; s += n) {
    const auto index = hn::Add(LaneIndices(du), hn::Set(du, uint32_t(s)));
    const auto h = MixLanes(hn::Xor(vph, hn::Mul(index, multiplier)), m1, m2);
    const auto jx = unitFloat(h), jy = unitFloat(MixLanes(hn::Xor(h, second), m1, m2));
    const auto ox = hn::Mul(hn::Add(hn::LoadU(d, column + s), jx), vinv);
    const auto oy = hn::Mul(hn::Add(hn::LoadU(d, row + s), jy), vinv);
    hn::StoreU(hn::Min(ox, below), d, x + s);
    hn::StoreU(hn::Min(oy, below), d, y + s);
  }
}

void JitterSamplesImpl(TileSamples& ts, uint32_t seed) {
  const SampleRegion& r = ts.region;
  const int spp = r.SamplesPerPixel();
  const float inv = 1.0f / float(r.strata);
  const float* const column = ts.strataColumn.data();
  const float* const row = ts.strataRow.data();
  const DFull d;
  const DQuarter d4;
  const bool quarters = hn::Lanes(d) > hn::Lanes(d4);
  // PixelHash of a row's pixels, a vector of pixels at a time: Mix(Mix(h ^ px) ^ py) with
  // h = Mix(seed ^ 0x9e3779b9) (integer operations: exact in any order).
  const hn::RebindToUnsigned<DFull> du;
  const size_t lanes = hn::Lanes(du);
  std::vector<uint32_t> rowHash((size_t(r.width) + lanes - 1) / lanes * lanes);
  const auto m1 = hn::Set(du, 0x7feb352du), m2 = hn::Set(du, 0x846ca68bu);
  const auto seedHash = hn::Set(du, Mix(seed ^ 0x9e3779b9u));
  size_t k = 0;
  for (int j = 0; j < r.height; ++j) {
    const auto py = hn::Set(du, uint32_t(r.y0 + j));
    for (size_t i = 0; i < rowHash.size(); i += lanes) {
      const auto px = hn::Add(LaneIndices(du), hn::Set(du, uint32_t(r.x0) + uint32_t(i)));
      hn::StoreU(MixLanes(hn::Xor(MixLanes(hn::Xor(seedHash, px), m1, m2), py), m1, m2), du,
                 rowHash.data() + i);
    }
    for (int i = 0; i < r.width; ++i, k += size_t(spp)) {
      const uint32_t ph = rowHash[size_t(i)];
      float* const x = ts.x.data() + k;
      float* const y = ts.y.data() + k;
      int s = 0;
      JitterVectors(d, ph, column, row, inv, x, y, s, spp);
      if (quarters) JitterVectors(d4, ph, column, row, inv, x, y, s, spp);
      for (; s < spp; ++s) {
        const glm::vec2 o = OffsetFromPixelHash(ph, s, column[s], row[s], inv);
        x[s] = o.x;
        y[s] = o.y;
      }
    }
  }
}

int64_t RasterTarget() {
  return HWY_TARGET;
}

}  // namespace HWY_NAMESPACE
}  // namespace patchlight::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace patchlight::detail {

HWY_EXPORT(RasterizeChunkImpl);
HWY_EXPORT(JitterSamplesImpl);
HWY_EXPORT(RasterTarget);

int64_t RasterizeChunk(const DicedPatch& patch, const MicropolygonChunk& chunk, uint32_t id,
                       float nearDepth, TileSamples& samples) {
  return HWY_DYNAMIC_DISPATCH(RasterizeChunkImpl)(patch, chunk, id, nearDepth, samples);
}

void JitterSamples(TileSamples& samples, uint32_t seed) {
  HWY_DYNAMIC_DISPATCH(JitterSamplesImpl)(samples, seed);
}

std::vector<int64_t> RasterKernelTargets() {
  return hwy::SupportedAndGeneratedTargets();
}

int64_t RasterKernelActiveTarget() {
  return HWY_DYNAMIC_DISPATCH(RasterTarget)();
}

}  // namespace patchlight::detail
#endif  // HWY_ONCE
