// patchlight — surfaces: which vector instruction sets this CPU and its operating system run,
// in Google Highway's target bits, detected by patchlight itself (CPUID and XGETBV), and the
// run-time choice every vector kernel (bezier_kernels, phong_batch, the film's and the
// rasterizer's) dispatches by.
//
// Why not Highway's own runtime: Debian's libhwy.so 1.0.3 also holds Highway's nanobenchmark,
// whose static initializer calibrates a timer before main, 4–5 ms of every process on this
// machine's virtual CPU (docs/performance.md, "Start-up"). patchlight needs two functions of
// that library, hwy::SupportedTargets and hwy::GetChosenTarget (HWY_DYNAMIC_DISPATCH calls
// them); surfaces/hwy_runtime.cpp defines both over the detection here, so nothing links
// libhwy.so. The detection asks for every feature a target's code may use, as Highway 1.0.3 and
// later do, or more: a CPU that Highway would give a target gets the same one here, or a lower
// one, never a higher (tests/vector_targets_test.cpp compares the two on the machine it runs on).
#pragma once

#include <cstdint>

namespace patchlight {

/// The Highway targets (HWY_SSSE3, HWY_SSE4, HWY_AVX2, HWY_AVX3, HWY_AVX3_DL, and the emulated
/// HWY_EMU128 and HWY_SCALAR, which always run) that this CPU and operating system run. Detected
/// once; other architectures than x86-64 get the emulated targets and the compiler's baseline.
std::int64_t DetectVectorTargets();

/// Tests and benchmarks: the kernels dispatch as if the CPU ran `targets` only (as
/// hwy::SetSupportedTargetsForTest does); 0 returns to the detected set. Call between kernel
/// calls, from one thread.
void ForceVectorTargetsForTest(std::int64_t targets);

}  // namespace patchlight
