// Dicing and rasterization kernels: the teapot's 32 bicubic patches diced for a 1920x1080
// view (micropolygons per second), and one 32×32-pixel, 16-spp tile rasterized from them
// (samples per second), with the CPU's best kernels and with each Highway target forced
// (BM_RasterizeTile/<target>: render/raster_kernels.h). Timing lives here, never in ctest.
// Run: build/release/patchlight_bench
#include "render/camera.h"
#include "render/dicer.h"
#include "render/raster_kernels.h"
#include "render/rasterizer.h"
#include "surfaces/builtin_models.h"
#include "surfaces/vector_targets.h"

#include <benchmark/benchmark.h>
#include <hwy/targets.h>

#include <cstdint>

#include <string>
#include <vector>

namespace patchlight {
namespace {

// The teapot seen from a diagonal above, filling most of a 1920x1080 frame.
Camera TeapotCamera() {
  CameraDesc desc;
  desc.eye = {6.0, -8.0, 6.0};
  desc.target = {0.25, 0.0, 1.3};
  desc.up = {0.0, 0.0, 1.0};
  desc.fovDegrees = 30.0;
  return Camera(desc, 1920, 1080);
}

void BM_DiceTeapot(benchmark::State& state) {
  std::string error;
  auto teapot = BuiltinModel("builtin:teapot", &error);
  const Camera camera = TeapotCamera();
  DiceOptions options;
  int64_t micropolygons = 0;
  DicedPatch diced;
  for (auto _ : state) {
    for (int p = 0; p < teapot->NumPatches(); ++p) {
      DicePatch(*teapot, 0, p, glm::dmat4(1.0), camera, options, &diced);
      micropolygons += int64_t(diced.triangles.size());
      benchmark::DoNotOptimize(diced.vertices.data());
    }
  }
  state.SetItemsProcessed(micropolygons);
  state.counters["micropolygons"] = double(micropolygons) / double(state.iterations());
}
BENCHMARK(BM_DiceTeapot)->Unit(benchmark::kMillisecond);

// target 0: whatever the CPU's best is; otherwise that Highway target, forced.
void BM_RasterizeTile(benchmark::State& state, std::int64_t target) {
  if (target != 0) {
    ForceVectorTargetsForTest(target);
    if (detail::RasterKernelActiveTarget() != target) {
      state.SkipWithError("target not selectable");
      ForceVectorTargetsForTest(0);
      return;
    }
  }
  std::string error;
  auto teapot = BuiltinModel("builtin:teapot", &error);
  const Camera camera = TeapotCamera();
  std::vector<DicedPatch> diced(teapot->NumPatches());
  for (int p = 0; p < teapot->NumPatches(); ++p)
    DicePatch(*teapot, 0, p, glm::dmat4(1.0), camera, DiceOptions{}, &diced[p]);
  // A tile at the image centre (on the body), 32 px plus a 1 px filter margin, 4×4 strata.
  SampleRegion region{.x0 = 943, .y0 = 523, .width = 34, .height = 34, .strata = 4};
  TileSamples samples;
  for (auto _ : state) {
    samples.Reset(region, 0);
    for (uint32_t p = 0; p < diced.size(); ++p) RasterizePatch(diced[p], p, 1e-6f, samples);
    benchmark::DoNotOptimize(samples.depth.data());
  }
  ForceVectorTargetsForTest(0);
  state.SetItemsProcessed(state.iterations() * int64_t(region.NumSamples()));
}
BENCHMARK_CAPTURE(BM_RasterizeTile, best, std::int64_t{0});

// The jitter alone (TileSamples::Reset of a 34x34-pixel region at 16 spp), the per-tile cost
// every render pays before it rasterizes.
void BM_JitterTile(benchmark::State& state) {
  SampleRegion region{.x0 = 943, .y0 = 523, .width = 34, .height = 34, .strata = 4};
  TileSamples samples;
  uint32_t seed = 0;
  for (auto _ : state) {
    samples.Reset(region, seed++);
    benchmark::DoNotOptimize(samples.x.data());
  }
  state.SetItemsProcessed(state.iterations() * int64_t(region.NumSamples()));
}
BENCHMARK(BM_JitterTile);

const bool kRasterTargetsRegistered = [] {
  for (const std::int64_t target : detail::RasterKernelTargets()) {
    const std::string name = std::string("BM_RasterizeTile/") + hwy::TargetName(target);
    benchmark::RegisterBenchmark(name.c_str(), BM_RasterizeTile, target);
  }
  return true;
}();

}  // namespace
}  // namespace patchlight
