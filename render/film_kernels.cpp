// The film's separable resolve, compiled once per Highway target (foreach_target.h re-includes
// this file with HWY_TARGET set to each instruction set) and dispatched at run time.
//
// Every target computes the same operations on the same values in the same order, so the
// image is the same bits whatever the CPU (a farm's machines differ): per lane l of a group,
// ww = wx·wy, then Σw += ww and Σ(w·x) += ww·x for x = coverage, red, green, blue, over the
// groups of a sample pixel, then its taps, row by row; the four lane sums are added last, in
// lane order. A vector holds 16 / N of the four quantities of one group (N = lanes per vector:
// 4 with SSE, 8 with AVX2, all four at once with AVX-512), and ww is the group's 4 products
// repeated in every 128-bit block. The file is compiled without FMA contraction (a fused
// multiply-add rounds once, a multiply then an add twice: the bits would depend on the target).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/film_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "render/film_kernels.h"

HWY_BEFORE_NAMESPACE();
namespace patchlight::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The four lane sums of each quantity, added in lane order, normalized.
HWY_INLINE void FinishPixel(const float* lanesW, const float* lanesX, float* out) {
  float sumW = 0.0f, sumA = 0.0f, sumR = 0.0f, sumG = 0.0f, sumB = 0.0f;
  for (int l = 0; l < 4; ++l) {
    sumW += lanesW[l];
    sumA += lanesX[l];
    sumR += lanesX[4 + l];
    sumG += lanesX[8 + l];
    sumB += lanesX[12 + l];
  }
  WriteNormalized(sumW, sumA, sumR, sumG, sumB, out);
}

#if HWY_TARGET == HWY_SCALAR
// One lane per vector: the same sums, lane by lane.
void ResolvePixel(const SeparableResolveJob& job, int qx, int qy, float* out) {
  float w[4] = {}, x[16] = {};
  for (int ey = 0; ey < job.taps; ++ey) {
    for (int ex = 0; ex < job.taps; ++ex) {
      const size_t q = size_t(qy + ey) * job.regionWidth + size_t(qx + ex);
      const float* wx = job.wx + (q * job.taps + ex) * job.slots;
      const float* wy = job.wy + (q * job.taps + ey) * job.slots;
      const float* ch = job.channels + q * job.slots * 4;
      for (int s0 = 0; s0 < job.slots; s0 += 4, ch += 16) {
        for (int l = 0; l < 4; ++l) {
          const float ww = wx[s0 + l] * wy[s0 + l];
          w[l] += ww;
          for (int c = 0; c < 4; ++c) x[4 * c + l] += ww * ch[4 * c + l];
        }
      }
    }
  }
  FinishPixel(w, x, out);
}
#else
void ResolvePixel(const SeparableResolveJob& job, int qx, int qy, float* out) {
  using D = hn::ScalableTag<float>;
  using V = hn::Vec<D>;
  const D d;
  constexpr size_t kN = hn::MaxLanes(D());
  static_assert(kN >= 4 && 16 % kN == 0, "a vector holds whole groups of 4 lanes");
  constexpr int kVectors = int(16 / kN);
  V sumW = hn::Zero(d);
  V sums[kVectors];
  for (int k = 0; k < kVectors; ++k) sums[k] = hn::Zero(d);
  for (int ey = 0; ey < job.taps; ++ey) {
    for (int ex = 0; ex < job.taps; ++ex) {
      const size_t q = size_t(qy + ey) * job.regionWidth + size_t(qx + ex);
      const float* wx = job.wx + (q * job.taps + ex) * job.slots;
      const float* wy = job.wy + (q * job.taps + ey) * job.slots;
      const float* ch = job.channels + q * job.slots * 4;
      for (int s0 = 0; s0 < job.slots; s0 += 4, ch += 16) {
        const V ww = hn::Mul(hn::LoadDup128(d, wx + s0), hn::LoadDup128(d, wy + s0));
        sumW = hn::Add(sumW, ww);
        for (int k = 0; k < kVectors; ++k)
          sums[k] = hn::Add(sums[k], hn::Mul(ww, hn::LoadU(d, ch + k * kN)));
      }
    }
  }
  HWY_ALIGN float w[kN];
  HWY_ALIGN float x[16];
  hn::Store(sumW, d, w);  // every 128-bit block holds the same 4 lane sums
  for (int k = 0; k < kVectors; ++k) hn::Store(sums[k], d, x + k * kN);
  FinishPixel(w, x, out);
}
#endif

void ResolveSeparableImpl(const SeparableResolveJob& job) {
  for (int j = 0; j < job.height; ++j) {
    float* row = job.out + size_t(j) * job.outStride;
    const std::uint8_t* filtered = job.filtered + size_t(j) * job.width;
    for (int i = 0; i < job.width; ++i) {
      float* out = row + size_t(i) * 4;
      if (filtered[i])
        ResolvePixel(job, job.qx0 + i, job.qy0 + j, out);
      else
        out[0] = out[1] = out[2] = out[3] = 0.0f;
    }
  }
}

// Taps e = 0..taps−1 of the Lanes(d) samples at `offsets`: out[e·slots + lane].
template <class D>
HWY_INLINE void Taps(D d, const SeparableSetupJob& job, const float* table, const float* offsets,
                     float* out) {
  const hn::RebindToSigned<D> di;
  // ((offset − ½) − m + r)·cells, left to right as FilterTable::Taps; Floor is exact, and for
  // these small values its integer is FilterTable's truncate-then-step-down.
  const auto f = hn::Mul(
      hn::Add(hn::Sub(hn::Sub(hn::LoadU(d, offsets), hn::Set(d, 0.5f)), hn::Set(d, job.margin)),
              hn::Set(d, job.radius)),
      hn::Set(d, float(job.cellsPerPixel)));
  const auto step = hn::Set(di, job.cellsPerPixel);
  auto cell = hn::Add(hn::ConvertTo(di, hn::Floor(f)), step);
  if constexpr (hn::MaxLanes(D()) == 1) {
    // One sample: plain loads (a 1-lane gather on x86 would read all four lanes' indices).
    const int c = hn::GetLane(cell);
    for (int e = 0; e < job.taps; ++e)
      out[size_t(e) * job.slots] = table[c + e * job.cellsPerPixel];
  } else {
    for (int e = 0; e < job.taps; ++e, cell = hn::Add(cell, step))
      hn::StoreU(hn::GatherIndex(d, table, cell), d, out + size_t(e) * job.slots);
  }
}

// Coverage (1 hit, 0 background) and colour of the Lanes(d) samples from k, into lanes l.. of
// a group of 4 slots: coverage at group[l], red at group[4 + l], green at 8, blue at 12.
template <class D>
HWY_INLINE void Channels(D d, const SeparableSetupJob& job, size_t k, float* group) {
  const hn::RebindToUnsigned<D> du;
  const auto hit = hn::Ne(hn::LoadU(du, job.id + k), hn::Set(du, SeparableSetupJob::kBackground));
  hn::StoreU(hn::IfThenElseZero(hn::RebindMask(d, hit), hn::Set(d, 1.0f)), d, group);
  hn::Vec<D> r, g, b;
  hn::LoadInterleaved3(d, job.rgb + 3 * k, r, g, b);
  hn::StoreU(r, d, group + 4);
  hn::StoreU(g, d, group + 8);
  hn::StoreU(b, d, group + 12);
}

void SetUpSeparableImpl(const SeparableSetupJob& job) {
  const hn::ScalableTag<float> d;
  const hn::CappedTag<float, 1> d1;
  const int n = int(hn::Lanes(d)), n1 = int(hn::Lanes(d1));
  const int spp = job.spp, slots = job.slots;
  for (size_t q = 0; q < job.samplePixels; ++q) {
    if (!job.used[q]) continue;
    const size_t k0 = q * size_t(spp);
    const size_t tap0 = q * size_t(job.taps) * slots;
    // The weights: whole vectors, then one sample at a time, then the padding.
    int s = 0;
    for (; s + n <= spp; s += n) {
      Taps(d, job, job.xTable, job.x + k0 + s, job.wx + tap0 + s);
      Taps(d, job, job.yTable, job.y + k0 + s, job.wy + tap0 + s);
    }
    for (; s < spp; s += n1) {
      Taps(d1, job, job.xTable, job.x + k0 + s, job.wx + tap0 + s);
      Taps(d1, job, job.yTable, job.y + k0 + s, job.wy + tap0 + s);
    }
    for (int e = 0; e < job.taps; ++e) {
      for (int p = spp; p < slots; ++p) {
        job.wx[tap0 + size_t(e) * slots + p] = 0.0f;
        job.wy[tap0 + size_t(e) * slots + p] = 0.0f;
      }
    }
    // The channels, a group of 4 slots at a time: whole groups four lanes at once (one lane a
    // step on the scalar target), the last partial group a lane at a time, padding zero.
    const hn::CappedTag<float, 4> d4;
    const int n4 = int(hn::Lanes(d4));
    float* group = job.channels + q * size_t(slots) * 4;
    int g0 = 0;
    for (; g0 + 4 <= spp; g0 += 4, group += 16)
      for (int l = 0; l < 4; l += n4) Channels(d4, job, k0 + g0 + l, group + l);
    if (g0 < slots) {
      for (int l = 0; l < 4; ++l) {
        if (g0 + l < spp) {
          Channels(d1, job, k0 + g0 + l, group + l);
        } else {
          for (int c = 0; c < 4; ++c) group[4 * c + l] = 0.0f;
        }
      }
    }
  }
}

std::int64_t FilmTarget() {
  return HWY_TARGET;
}

}  // namespace HWY_NAMESPACE
}  // namespace patchlight::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace patchlight::detail {

HWY_EXPORT(ResolveSeparableImpl);
HWY_EXPORT(SetUpSeparableImpl);
HWY_EXPORT(FilmTarget);

void ResolveSeparable(const SeparableResolveJob& job) {
  HWY_DYNAMIC_DISPATCH(ResolveSeparableImpl)(job);
}

void SetUpSeparable(const SeparableSetupJob& job) {
  HWY_DYNAMIC_DISPATCH(SetUpSeparableImpl)(job);
}

std::vector<std::int64_t> FilmKernelTargets() {
  return hwy::SupportedAndGeneratedTargets();
}

std::int64_t FilmKernelActiveTarget() {
  return HWY_DYNAMIC_DISPATCH(FilmTarget)();
}

}  // namespace patchlight::detail
#endif  // HWY_ONCE
