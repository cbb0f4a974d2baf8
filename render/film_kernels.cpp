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

std::int64_t FilmTarget() {
  return HWY_TARGET;
}

}  // namespace HWY_NAMESPACE
}  // namespace patchlight::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace patchlight::detail {

HWY_EXPORT(ResolveSeparableImpl);
HWY_EXPORT(FilmTarget);

void ResolveSeparable(const SeparableResolveJob& job) {
  HWY_DYNAMIC_DISPATCH(ResolveSeparableImpl)(job);
}

std::vector<std::int64_t> FilmKernelTargets() {
  return hwy::SupportedAndGeneratedTargets();
}

std::int64_t FilmKernelActiveTarget() {
  return HWY_DYNAMIC_DISPATCH(FilmTarget)();
}

}  // namespace patchlight::detail
#endif  // HWY_ONCE
