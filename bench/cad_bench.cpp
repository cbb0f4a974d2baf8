// CAD parts (tests/data/cad): what patchlight's exact path costs against OpenCASCADE's own
// tessellation. Per part: loading (read, transfer, convert, trim domains: ReadCadFile, the
// module already loaded), a render at 1920x1080 16 spp (framed camera, default lights, plastic,
// all threads), and BRepMesh_IncrementalMesh alone at a linear deflection of 1e-3 of the
// model's diagonal and 0.5 rad (manual time: the module times the mesher call only, not the
// reading). Medians of interleaved repetitions:
//   build/rel/bench/patchlight_bench --benchmark_filter=Cad --benchmark_repetitions=7
//     --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true
#include "render/renderer.h"
#include "shading/materials.h"
#include "surfaces/cad_mesh.h"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

namespace patchlight {
namespace {

const bool kModuleNamed = [] {
  setenv(kCadModuleEnv, PATCHLIGHT_BENCH_CAD_MODULE, 0);
  return true;
}();

std::string Part(const char* name) {
  return std::string(PATCHLIGHT_BENCH_DATA_DIR) + "/cad/" + name;
}

void BM_CadLoad(benchmark::State& state, const char* name) {
  const std::string path = Part(name);
  std::string error;
  if (!ReadCadFile(path, CadReadOptions{}, &error)) return state.SkipWithError(error.c_str());
  for (auto _ : state) {
    std::optional<CadModel> model = ReadCadFile(path, CadReadOptions{}, &error);
    benchmark::DoNotOptimize(model);
  }
}

void BM_CadRender(benchmark::State& state, const char* name) {
  std::string error;
  std::optional<CadModel> model = ReadCadFile(Part(name), CadReadOptions{}, &error);
  if (!model) return state.SkipWithError(error.c_str());
  Scene scene;
  scene.objects.push_back(SceneObject{.surface = model->surface});
  scene.materials = {*FindMaterialPreset("plastic")};
  scene.autoCamera = true;
  const RenderOptions options;  // 1920x1080, 16 spp, all threads
  for (auto _ : state) {
    const RenderResult rendered = Render(scene, options, &error);
    if (rendered.image.width == 0) return state.SkipWithError(error.c_str());
    benchmark::DoNotOptimize(rendered.image.rgba.data());
  }
}

void BM_CadOcctMesh(benchmark::State& state, const char* name) {
  const std::string path = Part(name);
  std::int64_t triangles = 0;
  for (auto _ : state) {
    std::string error;
    auto meshes = MeshCadFile(path, CadMeshOptions{.deflections = {1e-3}}, &error);
    if (!meshes) return state.SkipWithError(error.c_str());
    state.SetIterationTime(meshes->front().meshSeconds);
    triangles = 0;
    for (const CadFaceMesh& f : meshes->front().faces)
      triangles += std::int64_t(f.triangles.size());
  }
  state.counters["triangles"] = double(triangles);
}

#define PATCHLIGHT_CAD_BENCH(part)                                                            \
  BENCHMARK_CAPTURE(BM_CadLoad, part, #part)->Unit(benchmark::kMillisecond)->UseRealTime();   \
  BENCHMARK_CAPTURE(BM_CadRender, part, #part)->Unit(benchmark::kMillisecond)->UseRealTime(); \
  BENCHMARK_CAPTURE(BM_CadOcctMesh, part, #part)->Unit(benchmark::kMillisecond)->UseManualTime()

PATCHLIGHT_CAD_BENCH(screw.step);
PATCHLIGHT_CAD_BENCH(bottle.brep);

}  // namespace
}  // namespace patchlight
