// Occlusion culling (render/rasterizer.h): skipping the chunks of micropolygons that nearer
// samples already hide never changes the visibility buffer, and it does skip on closed
// surfaces seen from outside.
#include "render/camera.h"
#include "render/dicer.h"
#include "render/rasterizer.h"
#include "surfaces/model_loader.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <random>

namespace patchlight {
namespace {

struct Rasterized {
  TileSamples samples;
  int64_t micropolygons = 0;  // RasterizePatch's count: those actually rasterized
};

// `surface` diced for `camera`, nearest patch first (as Render orders them), rasterized into
// one tile of the whole image with occlusion culling on or off.
Rasterized RasterizeAll(const PatchSet& surface, const Camera& camera, int width, int height,
                        bool occlusion) {
  DiceOptions dice;
  dice.shadingRate = 2.0;
  dice.nearDepth = 1e-6;
  std::vector<DicedPatch> diced;
  for (int p = 0; p < surface.NumPatches(); ++p) {
    DicedPatch d;
    if (DicePatch(surface, 0, p, glm::dmat4(1.0), camera, dice, &d) && !d.chunks.empty())
      diced.push_back(std::move(d));
  }
  Rasterized out;
  out.samples.Reset({.x0 = -1, .y0 = -1, .width = width + 2, .height = height + 2, .strata = 3}, 7);
  out.samples.occlusionCulling = occlusion;
  for (const uint32_t i : FrontToBack(diced))
    out.micropolygons += RasterizePatch(diced[i], i, float(dice.nearDepth), out.samples);
  return out;
}

TEST(OcclusionTest, SkipsHiddenChunksAndNeverChangesVisibility) {
  const std::string models[] = {"builtin:sphere", "builtin:torus", "builtin:teapot"};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const std::string& spec : models) {
    std::string error;
    const LoadedModel m = LoadModel(spec, {}, &error);
    ASSERT_TRUE(m.surface) << error;
    const Bounds3 b = m.surface->Bounds();
    int64_t on = 0, off = 0;
    for (int view = 0; view < 6; ++view) {
      glm::dvec3 dir(unit(rng), unit(rng), unit(rng));
      if (glm::length(dir) < 0.1) dir = glm::dvec3(1, 0, 0);
      CameraDesc desc;
      desc.target = b.Center();
      desc.eye = b.Center() +
                 (1.2 + 0.5 * (unit(rng) + 1.0)) * glm::length(b.Diagonal()) * glm::normalize(dir);
      desc.up = std::abs(glm::normalize(dir).z) > 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
      desc.fovDegrees = 40.0;
      const Camera camera(desc, 320, 240);
      const Rasterized a = RasterizeAll(*m.surface, camera, 320, 240, true);
      const Rasterized c = RasterizeAll(*m.surface, camera, 320, 240, false);
      // Exact: the same visible patch, (u,v) and depth in every sample, bit for bit.
      ASSERT_TRUE(a.samples.id == c.samples.id) << spec << " view " << view;
      ASSERT_TRUE(a.samples.depth == c.samples.depth) << spec << " view " << view;
      ASSERT_TRUE(a.samples.u == c.samples.u && a.samples.v == c.samples.v) << spec;
      on += a.micropolygons;
      off += c.micropolygons;
    }
    RecordProperty(spec + "_rasterized_on", int(on));
    RecordProperty(spec + "_rasterized_off", int(off));
    // It skips something real where nearer patches cover farther ones: measured at 320x240
    // over these 6 views, 26% fewer micropolygons on the sphere and 21% on the teapot, whose
    // far sides lie behind their near sides; only 2.5% on the torus, whose patches each wrap
    // a quarter of the ring, so their chunks' bounds rarely lie wholly over nearer samples.
    // 10% leaves room for other views.
    EXPECT_LE(on, off) << spec;
    if (spec != "builtin:torus") {
      EXPECT_LT(double(on), 0.9 * double(off)) << spec;
    }
  }
}

}  // namespace
}  // namespace patchlight
