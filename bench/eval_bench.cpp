// Evaluation kernels, in points per second: position + derivatives + exact normal of the
// teapot's bicubic patches, the vector kernels per instruction set and patch kind, the float
// rows per-sample shading reads (the shading pass's hot call), and the Phong model per point
// (scalar, and batched per instruction set).
// Timing lives here, never in ctest. Run: build/release/bench/patchlight_bench
#include "shading/phong.h"
#include "shading/phong_batch.h"
#include "surfaces/bezier_kernels.h"
#include "surfaces/builtin_models.h"
#include "surfaces/vector_targets.h"

#include <benchmark/benchmark.h>
#include <hwy/targets.h>
#include <glm/geometric.hpp>

#include <random>
#include <string>
#include <vector>

namespace patchlight {
namespace {

// A batch of uniformly random (u,v), as a tile's visible samples of one patch would be.
std::vector<glm::dvec2> RandomUV(int n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<glm::dvec2> uv(n);
  for (glm::dvec2& p : uv) p = glm::dvec2(unit(rng), unit(rng));
  return uv;
}

void BM_BicubicEvaluateBatch(benchmark::State& state) {
  std::string error;
  auto teapot = BuiltinModel("builtin:teapot", &error);
  const int batch = int(state.range(0));
  std::vector<glm::dvec2> uv = RandomUV(batch);
  std::vector<SurfaceSample> out(batch);
  int patch = 0;
  for (auto _ : state) {
    teapot->Evaluate(patch, uv, out);
    benchmark::DoNotOptimize(out.data());
    patch = (patch + 1) % teapot->NumPatches();
  }
  state.SetItemsProcessed(state.iterations() * batch);
}
BENCHMARK(BM_BicubicEvaluateBatch)->Arg(1)->Arg(16)->Arg(256);

// Double-precision flops of one point of a degree m×n patch with c = 3 (polynomial) or 4
// (rational, homogeneous) coordinates, counted on the kernels' arithmetic as executed
// (surfaces/bezier_kernels.cpp; compares and selects are not counted). Every sum starts from
// its first term, so a sum of k products is k multiplies and k − 1 additions:
//   row sums Σ_j B_j·H_ij and Σ_j B_j'·H_ij: 2 sums × c × (n+1) rows × ((m+1) + m);
//   folding the rows in v into P, ∂P/∂u, ∂P/∂v: 3 × c × ((n+1) + n);
//   each basis of degree k ≥ 2 with its derivative: s = 1 − t, 3l − 1 flops at each level
//   l = 2..k of the recurrence, 2 per derivative entry, less what the compiler folds exactly
//   (level 1's products by one, one of s·t and t·s, the final "B − 0"): 3k(k+1)/2 + k − 1,
//   20 for the cubic (whose closed form has the same operations);
//   the quotient rule (rational): 3 divisions + 6 × (multiply, subtract, divide);
//   cross product 9, three squared lengths 15, the degeneracy product 2, normalization 5.
// Bicubic polynomial: 168 + 63 + 2·20 + 31 = 302. (Until December 2026 this counted 334,
// additions to the zero the sums no longer start from included.)
double FlopsPerPoint(int m, int n, bool rational) {
  const int c = rational ? 4 : 3;
  auto basis = [](int k) { return 3 * k * (k + 1) / 2 + k - 1; };
  return 2.0 * c * (n + 1) * (2 * m + 1) + 3.0 * c * (2 * n + 1) + basis(m) + basis(n) +
         (rational ? 21 : 0) + 31;
}

// Random nets in [-1,1]³ (weights in [0.3, 3] when rational), as test models would be.
std::vector<BezierPatch> RandomPatches(int degree, bool rational) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> coord(-1.0, 1.0), weight(0.3, 3.0);
  std::vector<BezierPatch> patches;
  for (int p = 0; p < 16; ++p) {
    std::vector<glm::dvec3> pts;
    std::vector<double> w;
    for (int k = 0; k < (degree + 1) * (degree + 1); ++k) {
      pts.emplace_back(coord(rng), coord(rng), coord(rng));
      if (rational) w.push_back(weight(rng));
    }
    patches.emplace_back(degree, degree, std::move(pts), std::move(w));
  }
  return patches;
}

// Forces `target` on the Bézier kernels (as the tests force it); false, with the benchmark
// skipped and nothing forced, where this CPU cannot select it.
bool ForceKernelTarget(benchmark::State& state, std::int64_t target) {
  ForceVectorTargetsForTest(target);
  if (detail::BezierKernelActiveTarget() == target) return true;
  state.SkipWithError("target not selectable");
  ForceVectorTargetsForTest(0);
  return false;
}

// evaluate(patch) once per iteration, cycling through the patches.
template <class Evaluate>
void CyclePatches(benchmark::State& state, const std::vector<BezierPatch>& patches,
                  Evaluate&& evaluate) {
  size_t patch = 0;
  for (auto _ : state) {
    evaluate(patches[patch]);
    patch = (patch + 1) % patches.size();
  }
}

// One kernel kind on one instruction set (forced as the tests force it), batches of
// `range(0)` points: points/s per core (items_per_second) and flop/s by FlopsPerPoint, to set
// beside BM_PeakFma*Double of the same run.
void BM_BezierKernel(benchmark::State& state, std::int64_t target, std::string kind) {
  std::vector<BezierPatch> patches;
  if (kind == "bicubic") {
    std::string error;
    patches = BuiltinModel("builtin:teapot", &error)->Patches();
  } else if (kind == "bicubic_rational") {
    patches = RandomPatches(3, true);
  } else if (kind == "quintic") {
    patches = RandomPatches(5, false);
  } else {
    patches = RandomPatches(5, true);
  }
  const int batch = int(state.range(0));
  std::vector<glm::dvec2> uv = RandomUV(batch);
  std::vector<SurfaceSample> out(batch);
  if (!ForceKernelTarget(state, target)) return;
  CyclePatches(state, patches, [&](const BezierPatch& p) {
    p.Evaluate(uv, out);
    benchmark::DoNotOptimize(out.data());
  });
  ForceVectorTargetsForTest(0);
  const BezierPatch& p = patches[0];
  const double points = double(state.iterations()) * batch;
  state.SetItemsProcessed(int64_t(points));
  state.counters["flop/s"] =
      benchmark::Counter(points * FlopsPerPoint(p.DegreeU(), p.DegreeV(), p.IsRational()),
                         benchmark::Counter::kIsRate);
}

// Registered per instruction set this CPU runs: BM_BezierKernel/AVX3/bicubic/256, ...
[[maybe_unused]] const bool kKernelBenchmarks = [] {
  for (std::int64_t target : detail::BezierKernelTargets()) {
    for (const char* kind : {"bicubic", "bicubic_rational", "quintic", "quintic_rational"}) {
      const std::string name =
          "BM_BezierKernel/" + detail::BezierKernelTargetName(target) + "/" + kind;
      benchmark::RegisterBenchmark(name.c_str(), BM_BezierKernel, target, std::string(kind))
          ->Arg(256)
          ->Arg(4096);
    }
  }
  return true;
}();

// The per-sample shading's call (PatchSet::EvaluateRows, float rows: EvaluateBezierShadingRows)
// on one instruction set: the teapot's patches, batches of 256 (a tile's group of one patch),
// points/s per core. Against BM_BezierKernel/<target>/bicubic/256, the double kernel's whole
// samples, it shows what float lanes buy.
void BM_BezierShadingRows(benchmark::State& state, std::int64_t target) {
  std::string error;
  const std::vector<BezierPatch> patches = BuiltinModel("builtin:teapot", &error)->Patches();
  constexpr int kBatch = 256;
  const std::vector<glm::dvec2> uv = RandomUV(kBatch);
  std::vector<float> rows(kSampleRows * kBatch);
  if (!ForceKernelTarget(state, target)) return;
  CyclePatches(state, patches, [&](const BezierPatch& p) {
    p.EvaluateRows(uv, rows.data(), kBatch);
    benchmark::DoNotOptimize(rows.data());
  });
  ForceVectorTargetsForTest(0);
  state.SetItemsProcessed(state.iterations() * kBatch);
}

[[maybe_unused]] const bool kShadingRowsBenchmarks = [] {
  for (std::int64_t target : detail::BezierKernelTargets()) {
    const std::string name = "BM_BezierShadingRows/" + detail::BezierKernelTargetName(target);
    benchmark::RegisterBenchmark(name.c_str(), BM_BezierShadingRows, target);
  }
  return true;
}();

// A key point light and a fill directional light, plastic (the default scene's kind), at 1024
// points of a gently curved sheet.
std::vector<Light> PhongBenchLights() {
  std::vector<Light> lights(2);
  lights[0].position = glm::vec3(-4.0f, -6.0f, 8.0f);
  lights[1].type = LightType::Directional;
  lights[1].direction = glm::normalize(glm::vec3(-1.0f, 1.0f, 0.5f));
  lights[1].intensity = glm::vec3(0.3f);
  return lights;
}

std::vector<ShadingPoint> PhongBenchPoints() {
  std::vector<glm::dvec2> uv = RandomUV(1024);
  std::vector<ShadingPoint> points(uv.size());
  for (size_t k = 0; k < uv.size(); ++k) {
    glm::vec3 n = glm::normalize(glm::vec3(uv[k].x - 0.5, uv[k].y - 0.5, 1.0));
    points[k] = {glm::vec3(uv[k].x, uv[k].y, 0.0), n, glm::normalize(glm::vec3(0.2f, -0.3f, 1.0f))};
  }
  return points;
}

void BM_PhongShade(benchmark::State& state) {
  Material material;
  const std::vector<Light> lights = PhongBenchLights();
  const std::vector<ShadingPoint> points = PhongBenchPoints();
  for (auto _ : state) {
    glm::vec3 sum(0.0f);
    for (const ShadingPoint& p : points) sum += Shade(p, material, lights, glm::vec3(0.2f));
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * int64_t(points.size()));
}
BENCHMARK(BM_PhongShade);

// The same points through ShadeBatch (shading/phong_batch.h) on one Highway target, from the
// rows the shading pass hands it.
void BM_PhongShadeBatch(benchmark::State& state, std::int64_t target) {
  ForceVectorTargetsForTest(target);
  Material material;
  std::vector<PreparedLight> lights;
  for (const Light& l : PhongBenchLights()) lights.push_back(PrepareLight(l));
  const std::vector<ShadingPoint> points = PhongBenchPoints();
  const size_t n = points.size();
  std::vector<float> rows(kShadingRows * n), rgb(3 * n);
  for (size_t k = 0; k < n; ++k) {
    const ShadingPoint& p = points[k];
    const float v[kShadingRows] = {p.P.x, p.P.y, p.P.z, p.N.x, p.N.y, p.N.z, p.V.x, p.V.y, p.V.z};
    for (int c = 0; c < kShadingRows; ++c) rows[c * n + k] = v[c];
  }
  for (auto _ : state) {
    ShadeBatch(rows.data(), n, n, material, lights, glm::vec3(0.2f), rgb.data(), n);
    benchmark::DoNotOptimize(rgb.data());
  }
  state.SetItemsProcessed(state.iterations() * int64_t(n));
  ForceVectorTargetsForTest(0);
}

const bool kPhongBatchBenchmarks = [] {
  for (std::int64_t target : detail::PhongBatchTargets()) {
    const std::string name = "BM_PhongShadeBatch/" + detail::PhongBatchTargetName(target);
    benchmark::RegisterBenchmark(name.c_str(), BM_PhongShadeBatch, target);
  }
  return true;
}();

}  // namespace
}  // namespace patchlight
