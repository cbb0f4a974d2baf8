// Trimmed surfaces through the dicer and the rasterizer: the covered area and every sample
// against the closed form, what lies behind a hole, watertight trim edges of a closed solid,
// and untrimmed renders unchanged by the trim machinery.
#include "render/camera.h"
#include "render/dicer.h"
#include "render/rasterizer.h"
#include "render/renderer.h"
#include "surfaces/analytic_surfaces.h"
#include "surfaces/builtin_models.h"
#include "surfaces/composite_patch_set.h"
#include "tests/raster_frame.h"
#include "tests/trim_render_shapes.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace patchlight {
namespace {

CameraDesc TopDown(double orthoHeight) {
  CameraDesc c;
  c.eye = {0, 0, 10};
  c.target = {0, 0, 0};
  c.up = {0, 1, 0};
  c.projection = Projection::Orthographic;
  c.orthoHeight = orthoHeight;
  return c;
}

// The plate seen head-on, orthographic, 4×4 samples a pixel, at 54.5 px per face unit.
struct PlateFrame {
  static constexpr int kWidth = 300, kHeight = 240, kStrata = 4;
  TestPlate plate;
  Camera camera{TopDown(4.4), kWidth, kHeight};
  double pixelsPerUnit = camera.PixelsPerUnit();
  // The face (U,V) under raster point (x, y): x right, y down, the plate centred.
  glm::dvec2 FaceAt(double x, double y) const {
    return glm::dvec2((x - 0.5 * kWidth) / pixelsPerUnit + 0.5 * TestPlate::kWidth,
                      -(y - 0.5 * kHeight) / pixelsPerUnit + 0.5 * TestPlate::kHeight);
  }
};

struct PlateCount {
  double coveredPixels = 0.0;  // hits / samples per pixel
  int64_t wrong = 0;           // samples farther than the margin from every boundary, misjudged
  int64_t checked = 0;
};

PlateCount CountPlate(const PlateFrame& f, const TileSamples& ts, double marginFace) {
  PlateCount count;
  const int spp = ts.region.SamplesPerPixel();
  int64_t hits = 0;
  for (int y = 0; y < PlateFrame::kHeight; ++y)
    for (int x = 0; x < PlateFrame::kWidth; ++x)
      for (int s = 0; s < spp; ++s) {
        const size_t k = (size_t(y) * PlateFrame::kWidth + x) * spp + s;
        const bool hit = ts.id[k] != kNoHit;
        hits += hit;
        const glm::dvec2 uv = f.FaceAt(x + ts.x[k], y + ts.y[k]);
        if (f.plate.BoundaryDistance(uv) <= marginFace) continue;
        ++count.checked;
        count.wrong += hit != f.plate.Inside(uv);
      }
  count.coveredPixels = double(hits) / spp;
  return count;
}

// Standard deviation bound of a stratified jittered area estimate, in pixels: only strata a
// boundary crosses vary, each by a Bernoulli sample (variance ≤ 1/4); a curve L pixels long
// crosses at most 2·L·strata strata of side 1/strata.
double AreaNoise(double boundaryPixels, int strata) {
  const double spp = double(strata) * strata;
  return std::sqrt(2.0 * boundaryPixels * strata / 4.0) / spp;
}

TEST(TrimRenderTest, PlateCoversItsAnalyticArea) {
  const PlateFrame f;
  const std::shared_ptr<const PatchSet> set = f.plate.Patches(0.0);
  const double ppu = f.pixelsPerUnit;
  const double area = f.plate.Area() * ppu * ppu;
  const double holes = f.plate.HolePerimeter() * ppu;
  const double noise = AreaNoise(holes + TestPlate::OuterPerimeter() * ppu, PlateFrame::kStrata);
  ASSERT_LT(noise, 5.0);  // the bound is tight enough to see the band below (0.05 · holes)

  // Exact trims (no band): the area within 5σ of the closed form, and every sample farther
  // than 1e-3 face units (0.05 px) from a boundary on the right side of it: the interpolated
  // (u,v) of a plane seen head-on is exact but for float rounding (~1e-6 units).
  int culled = 0;
  const TileSamples exact =
      RasterizeFrame(*set, f.camera, DiceOptions{.trimBand = 0.0}, PlateFrame::kStrata, &culled);
  const PlateCount e = CountPlate(f, exact, 1e-3);
  EXPECT_NEAR(e.coveredPixels, area, 5.0 * noise);
  EXPECT_EQ(e.wrong, 0) << "of " << e.checked;
  EXPECT_GT(e.checked, int64_t(0.9 * PlateFrame::kWidth * PlateFrame::kHeight * 16));
  EXPECT_EQ(culled, 1);  // the span inside the square window is not diced

  // The default band: the kept side grows past each hole's curve by band px (up to 1.25 ×,
  // TrimDomain::NearCurve), the outer edge not at all (no micropolygon lies beyond it).
  const DiceOptions dice;
  const TileSamples banded = RasterizeFrame(*set, f.camera, dice, PlateFrame::kStrata);
  const double bandFace = 1.25 * dice.trimBand / ppu;
  const PlateCount b = CountPlate(f, banded, bandFace + 1e-3);
  EXPECT_EQ(b.wrong, 0) << "of " << b.checked;
  EXPECT_GT(b.coveredPixels, area + dice.trimBand * holes - 5.0 * noise);
  EXPECT_LT(b.coveredPixels, area + 1.25 * dice.trimBand * holes + 5.0 * noise);
}

TEST(TrimRenderTest, WhatLiesBehindAHoleShowsThroughIt) {
  // The plate at z = 1 (green) over a red plane at z = 0; head-on, every hole's centre shows
  // red, the plate's solid parts green, in either object order (depth decides, not order).
  const PlateFrame f;
  for (int order = 0; order < 2; ++order) {
    Scene scene;
    SceneObject plate{f.plate.Patches(1.0)}, back{MakePlane({-3, -3, 0}, {6, 0, 0}, {0, 6, 0})};
    plate.material = 1;
    scene.objects =
        order == 0 ? std::vector<SceneObject>{plate, back} : std::vector<SceneObject>{back, plate};
    Material red, green;
    red.color = {1, 0, 0};
    green.color = {0, 1, 0};
    scene.materials = {red, green};
    scene.camera = f.camera.Desc();
    RenderOptions opt{.mode = RenderMode::Flat,
                      .width = PlateFrame::kWidth,
                      .height = PlateFrame::kHeight,
                      .samplesPerPixel = 16};
    std::string error;
    const Image img = Render(scene, opt, &error).image;
    ASSERT_EQ(img.width, PlateFrame::kWidth) << error;
    int red_ = 0, green_ = 0;
    for (int y = 0; y < PlateFrame::kHeight; ++y)
      for (int x = 0; x < PlateFrame::kWidth; ++x) {
        // Pixels whose whole filter support (2 px, the gaussian's reach) is on one side.
        const glm::dvec2 uv = f.FaceAt(x + 0.5, y + 0.5);
        if (f.plate.BoundaryDistance(uv) * f.pixelsPerUnit < 3.0) continue;
        if (uv.x < 0 || uv.x > TestPlate::kWidth || uv.y < 0 || uv.y > TestPlate::kHeight) continue;
        const float* p = img.Pixel(x, y);
        if (f.plate.Inside(uv)) {
          ++green_;
          ASSERT_FLOAT_EQ(p[1], 1.0f) << x << "," << y;
          ASSERT_FLOAT_EQ(p[0], 0.0f) << x << "," << y;
        } else {
          ++red_;
          ASSERT_FLOAT_EQ(p[0], 1.0f) << "hole at " << x << "," << y << " does not show red";
          ASSERT_FLOAT_EQ(p[1], 0.0f) << x << "," << y;
        }
      }
    EXPECT_GT(red_, 5000);
    EXPECT_GT(green_, 30000);
  }
}

TEST(TrimRenderTest, AovsAndDataModesSeeThroughHolesToo) {
  // Trimmed-away samples are never written, so every view and AOV of a hole's pixels is that
  // of the surface behind: the same bits as a render of the back plane alone (object 0 in
  // both, so its patch colours and ids agree).
  const PlateFrame f;
  Scene alone;
  alone.objects = {SceneObject{MakePlane({-3, -3, 0}, {6, 0, 0}, {0, 6, 0})}};
  alone.camera = f.camera.Desc();
  // An explicit light: the default ones are placed from the scene's bounds, which the plate
  // changes.
  alone.lights = {Light{.position = {1.0f, -2.0f, 6.0f}}};
  Scene both = alone;
  both.objects.push_back(SceneObject{f.plate.Patches(1.0)});
  // (Depth is left out: it is normalized over what is visible, which the plate changes.)
  for (RenderMode mode :
       {RenderMode::Phong, RenderMode::Patch, RenderMode::UV, RenderMode::Error}) {
    RenderOptions opt{.mode = mode, .width = PlateFrame::kWidth, .height = PlateFrame::kHeight};
    opt.aovs = {Aov::Z, Aov::N, Aov::P, Aov::UV, Aov::Patch};
    if (mode == RenderMode::Error) opt.errorColorBar = false;
    std::string error;
    const Image a = Render(alone, opt, &error).image;
    ASSERT_GT(a.width, 0) << error;
    const Image b = Render(both, opt, &error).image;
    ASSERT_GT(b.width, 0) << error;
    ASSERT_EQ(a.aovChannels, b.aovChannels);
    const size_t nc = a.aovChannels.size();
    int holePixels = 0;
    for (int y = 0; y < PlateFrame::kHeight; ++y)
      for (int x = 0; x < PlateFrame::kWidth; ++x) {
        const glm::dvec2 uv = f.FaceAt(x + 0.5, y + 0.5);
        if (f.plate.Inside(uv) || f.plate.BoundaryDistance(uv) * f.pixelsPerUnit < 3.0) continue;
        if (uv.x < 0 || uv.x > TestPlate::kWidth || uv.y < 0 || uv.y > TestPlate::kHeight) continue;
        ++holePixels;
        for (int c = 0; c < 4; ++c) ASSERT_EQ(a.Pixel(x, y)[c], b.Pixel(x, y)[c]) << x << "," << y;
        const size_t k = (size_t(y) * PlateFrame::kWidth + x) * nc;
        for (size_t c = 0; c < nc; ++c)
          ASSERT_EQ(a.aov[k + c], b.aov[k + c]) << a.aovChannels[c] << " at " << x << "," << y;
      }
    EXPECT_GT(holePixels, 5000);
  }
}

// Background samples whose ray meets the bored box's material; perspective views. Outside the
// solid, samples within 1.5 px of its analytic outline are skipped (the tessellated outline
// is 0.02 px off, and the rasterizer's slack); from inside its material every ray meets it.
int64_t BoredBoxGaps(const PatchSet& box, const CameraDesc& desc, const DiceOptions& dice,
                     int64_t* checked) {
  constexpr int kW = 96, kH = 80, kStrata = 3;
  const Camera cam(desc, kW, kH);
  const TileSamples ts = RasterizeFrame(box, cam, dice, kStrata);
  const int spp = kStrata * kStrata;
  int64_t gaps = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      for (int s = 0; s < spp; ++s) {
        const size_t k = (size_t(y) * kW + x) * spp + s;
        const double sx = x + ts.x[k], sy = y + ts.y[k];
        bool allHit = true;
        for (int d = 0; d < 9 && allHit; ++d) {
          const double a = d * 0.7853981633974483, r = d == 8 ? 0.0 : 1.5;
          allHit = TestBoredBox::RayHits(
              desc.eye, RayDirection(cam, sx + r * std::cos(a), sy + r * std::sin(a)));
        }
        if (!allHit) continue;
        ++*checked;
        gaps += ts.id[k] == kNoHit;
      }
  return gaps;
}

std::vector<CameraDesc> BoredBoxViews() {
  std::vector<CameraDesc> views;
  auto add = [&](glm::dvec3 eye, glm::dvec3 target, double fov) {
    CameraDesc c;
    c.eye = eye;
    c.target = target;
    c.up = {0, 0, 1};
    if (std::abs(glm::normalize(target - eye).z) > 0.9) c.up = {0, 1, 0};
    c.fovDegrees = fov;
    views.push_back(c);
  };
  // Around it, looking into the bore at an angle (its rims against the caps), and edge-on.
  add({3.0, 1.2, 4.0}, {0, 0, 0}, 40);
  add({-2.5, -3.0, -3.5}, {0, 0, -0.3}, 40);
  add({0.4, 0.3, 5.0}, {0, 0, 0}, 30);
  add({4.5, 0.5, 0.2}, {0, 0, 0}, 35);
  // Inside the material (between the bore and a side), looking at the rims and along the bore.
  add({0.75, 0.1, 0.0}, {0.0, 0.45, 1.0}, 100);
  add({0.75, 0.1, 0.0}, {0.0, -0.45, -1.0}, 100);
  add({-0.2, 0.8, 0.5}, {0.4, 0.0, 1.0}, 100);
  add({-0.8, -0.7, -0.6}, {0.3, 0.3, -1.0}, 110);
  return views;
}

TEST(TrimRenderTest, ClosedSolidOfTrimmedFacesHasNoPinholes) {
  const std::shared_ptr<const PatchSet> box = TestBoredBox::Patches();
  int64_t checked = 0, gaps = 0, exactGaps = 0, exactChecked = 0;
  for (const CameraDesc& view : BoredBoxViews()) {
    int64_t c = 0;
    const int64_t g = BoredBoxGaps(*box, view, DiceOptions{}, &c);
    EXPECT_EQ(g, 0) << "background inside the solid, eye " << view.eye.x << "," << view.eye.y << ","
                    << view.eye.z;
    gaps += g;
    checked += c;
    // A 1-spp render's dicing (RenderDiceOptions): an outline 4 times coarser, and a band 4
    // times wider with it.
    const DiceOptions coarse{.flatness = kFlatnessPerSampleSpacing,
                             .trimBand = 2.5 * kFlatnessPerSampleSpacing};
    int64_t coarseChecked = 0;
    EXPECT_EQ(BoredBoxGaps(*box, view, coarse, &coarseChecked), 0)
        << "background inside the solid at 1 spp's flatness, eye " << view.eye.x << ","
        << view.eye.y << "," << view.eye.z;
    exactGaps += BoredBoxGaps(*box, view, DiceOptions{.trimBand = 0.0}, &exactChecked);
  }
  EXPECT_GT(checked, 200000);  // the views saw the solid
  EXPECT_EQ(gaps, 0);
  // Without the band the caps' exact holes and the bore's chords leave slivers: the test sees
  // them, so the band is what closes the edges.
  EXPECT_GT(exactGaps, 0);
}

// Every pixel of two renders the same, bit for bit.
void ExpectSameImage(const Scene& a, const Scene& b, const RenderOptions& opt) {
  std::string error;
  const Image ia = Render(a, opt, &error).image;
  ASSERT_GT(ia.width, 0) << error;
  const Image ib = Render(b, opt, &error).image;
  ASSERT_GT(ib.width, 0) << error;
  EXPECT_TRUE(ia.rgba == ib.rgba);
}

TEST(TrimRenderTest, UntrimmedRendersAreBitIdenticalThroughATrimmedSet) {
  std::string error;
  const std::shared_ptr<const PatchSet> teapot = BuiltinModel("builtin:teapot", &error);
  ASSERT_TRUE(teapot) << error;
  // Every patch untrimmed; and every patch trimmed by a domain that keeps its whole square
  // (the square itself, and a larger one around it).
  const int n = teapot->NumPatches();
  auto whole = [&](glm::dvec2 lo, glm::dvec2 hi) {
    std::vector<TrimLoop> loops;
    loops.push_back(*TrimLoop::Build(Rectangle(lo, hi), {}, error));
    std::vector<PatchTrim> trims(
        size_t(n), PatchTrim{.domain = std::make_shared<const TrimDomain>(std::move(loops)),
                             .faceFromPatch = ParamMap::Identity()});
    return std::make_shared<TrimmedPatchSet>(teapot, trims);
  };
  const std::vector<std::shared_ptr<const PatchSet>> variants = {
      std::make_shared<TrimmedPatchSet>(teapot, std::vector<PatchTrim>(size_t(n))),
      whole({0, 0}, {1, 1}), whole({-0.5, -0.5}, {1.5, 1.5}),
      std::make_shared<CompositePatchSet>(
          std::vector<std::shared_ptr<const PatchSet>>{whole({0, 0}, {1, 1})})};
  Scene plain;
  plain.objects.push_back({teapot});
  plain.autoCamera = true;
  for (const auto& v : variants) {
    Scene trimmed = plain;
    trimmed.objects[0].surface = v;
    for (RenderMode mode : {RenderMode::Phong, RenderMode::UV, RenderMode::Wireframe})
      ExpectSameImage(
          plain, trimmed,
          RenderOptions{.mode = mode, .width = 160, .height = 120, .samplesPerPixel = 16});
  }
}

TEST(TrimRenderTest, CompositeSetsForwardTheirPartsTrims) {
  const TestPlate plate;
  const std::shared_ptr<const PatchSet> trimmed = plate.Patches(0.0);
  auto sphere = MakeSphere({0, 0, 0}, 1.0, 4, 2);
  CompositePatchSet both({sphere, trimmed});
  for (int p = 0; p < sphere->NumPatches(); ++p) EXPECT_EQ(both.Trim(p), nullptr);
  for (int p = 0; p < trimmed->NumPatches(); ++p)
    EXPECT_EQ(both.Trim(sphere->NumPatches() + p), trimmed->Trim(p));
  EXPECT_NE(trimmed->Trim(0), nullptr);
  EXPECT_EQ(sphere->Trim(0), nullptr);  // a plain set has no trims
}

}  // namespace
}  // namespace patchlight
