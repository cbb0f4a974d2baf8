// Whole renders of the default teapot scene (1920x1080, 16 spp, the framed camera and the
// default key and fill lights, plastic), in one thread and in all: the shading frequency
// (per pixel vs per sample) and the thread scaling. Each benchmark reports the
// stages of RenderStats as counters (seconds per render, summed over threads for the tile
// stages). Real time, because the tile pass is parallel.
//   build/release/patchlight_bench --benchmark_filter=Render --benchmark_repetitions=5
#include "render/renderer.h"
#include "shading/materials.h"
#include "surfaces/builtin_models.h"
#include "tests/trim_render_shapes.h"

#include <benchmark/benchmark.h>

#include <string>

namespace patchlight {
namespace {

Scene TeapotScene() {
  std::string error;
  Scene scene;
  scene.objects.push_back(SceneObject{.surface = BuiltinModel("builtin:teapot", &error)});
  scene.materials = {*FindMaterialPreset("plastic")};
  scene.autoCamera = true;
  return scene;
}

// Arguments: shade frequency (0 per pixel, 1 per sample), threads (0 = all cores), shading
// rate (micropolygon edge, pixels).
void BM_RenderTeapot(benchmark::State& state) {
  const Scene scene = TeapotScene();
  RenderOptions options;
  options.shade = state.range(0) == 0 ? ShadeFrequency::PerPixel : ShadeFrequency::PerSample;
  options.threads = int(state.range(1));
  options.shadingRate = double(state.range(2));
  RenderStats sum;
  for (auto _ : state) {
    std::string error;
    const RenderResult rendered = Render(scene, options, &error);
    const RenderStats& stats = rendered.stats;
    const Image& image = rendered.image;
    if (image.width == 0) {
      state.SkipWithError(error.c_str());
      return;
    }
    benchmark::DoNotOptimize(image.rgba.data());
    sum.diceSeconds += stats.diceSeconds;
    sum.rasterSeconds += stats.rasterSeconds;
    sum.shadeSeconds += stats.shadeSeconds;
    sum.filterSeconds += stats.filterSeconds;
    sum.threads = stats.threads;
    sum.micropolygonTileOverlaps = stats.micropolygonTileOverlaps;
  }
  const double n = double(state.iterations());
  state.counters["threads"] = sum.threads;
  state.counters["dice_s"] = sum.diceSeconds / n;
  state.counters["raster_s"] = sum.rasterSeconds / n;
  state.counters["shade_s"] = sum.shadeSeconds / n;
  state.counters["filter_s"] = sum.filterSeconds / n;
  // Micropolygons rasterized (summed over the tiles they reach; occlusion culling lowers it).
  state.counters["raster_mp"] = double(sum.micropolygonTileOverlaps);
}
BENCHMARK(BM_RenderTeapot)
    ->ArgNames({"per_sample", "threads", "rate"})
    ->Args({0, 1, 1})
    ->Args({1, 1, 1})
    ->Args({0, 1, 4})
    ->Args({1, 1, 4})
    ->Args({0, 0, 1})
    ->Args({1, 0, 1})
    ->Args({0, 0, 4})
    ->Args({1, 0, 4})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

// The cost of trims: the test plate (20 bilinear patches of one face with three round holes, a
// slot and a square window) with its trims and the same patches untrimmed, framed, default
// lights, 1920x1080, 16 spp, one thread, at shading rates 1 and 4. Compare the two with
// interleaved repetitions (--benchmark_enable_random_interleaving=true) on a busy machine:
//   build/release/bench/patchlight_bench --benchmark_filter=TrimmedPlate
//     --benchmark_repetitions=9 --benchmark_enable_random_interleaving=true
void BM_RenderTrimmedPlate(benchmark::State& state) {
  Scene scene;
  scene.objects.push_back(SceneObject{.surface = TestPlate().Patches(0.0, state.range(0) != 0)});
  scene.materials = {*FindMaterialPreset("plastic")};
  scene.autoCamera = true;
  RenderOptions options;
  options.threads = 1;
  options.shadingRate = double(state.range(1));
  RenderStats sum;
  for (auto _ : state) {
    std::string error;
    const RenderResult rendered = Render(scene, options, &error);
    const RenderStats& stats = rendered.stats;
    if (!rendered) {
      state.SkipWithError(error.c_str());
      return;
    }
    benchmark::DoNotOptimize(rendered.image.rgba.data());
    sum.diceSeconds += stats.diceSeconds;
    sum.rasterSeconds += stats.rasterSeconds;
    sum.shadeSeconds += stats.shadeSeconds;
  }
  const double n = double(state.iterations());
  state.counters["dice_s"] = sum.diceSeconds / n;
  state.counters["raster_s"] = sum.rasterSeconds / n;
  state.counters["shade_s"] = sum.shadeSeconds / n;
}
BENCHMARK(BM_RenderTrimmedPlate)
    ->ArgNames({"trimmed", "rate"})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Args({0, 4})
    ->Args({1, 4})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);

}  // namespace
}  // namespace patchlight
