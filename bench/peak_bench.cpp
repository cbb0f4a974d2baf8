// The peak floating-point rate of one core, for judging how far a kernel is from it
// (docs/performance.md): a register-resident loop of fused multiply-adds on independent
// accumulator vectors, nothing loaded from memory. Reported as flop/s (an FMA is 2 flops per
// lane). The AVX-512 and AVX2 variants are compiled for their instruction sets with
// target attributes, so the rest of the program stays baseline x86-64, and are skipped at run
// time on a CPU without them.
#include <benchmark/benchmark.h>
#include <immintrin.h>

#include <chrono>
#include <thread>
#include <vector>

namespace {

// 12 independent chains: more than FMA latency (4 cycles on Zen 4/5, Intel) times two pipes, so
// the pipes never wait for a result; 12 + 2 constants fit in 16 registers (AVX2) or 32 (AVX-512).
constexpr int kChains = 12;
constexpr long kStepsPerIteration = 4096;  // FMA steps of every chain per benchmark iteration

// x ← x·a + b converges to b/(1 − a) and never overflows, underflows or turns denormal.
#define PATCHLIGHT_FMA_CHAINS(T, VEC, SET1, FMA, ADD, STOREU)                            \
  const VEC a = SET1(0.999), b = SET1(1e-3);                                             \
  VEC x0 = SET1(0.0), x1 = SET1(0.1), x2 = SET1(0.2), x3 = SET1(0.3), x4 = SET1(0.4),    \
      x5 = SET1(0.5), x6 = SET1(0.6), x7 = SET1(0.7), x8 = SET1(0.8), x9 = SET1(0.9),    \
      x10 = SET1(1.0), x11 = SET1(1.1);                                                  \
  for (long n = 0; n < steps; ++n) {                                                     \
    x0 = FMA(x0, a, b);                                                                  \
    x1 = FMA(x1, a, b);                                                                  \
    x2 = FMA(x2, a, b);                                                                  \
    x3 = FMA(x3, a, b);                                                                  \
    x4 = FMA(x4, a, b);                                                                  \
    x5 = FMA(x5, a, b);                                                                  \
    x6 = FMA(x6, a, b);                                                                  \
    x7 = FMA(x7, a, b);                                                                  \
    x8 = FMA(x8, a, b);                                                                  \
    x9 = FMA(x9, a, b);                                                                  \
    x10 = FMA(x10, a, b);                                                                \
    x11 = FMA(x11, a, b);                                                                \
  }                                                                                      \
  const VEC sum = ADD(ADD(ADD(ADD(x0, x1), ADD(x2, x3)), ADD(ADD(x4, x5), ADD(x6, x7))), \
                      ADD(ADD(x8, x9), ADD(x10, x11)));                                  \
  T lanes[sizeof(VEC) / sizeof(T)];                                                      \
  STOREU(lanes, sum);                                                                    \
  double total = 0.0;                                                                    \
  for (T v : lanes) total += double(v);                                                  \
  return total

// Each returns the sum of its lanes as a double, so no vector crosses into baseline code.
__attribute__((target("avx512f"))) double Avx512Float(long steps) {
  PATCHLIGHT_FMA_CHAINS(float, __m512, _mm512_set1_ps, _mm512_fmadd_ps, _mm512_add_ps,
                        _mm512_storeu_ps);
}
__attribute__((target("avx512f"))) double Avx512Double(long steps) {
  PATCHLIGHT_FMA_CHAINS(double, __m512d, _mm512_set1_pd, _mm512_fmadd_pd, _mm512_add_pd,
                        _mm512_storeu_pd);
}
__attribute__((target("avx2,fma"))) double Avx2Float(long steps) {
  PATCHLIGHT_FMA_CHAINS(float, __m256, _mm256_set1_ps, _mm256_fmadd_ps, _mm256_add_ps,
                        _mm256_storeu_ps);
}
__attribute__((target("avx2,fma"))) double Avx2Double(long steps) {
  PATCHLIGHT_FMA_CHAINS(double, __m256d, _mm256_set1_pd, _mm256_fmadd_pd, _mm256_add_pd,
                        _mm256_storeu_pd);
}
#undef PATCHLIGHT_FMA_CHAINS

// Runs `kernel` (lanes of its vector type) and reports flop/s; skipped without the ISA.
template <class Kernel>
void RunPeak(benchmark::State& state, bool supported, int lanes, Kernel kernel) {
  if (!supported) {
    state.SkipWithError("this CPU lacks the instruction set");
    return;
  }
  // The step count is read through a volatile: GCC finds the kernels pure, and with a constant
  // argument it called one once for the whole loop (4.3 Pflop/s reported). (Not through
  // DoNotOptimize(long&): in BM_SplitFma, with GCC 12, that handed the kernel an address as its
  // count.)
  volatile long steps = kStepsPerIteration;
  for (auto _ : state) {
    double sum = kernel(steps);
    benchmark::DoNotOptimize(sum);
  }
  const double flops = 2.0 * lanes * kChains * double(kStepsPerIteration);
  state.counters["flop/s"] =
      benchmark::Counter(flops * double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_PeakFmaAvx512Float(benchmark::State& state) {
  RunPeak(state, __builtin_cpu_supports("avx512f"), 16, Avx512Float);
}
void BM_PeakFmaAvx512Double(benchmark::State& state) {
  RunPeak(state, __builtin_cpu_supports("avx512f"), 8, Avx512Double);
}
void BM_PeakFmaAvx2Float(benchmark::State& state) {
  RunPeak(state, __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"), 8, Avx2Float);
}
void BM_PeakFmaAvx2Double(benchmark::State& state) {
  RunPeak(state, __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"), 4, Avx2Double);
}
BENCHMARK(BM_PeakFmaAvx512Float);
BENCHMARK(BM_PeakFmaAvx512Double);
BENCHMARK(BM_PeakFmaAvx2Float);
BENCHMARK(BM_PeakFmaAvx2Double);

// What a second core is worth on this machine: a fixed amount of the float loop above (AVX-512
// where the CPU has it, else AVX2) split evenly over range(0) threads, timed by the wall clock
// from the threads' start to the end of the slowest share, thread start-up included as a
// render's tile pass has it. Nothing is shared, nothing is loaded from memory: the flop/s ratio
// of threads:2 to threads:1 is what a perfectly split, FMA-bound job gains from the second
// core, the ceiling to hold issue 16's two-core target against. In a virtual machine it
// moves with what the host runs beside it; compare the two in one run with
// --benchmark_enable_random_interleaving=true --benchmark_repetitions=21.
constexpr long kSplitSteps = 1L << 22;  // 1.6 Gflop with AVX-512: ~8 ms at 205 Gflop/s

void BM_SplitFma(benchmark::State& state) {
  const bool avx512 = __builtin_cpu_supports("avx512f");
  if (!avx512 && !(__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))) {
    state.SkipWithError("this CPU lacks AVX2 and FMA");
    return;
  }
  const int threads = int(state.range(0));
  const long share = kSplitSteps / threads;
  auto kernel = [avx512](long steps) { return avx512 ? Avx512Float(steps) : Avx2Float(steps); };
  std::vector<double> sums(static_cast<size_t>(threads));
  volatile long opaque = share;  // as in RunPeak
  for (auto _ : state) {
    const long steps = opaque;
    const auto start = std::chrono::steady_clock::now();
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t)
      pool.emplace_back([&, t] { sums[size_t(t)] = kernel(steps); });
    sums[0] = kernel(steps);
    for (std::thread& th : pool) th.join();
    state.SetIterationTime(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    benchmark::DoNotOptimize(sums.data());
  }
  const double flops = 2.0 * (avx512 ? 16 : 8) * kChains * double(share) * threads;
  state.counters["flop/s"] =
      benchmark::Counter(flops * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SplitFma)->ArgName("threads")->Arg(1)->Arg(2)->UseManualTime();

}  // namespace
