// Detecting the vector units: CPUID's feature flags, then XGETBV for the registers the
// operating system saves on a context switch. Only this file; hwy_runtime.cpp hands the result
// to Highway's dispatch.
#include "surfaces/vector_targets.h"

#include <hwy/detect_targets.h>

#if defined(__x86_64__)
#include <cpuid.h>
#endif

namespace patchlight {
namespace {

#if defined(__x86_64__)

struct Cpuid {
  std::uint32_t eax = 0, ebx = 0, ecx = 0, edx = 0;
};

Cpuid Query(std::uint32_t leaf, std::uint32_t subleaf) {
  Cpuid r;
  __cpuid_count(leaf, subleaf, r.eax, r.ebx, r.ecx, r.edx);
  return r;
}

constexpr bool Bit(std::uint32_t reg, int index) {
  return (reg >> index) & 1u;
}

// The state components the OS saves (XCR0); only valid when CPUID reports OSXSAVE.
std::uint64_t ReadXcr0() {
  std::uint32_t lo = 0, hi = 0;
  __asm__ volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
  return (std::uint64_t(hi) << 32) | lo;
}

std::int64_t DetectX86() {
  const std::uint32_t maxLeaf = Query(0, 0).eax;
  if (maxLeaf < 1) return 0;
  const Cpuid l1 = Query(1, 0);
  const Cpuid l7 = maxLeaf >= 7 ? Query(7, 0) : Cpuid{};
  const bool extended = Query(0x80000000u, 0).eax >= 0x80000001u;
  const Cpuid e1 = extended ? Query(0x80000001u, 0) : Cpuid{};

  // Leaf 1: EDX 25 SSE, 26 SSE2; ECX 0 SSE3, 1 PCLMULQDQ, 9 SSSE3, 12 FMA, 19 SSE4.1,
  // 20 SSE4.2, 22 MOVBE, 23 POPCNT, 25 AES, 27 OSXSAVE, 28 AVX, 29 F16C.
  const bool ssse3 = Bit(l1.edx, 25) && Bit(l1.edx, 26) && Bit(l1.ecx, 0) && Bit(l1.ecx, 9);
  const bool sse4 = ssse3 && Bit(l1.ecx, 19) && Bit(l1.ecx, 20) && Bit(l1.ecx, 1) &&
                    Bit(l1.ecx, 25) && Bit(l1.ecx, 23);
  // Leaf 7 EBX: 3 BMI1, 5 AVX2, 8 BMI2, 16 AVX512F, 17 DQ, 28 CD, 30 BW, 31 VL.
  // Leaf 0x80000001 ECX 5: LZCNT.
  const bool avx2 = sse4 && Bit(l1.ecx, 28) && Bit(l1.ecx, 29) && Bit(l1.ecx, 12) &&
                    Bit(l1.ecx, 22) && Bit(l7.ebx, 5) && Bit(l7.ebx, 3) && Bit(l7.ebx, 8) &&
                    Bit(e1.ecx, 5);
  const bool avx3 = avx2 && Bit(l7.ebx, 16) && Bit(l7.ebx, 17) && Bit(l7.ebx, 28) &&
                    Bit(l7.ebx, 30) && Bit(l7.ebx, 31);
  // Leaf 7 ECX: 1 VBMI, 6 VBMI2, 8 GFNI, 9 VAES, 10 VPCLMULQDQ, 11 VNNI, 12 BITALG,
  // 14 VPOPCNTDQ (Ice Lake's set, Highway's AVX3_DL).
  const bool avx3dl = avx3 && Bit(l7.ecx, 1) && Bit(l7.ecx, 6) && Bit(l7.ecx, 8) &&
                      Bit(l7.ecx, 9) && Bit(l7.ecx, 10) && Bit(l7.ecx, 11) && Bit(l7.ecx, 12) &&
                      Bit(l7.ecx, 14);

  // The wide registers are usable only when the OS saves them: XCR0 bits 1 (XMM) and 2 (YMM)
  // for AVX2, and 5–7 (opmask, the ZMM halves) as well for AVX-512.
  const std::uint64_t xcr0 = Bit(l1.ecx, 27) ? ReadXcr0() : 0;
  const bool ymmSaved = (xcr0 & 0x6) == 0x6;
  const bool zmmSaved = ymmSaved && (xcr0 & 0xe0) == 0xe0;

  std::int64_t bits = 0;
  if (ssse3) bits |= HWY_SSSE3;
  if (sse4) bits |= HWY_SSE4;
  if (avx2 && ymmSaved) bits |= HWY_AVX2;
  if (avx3 && zmmSaved) bits |= HWY_AVX3;
  if (avx3dl && zmmSaved) bits |= HWY_AVX3_DL;
  return bits;
}

#endif  // __x86_64__

}  // namespace

std::int64_t DetectVectorTargets() {
  static const std::int64_t detected = [] {
    // The emulated targets run anywhere; the baseline is what this file was compiled for.
    std::int64_t bits = HWY_SCALAR | HWY_EMU128 | HWY_ENABLED_BASELINE;
#if defined(__x86_64__)
    bits |= DetectX86();
#endif
    return bits;
  }();
  return detected;
}

}  // namespace patchlight
