// The rasterizer's Highway kernels (render/raster_kernels.h) on every instruction set this
// build has a kernel for and this CPU runs, each forced in turn. The bound is zero everywhere:
// the kernels promise the scalar rule's IEEE operations in its order with no fused
// multiply-add, so a farm of mixed CPUs writes one image.
//  - Jitter: TileSamples::Reset's sample offsets on each target equal SampleOffset (the scalar
//    rule, compiled once for the baseline) bit for bit, for sample counts that fill whole
//    vectors, leave 4-lane remainders and single samples (1, 4, 9, 16, 25, 64 spp).
//  - Coverage: the visibility buffer (depth, id, u, v, micropolygon) of a perspective teapot,
//    a trimmed plate head-on (every sample on a shared edge at one depth: the tie rule) and
//    tilted, is the same bits on every target, over a tile covering the frame and one cut
//    through it, with occlusion culling on. Highway's SCALAR target (one lane: every sample by
//    the scalar rule) is among the targets on any CPU, so each vector target is checked
//    against the scalar rule too.
#include "render/raster_kernels.h"
#include "render/camera.h"
#include "render/dicer.h"
#include "render/rasterizer.h"
#include "surfaces/builtin_models.h"
#include "tests/forced_target.h"
#include "tests/trim_render_shapes.h"

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <bit>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace patchlight {
namespace {

template <class T>
void ExpectSameBits(const std::vector<T>& a, const std::vector<T>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t k = 0; k < a.size(); ++k)
    ASSERT_EQ(std::bit_cast<std::uint32_t>(a[k]), std::bit_cast<std::uint32_t>(b[k]))
        << what << ", sample " << k;
}

TEST(RasterKernelsTest, JitterIsTheScalarRuleOnEveryTarget) {
  const std::vector<std::int64_t> targets = detail::RasterKernelTargets();
  ASSERT_FALSE(targets.empty());
  for (const int strata : {1, 2, 3, 4, 5, 8}) {
    const SampleRegion region{.x0 = -3, .y0 = 17, .width = 11, .height = 6, .strata = strata};
    const std::uint32_t seed = 40u + std::uint32_t(strata);
    for (const std::int64_t target : targets) {
      const ForcedTarget forced(target);
      ASSERT_EQ(detail::RasterKernelActiveTarget(), target) << hwy::TargetName(target);
      TileSamples ts;
      ts.Reset(region, seed);
      const int spp = region.SamplesPerPixel();
      size_t k = 0;
      for (int j = 0; j < region.height; ++j)
        for (int i = 0; i < region.width; ++i)
          for (int s = 0; s < spp; ++s, ++k) {
            const glm::vec2 o = SampleOffset(region.x0 + i, region.y0 + j, s, strata, seed);
            ASSERT_EQ(std::bit_cast<std::uint32_t>(ts.x[k]), std::bit_cast<std::uint32_t>(o.x))
                << hwy::TargetName(target) << ", " << spp << " spp, pixel " << i << "," << j
                << " sample " << s;
            ASSERT_EQ(std::bit_cast<std::uint32_t>(ts.y[k]), std::bit_cast<std::uint32_t>(o.y))
                << hwy::TargetName(target) << ", " << spp << " spp, pixel " << i << "," << j
                << " sample " << s;
          }
    }
  }
}

struct Scene {
  std::string name;
  std::shared_ptr<const PatchSet> surface;
  CameraDesc camera;
};

std::vector<Scene> Scenes() {
  std::vector<Scene> scenes;
  std::string error;
  CameraDesc teapotView;
  teapotView.eye = {4.0, -6.0, 4.0};
  teapotView.target = {0.0, 0.0, 0.8};
  scenes.push_back({"teapot", BuiltinModel("builtin:teapot", &error), teapotView});
  const std::shared_ptr<const PatchSet> plate = TestPlate().Patches(0.0);
  CameraDesc headOn;
  headOn.eye = {0, 0, 10};
  headOn.target = {0, 0, 0};
  headOn.up = {0, 1, 0};
  headOn.projection = Projection::Orthographic;
  headOn.orthoHeight = 4.4;
  scenes.push_back({"trimmed plate head-on", plate, headOn});
  CameraDesc tilted;
  tilted.eye = {1.5, -4.0, 5.0};
  tilted.target = {0, 0, 0};
  tilted.up = {0, 0, 1};
  scenes.push_back({"trimmed plate tilted", plate, tilted});
  return scenes;
}

TEST(RasterKernelsTest, VisibilityIsTheSameBitsOnEveryTarget) {
  const std::vector<std::int64_t> targets = detail::RasterKernelTargets();
  ASSERT_FALSE(targets.empty());
  constexpr int kWidth = 150, kHeight = 120;
  for (const Scene& scene : Scenes()) {
    ASSERT_TRUE(scene.surface) << scene.name;
    const Camera camera(scene.camera, kWidth, kHeight);
    const DiceOptions dice;
    std::vector<DicedPatch> diced;
    int trimmedChunks = 0;
    for (int p = 0; p < scene.surface->NumPatches(); ++p) {
      DicedPatch d;
      if (!DicePatch(*scene.surface, 0, p, glm::dmat4(1.0), camera, dice, &d)) continue;
      for (const MicropolygonChunk& c : d.chunks) trimmedChunks += c.trimmed ? 1 : 0;
      diced.push_back(std::move(d));
    }
    ASSERT_FALSE(diced.empty()) << scene.name;
    if (scene.name != "teapot") {
      EXPECT_GT(trimmedChunks, 0) << scene.name;
    }
    const std::vector<uint32_t> order = FrontToBack(diced);
    for (const int strata : {1, 3, 4, 5}) {
      for (const SampleRegion region :
           {SampleRegion{.x0 = -2, .y0 = -2, .width = kWidth + 4, .height = kHeight + 4},
            SampleRegion{.x0 = 37, .y0 = 21, .width = 29, .height = 23}}) {
        SampleRegion r = region;
        r.strata = strata;
        const std::string what = scene.name + ", " + std::to_string(strata * strata) +
                                 " spp, tile at " + std::to_string(r.x0) + "," +
                                 std::to_string(r.y0);
        TileSamples first;
        std::int64_t firstTarget = 0;
        for (const std::int64_t target : targets) {
          const ForcedTarget forced(target);
          TileSamples ts;
          ts.Reset(r, 5, /*keepTriangles=*/true);
          for (const uint32_t i : order) RasterizePatch(diced[i], i, float(dice.nearDepth), ts);
          if (first.depth.empty()) {
            // Not vacuous: the tile holds hits, and the whole frame's tile misses too (around
            // the teapot, in the plate's holes).
            size_t hits = 0;
            for (const uint32_t id : ts.id) hits += id != kNoHit ? 1 : 0;
            EXPECT_GT(hits, size_t(0)) << what;
            if (r.x0 < 0) {
              EXPECT_LT(hits, ts.id.size()) << what;
            }
            first = std::move(ts);
            firstTarget = target;
            continue;
          }
          const std::string against =
              what + ", " + hwy::TargetName(target) + " against " + hwy::TargetName(firstTarget);
          ExpectSameBits(ts.depth, first.depth, against + ", depth");
          ExpectSameBits(ts.id, first.id, against + ", id");
          ExpectSameBits(ts.u, first.u, against + ", u");
          ExpectSameBits(ts.v, first.v, against + ", v");
          ExpectSameBits(ts.tri, first.tri, against + ", micropolygon");
        }
      }
    }
  }
  std::string names;
  for (const std::int64_t t : targets) names += std::string(" ") + hwy::TargetName(t);
  RecordProperty("targets", names);
}

}  // namespace
}  // namespace patchlight
