// The cost map (RenderOptions::recordCosts): recording changes no pixel, its per-tile counts add
// up to the render's totals, and its patch ranges name exactly the tiles that have work.
// bench/scaling_sim.py computes the scaling figures from these fields, so they must be exact.
#include "render/renderer.h"
#include "shading/materials.h"
#include "surfaces/builtin_models.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace patchlight {
namespace {

Scene Teapot() {
  std::string error;
  Scene scene;
  scene.objects.push_back(SceneObject{.surface = BuiltinModel("builtin:teapot", &error)});
  scene.materials = {*FindMaterialPreset("plastic")};
  scene.autoCamera = true;
  return scene;
}

RenderOptions SmallOptions() {
  RenderOptions o;
  o.width = 200;  // not a multiple of the tile size: partial tiles at the right and bottom
  o.height = 120;
  o.samplesPerPixel = 4;
  o.tileSize = 16;
  o.threads = 2;
  return o;
}

// The stats of the small teapot rendered with the cost map (tiles 0 if the render failed).
RenderStats CostedRender() {
  RenderOptions options = SmallOptions();
  options.recordCosts = true;
  std::string error;
  const RenderResult r = Render(Teapot(), options, &error);
  EXPECT_TRUE(r) << error;
  return r.stats;
}

TEST(RenderCosts, OffByDefaultAndChangesNoPixel) {
  const Scene scene = Teapot();
  RenderOptions options = SmallOptions();
  std::string error;
  const RenderResult plain = Render(scene, options, &error);
  ASSERT_TRUE(plain) << error;
  EXPECT_TRUE(plain.stats.tileCosts.empty());
  EXPECT_TRUE(plain.stats.patchTiles.empty());
  options.recordCosts = true;
  const RenderResult recorded = Render(scene, options, &error);
  ASSERT_TRUE(recorded) << error;
  EXPECT_EQ(plain.image.rgba, recorded.image.rgba);  // bit for bit
}

TEST(RenderCosts, CountsAddUpToTheTotals) {
  const RenderStats s = CostedRender();
  ASSERT_GT(s.tiles, 0);
  ASSERT_EQ(s.tileSize, 16);
  ASSERT_EQ(s.tilesX, (200 + 15) / 16);
  ASSERT_EQ(int(s.tileCosts.size()), s.tiles);
  ASSERT_EQ(int(s.patchTiles.size()), s.patches);
  int64_t shaded = 0, overlaps = 0, micropolygons = 0;
  for (const TileCost& c : s.tileCosts) {
    EXPECT_GE(c.seconds, 0.0);
    EXPECT_GE(c.cpuSeconds, 0.0);
    shaded += c.samplesShaded;
    overlaps += c.overlaps;
  }
  for (const PatchTiles& p : s.patchTiles) micropolygons += p.micropolygons;
  EXPECT_EQ(shaded, s.samplesShaded);
  EXPECT_EQ(overlaps, s.micropolygonTileOverlaps);
  EXPECT_EQ(micropolygons, s.micropolygons);
  EXPECT_GT(overlaps, 0);
}

TEST(RenderCosts, PatchRangesNameTheTilesWithWork) {
  const RenderStats s = CostedRender();
  ASSERT_GT(s.tiles, 0);
  const int tilesY = s.tiles / s.tilesX;
  std::vector<int> reached(s.tileCosts.size(), 0);
  for (const PatchTiles& p : s.patchTiles) {
    if (p.tx0 > p.tx1) continue;
    ASSERT_GE(p.tx0, 0);
    ASSERT_GE(p.ty0, 0);
    ASSERT_LT(p.tx1, s.tilesX);
    ASSERT_LT(p.ty1, tilesY);
    for (int ty = p.ty0; ty <= p.ty1; ++ty)
      for (int tx = p.tx0; tx <= p.tx1; ++tx) ++reached[size_t(ty) * s.tilesX + tx];
  }
  int empty = 0;
  for (size_t t = 0; t < reached.size(); ++t) {
    if (reached[t] > 0) continue;
    ++empty;
    // No patch reaches it: the tile pass skips it, so nothing was rasterized, shaded or timed.
    EXPECT_EQ(s.tileCosts[t].overlaps, 0) << "tile " << t;
    EXPECT_EQ(s.tileCosts[t].samplesShaded, 0) << "tile " << t;
    EXPECT_EQ(s.tileCosts[t].seconds, 0.0) << "tile " << t;
  }
  EXPECT_GT(empty, 0);  // the framed teapot leaves background tiles at the corners
  for (size_t t = 0; t < reached.size(); ++t) {
    if (s.tileCosts[t].overlaps > 0) {
      EXPECT_GT(reached[t], 0) << "tile " << t;
    }
  }
}

}  // namespace
}  // namespace patchlight
