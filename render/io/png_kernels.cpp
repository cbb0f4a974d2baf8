// The PNG writer's row filters (render/io/png_kernels.h), compiled once per Highway target
// (foreach_target.h re-includes this file with HWY_TARGET set to each instruction set) and
// dispatched at run time. Bytes are widened to 16-bit lanes, where a + b and the Paeth
// distances fit: integer arithmetic, so every target gives the scalar rule's integers.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "render/io/png_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "render/io/png_kernels.h"

HWY_BEFORE_NAMESPACE();
namespace patchlight::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D16 = hn::ScalableTag<int16_t>;
using D8 = hn::Rebind<uint8_t, D16>;  // as many bytes as D16 has lanes
using V16 = hn::Vec<D16>;

// The five filters' residuals (mod 256, in 0..255 after the mask) of the bytes at i, i ≥ bpp.
struct Residuals {
  V16 r[kPngFilterTypes];
};

HWY_INLINE Residuals ResidualsAt(const uint8_t* row, const uint8_t* prev, size_t i, size_t bpp) {
  const D16 d;
  const D8 d8;
  const V16 x = hn::PromoteTo(d, hn::LoadU(d8, row + i));
  const V16 a = hn::PromoteTo(d, hn::LoadU(d8, row + i - bpp));
  const V16 b = hn::PromoteTo(d, hn::LoadU(d8, prev + i));
  const V16 c = hn::PromoteTo(d, hn::LoadU(d8, prev + i - bpp));
  // Paeth with p = a + b − c: |p − a| = |b − c|, |p − b| = |a − c|, |p − c| = |a + b − 2c|.
  const V16 pa = hn::Abs(hn::Sub(b, c)), pb = hn::Abs(hn::Sub(a, c));
  const V16 pc = hn::Abs(hn::Sub(hn::Add(a, b), hn::Add(c, c)));
  const auto pickA = hn::And(hn::Not(hn::Gt(pa, pb)), hn::Not(hn::Gt(pa, pc)));
  const V16 paeth = hn::IfThenElse(pickA, a, hn::IfThenElse(hn::Gt(pb, pc), c, b));
  const V16 byte = hn::Set(d, 0xFF);
  Residuals out;
  out.r[0] = x;
  out.r[1] = hn::And(hn::Sub(x, a), byte);
  out.r[2] = hn::And(hn::Sub(x, b), byte);
  out.r[3] = hn::And(hn::Sub(x, hn::ShiftRight<1>(hn::Add(a, b))), byte);
  out.r[4] = hn::And(hn::Sub(x, paeth), byte);
  return out;
}

std::array<uint64_t, kPngFilterTypes> SumsImpl(const uint8_t* row, const uint8_t* prev, size_t n,
                                               size_t bpp) {
  const D16 d;
  const size_t lanes = hn::Lanes(d);
  std::array<uint64_t, kPngFilterTypes> sums{};
  size_t i = 0;
  for (; i < n && i < bpp; ++i) AddPngResiduals(row, prev, i, bpp, sums);  // a = c = 0
  // |residual as a signed byte| ≤ 128, so a 16-bit lane holds 255 of them: flush that often.
  const V16 half = hn::Set(d, 128), full = hn::Set(d, 256);
  HWY_ALIGN int16_t lane[hn::MaxLanes(D16())];
  while (i + lanes <= n) {
    V16 acc[kPngFilterTypes];
    for (V16& v : acc) v = hn::Zero(d);
    for (int k = 0; k < 255 && i + lanes <= n; ++k, i += lanes) {
      const Residuals r = ResidualsAt(row, prev, i, bpp);
      for (int type = 0; type < kPngFilterTypes; ++type) {
        const V16 s = r.r[type];
        acc[type] = hn::Add(acc[type], hn::IfThenElse(hn::Lt(s, half), s, hn::Sub(full, s)));
      }
    }
    for (int type = 0; type < kPngFilterTypes; ++type) {
      hn::Store(acc[type], d, lane);
      for (size_t l = 0; l < lanes; ++l) sums[size_t(type)] += uint64_t(lane[l]);
    }
  }
  for (; i < n; ++i) AddPngResiduals(row, prev, i, bpp, sums);
  return sums;
}

void RowImpl(int type, const uint8_t* row, const uint8_t* prev, size_t n, size_t bpp,
             uint8_t* out) {
  const D16 d;
  const D8 d8;
  const size_t lanes = hn::Lanes(d);
  size_t i = 0;
  for (; i < n && i < bpp; ++i) out[i] = PngResidual(type, row, prev, i, bpp);
  for (; i + lanes <= n; i += lanes)
    hn::StoreU(hn::DemoteTo(d8, ResidualsAt(row, prev, i, bpp).r[type]), d8, out + i);
  for (; i < n; ++i) out[i] = PngResidual(type, row, prev, i, bpp);
}

int64_t FilterTarget() {
  return HWY_TARGET;
}

}  // namespace HWY_NAMESPACE
}  // namespace patchlight::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace patchlight::detail {

HWY_EXPORT(SumsImpl);
HWY_EXPORT(RowImpl);
HWY_EXPORT(FilterTarget);

std::array<uint64_t, kPngFilterTypes> PngFilterSums(const uint8_t* row, const uint8_t* prev,
                                                    size_t n, size_t bpp) {
  return HWY_DYNAMIC_DISPATCH(SumsImpl)(row, prev, n, bpp);
}

void PngFilterRow(int type, const uint8_t* row, const uint8_t* prev, size_t n, size_t bpp,
                  uint8_t* out) {
  HWY_DYNAMIC_DISPATCH(RowImpl)(type, row, prev, n, bpp, out);
}

std::vector<int64_t> PngFilterTargets() {
  return hwy::SupportedAndGeneratedTargets();
}

int64_t PngFilterActiveTarget() {
  return HWY_DYNAMIC_DISPATCH(FilterTarget)();
}

}  // namespace patchlight::detail
#endif  // HWY_ONCE
