// Cost follows the screen (render/patch_table.h): patches hidden behind nearer depth are not
// diced and change no pixel, dicing on first need gives the image of dicing everything up front
// whatever the threads and tiles, grids are freed once their tiles are done, and an instanced
// model renders as its copies.
#include "render/camera.h"
#include "render/dicer.h"
#include "render/film.h"
#include "render/rasterizer.h"
#include "render/renderer.h"
#include "render/sample_shading.h"
#include "render/scene/framing.h"
#include "surfaces/bezier_patch.h"
#include "surfaces/builtin_models.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace patchlight {
namespace {

std::shared_ptr<const PatchSet> Teapot() {
  std::string error;
  auto teapot = BuiltinModel("builtin:teapot", &error);
  EXPECT_TRUE(teapot) << error;
  return teapot;
}

// n×n×n teapots 6 × 4.5 × 3 units apart (a teapot is about 6.4 × 4 × 3.2: neighbours touch),
// seen from the front (−y) and a little above, so that the rows behind the first are mostly
// hidden by it.
// `surfaceOf(k)` gives object k's model: one shared model (instances) or a copy each.
template <typename SurfaceOf>
Scene TeapotBlock(int n, SurfaceOf surfaceOf) {
  Scene scene;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        SceneObject obj;
        obj.surface = surfaceOf(int(scene.objects.size()));
        obj.worldFromObject =
            glm::translate(glm::dmat4(1.0), glm::dvec3(6.0 * i, 4.5 * j, 3.0 * k));
        scene.objects.push_back(obj);
      }
  const glm::dvec3 centre(3.0 * (n - 1), 2.25 * (n - 1), 1.5 * (n - 1) + 1.5);
  scene.camera.target = centre;
  scene.camera.eye = centre + glm::dvec3(2.0, -8.0 * n, 1.5 * n);
  scene.camera.fovDegrees = 40.0;
  Light key;
  key.position = glm::vec3(scene.camera.eye + glm::dvec3(-10.0, 0.0, 10.0));
  Light fill;
  fill.type = LightType::Directional;
  fill.direction = glm::vec3(0.3f, 0.8f, -0.5f);
  fill.intensity = glm::vec3(0.3f);
  scene.lights = {key, fill};
  return scene;
}

Scene SharedBlock(int n) {
  const auto teapot = Teapot();
  return TeapotBlock(n, [&](int) { return teapot; });
}

// Dicing everything up front, as the renderer did before patch_table.h: every patch diced with
// culling off (no view culling, no occlusion culling), drawn nearest first (FrontToBack) into one
// tile of the whole image plus the filter margin, shaded and filtered. Images do not depend on
// tiling (render_invariants_test.cpp), so this is the reference Render must equal bit for bit.
// `micropolygons` gets the triangles diced.
Image EagerUnculled(const Scene& scene, const RenderOptions& opt, int64_t* micropolygons) {
  Image image;
  std::string error;
  FilterTable filter;
  if (!FilterTable::Create(opt.filter, opt.filterWidth, &filter, &error)) {
    ADD_FAILURE() << error;
    return image;
  }
  const Camera camera(scene.camera, opt.width, opt.height);
  // Render's DiceOptions (dicer.h's RenderDiceOptions): its near limit scales with the scene.
  DiceOptions dice = RenderDiceOptions(SceneWorldBounds(scene), scene.camera.eye, opt.shadingRate,
                                       opt.Strata(), filter.Margin());
  dice.cull = false;
  std::vector<DicedPatch> diced;
  *micropolygons = 0;
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const SceneObject& obj = scene.objects[o];
    for (int p = 0; p < obj.surface->NumPatches(); ++p) {
      DicedPatch d;
      EXPECT_TRUE(DicePatch(*obj.surface, int(o), p, obj.worldFromObject, camera, dice, &d));
      *micropolygons += int64_t(d.triangles.size());
      if (!d.chunks.empty()) diced.push_back(std::move(d));
    }
  }
  const int m = filter.Margin();
  TileSamples samples;
  samples.Reset({.x0 = -m,
                 .y0 = -m,
                 .width = opt.width + 2 * m,
                 .height = opt.height + 2 * m,
                 .strata = opt.Strata()},
                opt.seed);
  samples.occlusionCulling = false;
  std::vector<const DicedPatch*> patches;
  for (const uint32_t i : FrontToBack(diced)) {
    RasterizePatch(diced[i], uint32_t(patches.size()), float(dice.nearDepth), samples);
    patches.push_back(&diced[i]);
  }
  ShadingSetup setup;
  if (!MakeShadingSetup(scene, camera, opt, scene.lights, &setup, &error)) {
    ADD_FAILURE() << error;
    return image;
  }
  ShadingScratch scratch;
  std::vector<glm::vec3> colour;
  float minDepth = 1e30f, maxDepth = -1e30f;
  ShadeSamples(samples, patches, setup, scratch, colour, 0, 0, opt.width, opt.height, &minDepth,
               &maxDepth);
  image.width = opt.width;
  image.height = opt.height;
  image.rgba.assign(size_t(opt.width) * opt.height * 4, 0.0f);
  FilmScratch film;
  ResolvePixels(samples, colour, filter, 0, 0, opt.width, opt.height, film, &image);
  return image;
}

RenderOptions BlockOptions() {
  RenderOptions opt;
  opt.width = 160;
  opt.height = 96;
  opt.samplesPerPixel = 4;
  opt.shadingRate = 2.0;
  opt.tileSize = 16;
  opt.threads = 2;
  return opt;
}

TEST(ScreenCost, HiddenPatchesAreNotDicedAndChangeNoPixel) {
  // Phong (colour from the visible patch's exact normal) and UV (the visible (u,v) itself):
  // any sample claimed by another patch, or at another (u,v), shows in one of them.
  const Scene scene = SharedBlock(4);
  for (const RenderMode mode : {RenderMode::Phong, RenderMode::UV}) {
    RenderOptions opt = BlockOptions();
    opt.mode = mode;
    std::string error;
    const RenderResult lazy = Render(scene, opt, &error);
    ASSERT_TRUE(lazy) << error;
    int64_t eagerMicropolygons = 0;
    const Image eager = EagerUnculled(scene, opt, &eagerMicropolygons);
    ASSERT_EQ(eager.rgba.size(), lazy.image.rgba.size());
    EXPECT_TRUE(eager.rgba == lazy.image.rgba) << RenderModeName(mode);
    const RenderStats& s = lazy.stats;
    EXPECT_EQ(s.patches, 64 * 32);
    // Every patch in view is hidden or diced (or reaches no tile, at the frame's very edge).
    EXPECT_LE(s.patchesCulled + s.patchesHidden + s.patchesDiced, s.patches);
    // The rows behind the first (seen through the gaps a teapot's outline leaves): measured
    // 542 of 2048 patches hidden, 285 k micropolygons diced against 374 k; at least a sixth
    // hidden and 10% fewer micropolygons leave room for changes to the dicer.
    EXPECT_GT(6 * s.patchesHidden, s.patches) << RenderModeName(mode);
    EXPECT_LT(10 * s.micropolygons, 9 * eagerMicropolygons) << RenderModeName(mode);
    RecordProperty(std::string(RenderModeName(mode)) + "_hidden", s.patchesHidden);
    RecordProperty(std::string(RenderModeName(mode)) + "_diced", s.patchesDiced);
    RecordProperty(std::string(RenderModeName(mode)) + "_micropolygons", int(s.micropolygons));
    RecordProperty(std::string(RenderModeName(mode)) + "_eager", int(eagerMicropolygons));
  }
}

TEST(ScreenCost, HiddenTestHoldsAtTheLimit) {
  // Bounds as tight as they get: flat bilinear squares, seen by an orthographic camera along
  // +y (depth = y + 10, raster x ~ world x, raster y ~ −world z), whose boxes are the squares
  // themselves. A large plane A tilts away slightly (depth 10 at z = −1 to 10.02 at z = 1) and
  // is drawn first (its nearest corner is nearest). Small squares B sit in front of A's nearest
  // point under them by gaps of 1e-4 to 2e-3, where A's depth changes by ~1.4e-3 across a
  // square and its pixel of padding: each is visible, so a hidden test too eager by ~2e-3 (2e-4
  // relative) changes the image. Squares C sit behind A's farthest point under them: those
  // far enough behind (past that change) are skipped undiced.
  constexpr double h = 0.05;  // half a small square's side (2.7 px)
  BezierPatchSet set;
  auto square = [&](double x0, double x1, double z0, double z1, double y0, double y1) {
    // P[i][j]: u along x (j), v along z (i); depth y per row.
    set.Add(BezierPatch(1, 1, {{x0, y0, z0}, {x1, y0, z0}, {x0, y1, z1}, {x1, y1, z1}}));
  };
  auto planeY = [](double z) { return 0.01 * (z + 1.0); };
  square(-1.0, 1.0, -1.0, 1.0, planeY(-1.0), planeY(1.0));
  const double frontGaps[] = {1e-4, 3e-4, 1e-3, 2e-3}, behindGaps[] = {1e-3, 1e-2, 0.05, 0.1};
  int k = 0;
  for (const double z : {-0.6, -0.2, 0.2, 0.6})
    for (const double x : {-0.6, -0.2, 0.2, 0.6}) {
      const double y = k % 2 == 0 ? planeY(z - h) - frontGaps[(k / 2) % 4]
                                  : planeY(z + h) + behindGaps[(k / 2) % 4];
      square(x - h, x + h, z - h, z + h, y, y);
      ++k;
    }
  Scene scene;
  scene.objects.push_back({std::make_shared<const BezierPatchSet>(std::move(set))});
  scene.camera.eye = glm::dvec3(0.0, -10.0, 0.0);
  scene.camera.target = glm::dvec3(0.0);
  scene.camera.up = glm::dvec3(0.0, 0.0, 1.0);
  scene.camera.projection = Projection::Orthographic;
  scene.camera.orthoHeight = 2.4;
  Light light;
  light.type = LightType::Directional;
  light.direction = glm::vec3(0.2f, 1.0f, -0.3f);
  scene.lights = {light};
  for (const RenderMode mode : {RenderMode::UV, RenderMode::Depth}) {
    RenderOptions opt = BlockOptions();
    opt.mode = mode;
    opt.width = opt.height = 128;
    std::string error;
    const RenderResult lazy = Render(scene, opt, &error);
    ASSERT_TRUE(lazy) << error;
    int64_t eagerMicropolygons = 0;
    Image eager = EagerUnculled(scene, opt, &eagerMicropolygons);
    if (mode == RenderMode::Depth) NormalizeDepth(lazy.stats.depthMin, lazy.stats.depthMax, &eager);
    EXPECT_TRUE(eager.rgba == lazy.image.rgba) << RenderModeName(mode);
    // Measured: all 8 squares behind are skipped (a square reaching two tiles only if both
    // hide it), none in front (the image shows each); at least 6 leaves room.
    EXPECT_GE(lazy.stats.patchesHidden, 6) << RenderModeName(mode);
    EXPECT_LE(lazy.stats.patchesHidden, 8) << RenderModeName(mode);
    RecordProperty(std::string(RenderModeName(mode)) + "_hidden", lazy.stats.patchesHidden);
  }
}

TEST(ScreenCost, SameImageAndWorkWhateverThreadsAndTiles) {
  // Which tile dices a patch first depends on the schedule, the grid does not; which patches a
  // tile finds hidden depends on its own samples only. So the image is the same for any threads
  // and tile size, and for one tile size so is every count.
  const Scene scene = SharedBlock(3);
  RenderOptions base = BlockOptions();
  base.threads = 1;
  base.tileSize = 32;
  std::string error;
  const RenderResult ref = Render(scene, base, &error);
  ASSERT_TRUE(ref) << error;
  for (const int threads : {1, 2, 3}) {
    for (const int tileSize : {8, 13, 32, 200}) {
      RenderOptions opt = base;
      opt.threads = threads;
      opt.tileSize = tileSize;
      const RenderResult r = Render(scene, opt, &error);
      ASSERT_TRUE(r) << error;
      EXPECT_TRUE(r.image.rgba == ref.image.rgba) << threads << " threads, tile " << tileSize;
      if (tileSize == base.tileSize) {
        EXPECT_EQ(r.stats.micropolygons, ref.stats.micropolygons) << threads << " threads";
        EXPECT_EQ(r.stats.patchesDiced, ref.stats.patchesDiced) << threads << " threads";
        EXPECT_EQ(r.stats.patchesHidden, ref.stats.patchesHidden) << threads << " threads";
        EXPECT_EQ(r.stats.micropolygonTileOverlaps, ref.stats.micropolygonTileOverlaps);
      }
    }
  }
}

TEST(ScreenCost, GridsLiveOnlyWhileTheirTilesNeedThem) {
  // One thread, 8-px tiles in row order: a grid lives from the first tile of its bin to the
  // last, about two rows of tiles for the patches here, so far fewer grids are alive at once
  // than are diced (measured 300 of 1506 for this view); at most half leaves room. One tile
  // covering the frame keeps every grid until its end, the upper bound.
  const Scene scene = SharedBlock(4);
  RenderOptions opt = BlockOptions();
  opt.threads = 1;
  opt.tileSize = 8;
  std::string error;
  const RenderResult small = Render(scene, opt, &error);
  ASSERT_TRUE(small) << error;
  EXPECT_GT(small.stats.peakLiveGrids, 0);
  EXPECT_LT(2 * small.stats.peakLiveGrids, small.stats.patchesDiced);
  RecordProperty("peakLiveGrids", int(small.stats.peakLiveGrids));
  RecordProperty("patchesDiced", small.stats.patchesDiced);
  opt.tileSize = 1000;
  const RenderResult whole = Render(scene, opt, &error);
  ASSERT_TRUE(whole) << error;
  ASSERT_EQ(whole.stats.tiles, 1);
  EXPECT_LE(whole.stats.peakLiveGrids, whole.stats.patchesDiced);
  EXPECT_GT(whole.stats.peakLiveGrids, small.stats.peakLiveGrids);
}

TEST(ScreenCost, InstancedModelRendersAsItsCopies) {
  // 27 objects referencing one PatchSet against 27 loaded copies: the same image and the same
  // work, bit for bit (nothing in the renderer may key on the model's identity).
  const Scene shared = SharedBlock(3);
  const Scene copies = TeapotBlock(3, [](int) { return Teapot(); });
  ASSERT_NE(copies.objects[0].surface, copies.objects[1].surface);
  ASSERT_EQ(shared.objects[0].surface, shared.objects[1].surface);
  const RenderOptions opt = BlockOptions();
  std::string error;
  const RenderResult a = Render(shared, opt, &error);
  ASSERT_TRUE(a) << error;
  const RenderResult b = Render(copies, opt, &error);
  ASSERT_TRUE(b) << error;
  EXPECT_TRUE(a.image.rgba == b.image.rgba);
  EXPECT_EQ(a.stats.micropolygons, b.stats.micropolygons);
  EXPECT_EQ(a.stats.patchesHidden, b.stats.patchesHidden);
  // The framing of scenes without a camera evaluates each model once and places its points
  // per object: the same camera, bit for bit, as framing the list of every object's points.
  for (const Scene* scene : {&shared, &copies}) {
    const CameraDesc listed = FramePoints(FramingPoints(*scene), 1.6);
    const CameraDesc placed = FrameSceneSurfaces(*scene, 1.6);
    EXPECT_EQ(listed.eye, placed.eye);
    EXPECT_EQ(listed.target, placed.target);
    EXPECT_EQ(listed.orthoHeight, placed.orthoHeight);
  }
}

}  // namespace
}  // namespace patchlight
