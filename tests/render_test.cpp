// Render: coverage of a square, depth test, watertight sphere silhouettes, determinism.
#include "render/renderer.h"

#include "render/camera.h"
#include "render/dicer.h"
#include "render/rasterizer.h"
#include "surfaces/analytic_surfaces.h"
#include "surfaces/builtin_models.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace patchlight {
namespace {

// An orthographic camera looking down −z at the xy plane, `pixelsPerUnit` px per unit.
CameraDesc TopDown(double orthoHeight) {
  CameraDesc c;
  c.eye = {0, 0, 10};
  c.target = {0, 0, 0};
  c.up = {0, 1, 0};
  c.projection = Projection::Orthographic;
  c.orthoHeight = orthoHeight;
  return c;
}

Material FlatColour(glm::vec3 c) {
  Material m;
  m.color = c;
  return m;
}

TEST(RenderTest, SquareCoversExactlyItsPixels) {
  // 64×64 px over 4 units: 16 px per unit. The square [−1.03, 1.03]² covers raster
  // [15.52, 48.48]², so pixels 16..47 are inside, 15 and 48 partially (48%), others empty.
  Scene scene;
  scene.objects.push_back({MakePlane({-1.03, -1.03, 0}, {2.06, 0, 0}, {0, 2.06, 0}, 2, 3)});
  scene.materials = {FlatColour({0.25f, 0.5f, 1.0f})};
  scene.camera = TopDown(4.0);
  RenderOptions opt{.mode = RenderMode::Flat, .width = 64, .height = 64, .samplesPerPixel = 16};
  opt.filter = "box";
  opt.filterWidth = 1.0f;  // each pixel averages its own samples only
  std::string error;
  const Image img = Render(scene, opt, &error).image;
  ASSERT_EQ(img.width, 64) << error;
  const double edge = 0.48;  // covered fraction of the border pixels
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const float a = img.Pixel(x, y)[3];
      const bool inX = x >= 16 && x <= 47, inY = y >= 16 && y <= 47;
      const bool borderX = x == 15 || x == 48, borderY = y == 15 || y == 48;
      if (inX && inY) {
        ASSERT_EQ(a, 1.0f) << x << "," << y;
        // Premultiplied colour = material colour where fully covered.
        ASSERT_FLOAT_EQ(img.Pixel(x, y)[2], 1.0f);
        ASSERT_FLOAT_EQ(img.Pixel(x, y)[0], 0.25f);
      } else if ((borderX && (inY || borderY)) || (borderY && inX)) {
        const double expected = (borderX ? edge : 1.0) * (borderY ? edge : 1.0);
        // 4×4 strata: along a straight edge each stratum row has one partly covered stratum,
        // so the estimate is within 4 of 16 samples (0.25) of the true fraction.
        EXPECT_NEAR(a, expected, 0.25) << x << "," << y;
        EXPECT_NEAR(img.Pixel(x, y)[1], 0.5f * a, 1e-6f);  // premultiplied
      } else {
        ASSERT_EQ(a, 0.0f) << x << "," << y;
      }
    }
  }
}

TEST(RenderTest, NearerSurfaceWinsDepthTest) {
  // Two overlapping squares at z = 0 and z = 1 (nearer to the eye at z = 10); in either
  // object order the centre shows the nearer one's colour.
  for (int order = 0; order < 2; ++order) {
    Scene scene;
    scene.materials = {FlatColour({1, 0, 0}), FlatColour({0, 1, 0})};
    SceneObject farObj{MakePlane({-1, -1, 0}, {2, 0, 0}, {0, 2, 0})};
    SceneObject nearObj{MakePlane({-0.5, -0.5, 1}, {1, 0, 0}, {0, 1, 0})};
    nearObj.material = 1;
    if (order == 0) {
      scene.objects = {farObj, nearObj};
    } else {
      scene.objects = {nearObj, farObj};
    }
    scene.camera = TopDown(4.0);
    for (Projection proj : {Projection::Orthographic, Projection::Perspective}) {
      scene.camera.projection = proj;
      RenderOptions opt{.mode = RenderMode::Flat, .width = 32, .height = 32, .samplesPerPixel = 4};
      std::string error;
      const Image img = Render(scene, opt, &error).image;
      ASSERT_EQ(img.width, 32) << error;
      const float* c = img.Pixel(16, 16);
      EXPECT_FLOAT_EQ(c[1], 1.0f);
      EXPECT_FLOAT_EQ(c[0], 0.0f);
      // Ortho: 8 px per unit, the far square's corner region (−0.8, −0.8) stays red.
      if (proj == Projection::Orthographic) {
        EXPECT_FLOAT_EQ(img.Pixel(10, 22)[0], 1.0f);
      }
    }
  }
}

// True when the ray through raster (x, y) hits the sphere (center, radius).
bool RayHitsSphere(const Camera& cam, double x, double y, glm::dvec3 center, double radius) {
  const double s = cam.PixelsPerUnit();
  const glm::dvec3 dirCam((x - 0.5 * cam.Width()) / s, -(y - 0.5 * cam.Height()) / s, -1.0);
  const glm::dvec3 dir = glm::normalize(glm::dvec3(cam.worldFromCamera() * glm::dvec4(dirCam, 0)));
  const glm::dvec3 oc = center - cam.Eye();
  const double along = glm::dot(oc, dir);
  return along > 0 && glm::length(oc - along * dir) < radius;
}

// Several views, including straight at a pole (collapsed edges, rate 1) and along a seam:
// inside the analytic silhouette every pixel is fully covered, outside none is.
void ExpectWatertightSphere(std::shared_ptr<const PatchSet> sphere, glm::dvec3 center,
                            double radius, glm::dmat4 worldFromObject = glm::dmat4(1.0)) {
  Scene scene;
  scene.objects.push_back({sphere, worldFromObject});
  const glm::dvec3 eyes[] = {{0, -5, 0}, {0, 0, 5}, {0, 0, -4}, {3, 2, 1.5}, {-2, 3, -3}};
  for (const glm::dvec3& eyeDir : eyes) {
    scene.camera.eye = center + eyeDir;
    scene.camera.target = center + glm::dvec3(0.2, 0.1, 0);  // off-centre silhouette
    scene.camera.up =
        std::abs(eyeDir.x) + std::abs(eyeDir.y) < 1e-9 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
    scene.camera.fovDegrees = 45.0;
    RenderOptions opt{.width = 96, .height = 80, .samplesPerPixel = 9};
    opt.filter = "box";
    opt.filterWidth = 1.0f;
    std::string error;
    const Image img = Render(scene, opt, &error).image;
    ASSERT_EQ(img.width, 96) << error;
    const Camera cam(scene.camera, 96, 80);
    int inside = 0;
    for (int y = 0; y < 80; ++y) {
      for (int x = 0; x < 96; ++x) {
        // Skip the 1.5 px band around the analytic silhouette: test the pixel's centre and
        // points 2 px away (its half-diagonal 0.71 plus the band) in eight directions.
        bool allIn = true, allOut = true;
        for (int d = 0; d < 9; ++d) {
          const double a = d * 0.7853981633974483;
          const double r = d == 8 ? 0.0 : 2.0;
          const bool hit = RayHitsSphere(cam, x + 0.5 + r * std::cos(a), y + 0.5 + r * std::sin(a),
                                         center, radius);
          allIn = allIn && hit;
          allOut = allOut && !hit;
        }
        const float* p = img.Pixel(x, y);
        for (int c = 0; c < 4; ++c) ASSERT_TRUE(std::isfinite(p[c]));
        if (allIn) {
          ++inside;
          ASSERT_EQ(p[3], 1.0f) << "background inside the silhouette at " << x << "," << y
                                << " eye offset " << eyeDir.x << "," << eyeDir.y << "," << eyeDir.z;
          EXPECT_GT(p[0] + p[1] + p[2], 0.0f);  // lit (ambient at least)
        }
        if (allOut) {
          ASSERT_EQ(p[3], 0.0f) << "coverage outside at " << x << "," << y;
        }
      }
    }
    EXPECT_GT(inside, 500);  // the test looked at a real disc
  }
}

TEST(RenderTest, ClosedSphereShowsNoBackgroundInsideSilhouette) {
  ExpectWatertightSphere(MakeSphere({0.3, -0.2, 0.1}, 1.0, 8, 4), {0.3, -0.2, 0.1}, 1.0);
}

TEST(RenderTest, BezierSphereIsWatertight) {
  // builtin:sphere: 8 rational biquadratic octants, each with a pole; neighbours evaluate their
  // shared edges independently (and the other way round), the real test of edge rates.
  std::string error;
  std::shared_ptr<const PatchSet> sphere = BuiltinModel("builtin:sphere", &error);
  ASSERT_TRUE(sphere) << error;
  const glm::dvec3 c(0.3, -0.2, 0.1);
  ExpectWatertightSphere(sphere, c, 1.0,
                         glm::dmat4(glm::dvec4(1, 0, 0, 0), glm::dvec4(0, 1, 0, 0),
                                    glm::dvec4(0, 0, 1, 0), glm::dvec4(c, 1)));
}

TEST(RenderTest, DeterministicAcrossThreadsAndTiling) {
  Scene scene;
  scene.objects.push_back({MakeTorus({0, 0, 0}, 1.0, 0.4, 6, 4)});
  scene.objects.push_back({MakeSphere({0.5, 0.3, 0.6}, 0.5)});
  scene.autoCamera = true;
  RenderOptions base{.width = 80, .height = 60, .samplesPerPixel = 16, .seed = 7};
  std::string error;
  const Image ref = Render(scene, base, &error).image;
  ASSERT_EQ(ref.width, 80) << error;
  RenderOptions variants[4] = {base, base, base, base};
  variants[0].threads = 1;
  variants[1].threads = 2;
  variants[2].tileSize = 7;
  variants[3].tileSize = 1000;
  for (const RenderOptions& v : variants) {
    const Image img = Render(scene, v, &error).image;
    ASSERT_EQ(img.rgba.size(), ref.rgba.size()) << error;
    EXPECT_TRUE(img.rgba == ref.rgba) << "threads " << v.threads << " tile " << v.tileSize;
  }
  // A different seed moves the samples, so the edges change.
  RenderOptions other = base;
  other.seed = 8;
  EXPECT_FALSE(Render(scene, other, &error).image.rgba == ref.rgba);
}

TEST(RenderTest, DataViewsAreFiniteAndBounded) {
  Scene scene;
  scene.objects.push_back({MakeSphere({0, 0, 0}, 1.0)});
  scene.autoCamera = true;
  for (RenderMode mode : {RenderMode::Phong, RenderMode::Normals, RenderMode::UV, RenderMode::Depth,
                          RenderMode::Patch, RenderMode::Flat}) {
    RenderOptions opt{.mode = mode, .width = 40, .height = 30, .samplesPerPixel = 4};
    std::string error;
    const Image img = Render(scene, opt, &error).image;
    ASSERT_EQ(img.width, 40) << error;
    float minDepthSeen = 1.0f, maxDepthSeen = 0.0f;
    for (size_t i = 0; i < img.rgba.size(); i += 4) {
      const float a = img.rgba[i + 3];
      ASSERT_GE(a, 0.0f);
      ASSERT_LE(a, 1.0f + 1e-6f);
      for (int c = 0; c < 3; ++c) {
        ASSERT_TRUE(std::isfinite(img.rgba[i + c]));
        const bool lit = mode == RenderMode::Phong || mode == RenderMode::Facet ||
                         mode == RenderMode::Gouraud || mode == RenderMode::PhongMesh;
        if (!lit) {
          // Data views are in [0,1] un-premultiplied, so premultiplied values are ≤ alpha.
          ASSERT_LE(img.rgba[i + c], a + 1e-5f);
          ASSERT_GE(img.rgba[i + c], -1e-6f);
        }
      }
      if (mode == RenderMode::Depth && a == 1.0f) {
        minDepthSeen = std::min(minDepthSeen, img.rgba[i]);
        maxDepthSeen = std::max(maxDepthSeen, img.rgba[i]);
      }
    }
    // Depth is normalized over the visible range: the nearest point is 0 (a fully covered
    // pixel there averages depths within ~1 px of it: < 0.02 of the range), and the fully
    // covered pixels toward the limb reach well up the range (the limb itself is partly
    // covered, so 1 is only approached).
    if (mode == RenderMode::Depth) {
      EXPECT_LT(minDepthSeen, 0.02f);
      EXPECT_GT(maxDepthSeen, 0.25f);
    }
  }
}

TEST(RenderTest, MeshModesAgreeWithPhongOnAPlane) {
  // A plane, an orthographic view (V constant) and a directional light (L constant): the
  // exact normal, the facet normal, the interpolated mesh normal and vertex lighting are all
  // the same, so the four lit modes must give the same image.
  Scene scene;
  scene.objects.push_back({MakePlane({-1, -1, 0}, {2, 0, 0}, {0.3, 2, 0.4}, 2, 2)});
  scene.objects[0].flipNormals = true;  // seen from its back: two-sided lighting must flip
  Light sun;
  sun.type = LightType::Directional;
  sun.direction = glm::vec3(0.3f, -0.2f, -1.0f);
  scene.lights = {sun};
  scene.camera = TopDown(3.0);
  RenderOptions opt{.width = 48, .height = 48, .samplesPerPixel = 4, .shadingRate = 6.0};
  std::string error;
  const Image phong = Render(scene, opt, &error).image;
  ASSERT_EQ(phong.width, 48) << error;
  float maxPhong = 0.0f;
  for (float v : phong.rgba) maxPhong = std::max(maxPhong, v);
  EXPECT_GT(maxPhong, 0.3f);  // lit, not just ambient
  for (RenderMode mode : {RenderMode::Facet, RenderMode::Gouraud, RenderMode::PhongMesh}) {
    opt.mode = mode;
    const Image img = Render(scene, opt, &error).image;
    ASSERT_EQ(img.width, 48) << error;
    float maxDiff = 0.0f;
    for (size_t i = 0; i < img.rgba.size(); ++i)
      maxDiff = std::max(maxDiff, std::abs(img.rgba[i] - phong.rgba[i]));
    // 1e-4: float cross products and interpolation of ~unit vectors over a few pixels.
    EXPECT_LT(maxDiff, 1e-4f) << "mode " << int(mode);
  }
}

TEST(RenderTest, FacetDiffersFromExactNormalsOnACoarseSphere) {
  // The point of the exact normal: on a sphere diced coarsely, facet shading is visibly
  // different, while Phong (exact normal) is not affected by the dicing rate.
  Scene scene;
  scene.objects.push_back({MakeSphere({0, 0, 0}, 1.0)});
  scene.autoCamera = true;
  RenderOptions coarse{.width = 64, .height = 64, .samplesPerPixel = 4, .shadingRate = 12.0};
  RenderOptions fine = coarse;
  fine.shadingRate = 1.0;
  std::string error;
  const Image phongCoarse = Render(scene, coarse, &error).image;
  const Image phongFine = Render(scene, fine, &error).image;
  coarse.mode = RenderMode::Facet;
  coarse.meshLevel = 2;  // facet shades from the NormalMesh (2×2 cells a patch), not the dicing
  const Image facet = Render(scene, coarse, &error).image;
  ASSERT_EQ(facet.width, 64) << error;
  double diffFacet = 0.0, diffPhong = 0.0;
  int n = 0;
  for (size_t i = 0; i < facet.rgba.size(); i += 4) {
    // Only pixels fully covered in all three (the coarse silhouette differs from the fine).
    if (facet.rgba[i + 3] < 1.0f || phongFine.rgba[i + 3] < 1.0f) continue;
    ++n;
    diffFacet += std::abs(facet.rgba[i] - phongFine.rgba[i]);
    diffPhong += std::abs(phongCoarse.rgba[i] - phongFine.rgba[i]);
  }
  ASSERT_GT(n, 500);
  // Exact normals: only the (u,v) interpolation inside a coarse micropolygon moves the
  // sample, by far less than a facet's normal error (~5° at 12 px per edge).
  EXPECT_LT(diffPhong / n, 0.01);
  EXPECT_GT(diffFacet / n, 3.0 * diffPhong / n + 0.005);
}

TEST(RenderTest, WireframeDrawsPatchBoundaries) {
  // 2×2 patches over [−1,1]², 16 px per unit: the shared boundary x = 0 is raster column 32
  // (pixels 31 and 32 touch it), the isoline u = ½ of the left patches is x = −0.5 (column
  // 24); between isolines u = 0 and ¼ (x = −0.875, column 18, ≥ 1 px from both) is fill.
  Scene scene;
  scene.objects.push_back({MakePlane({-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, 2, 2)});
  scene.camera = TopDown(4.0);
  RenderOptions opt{.mode = RenderMode::Wireframe, .width = 64, .height = 64};
  opt.filter = "box";
  opt.filterWidth = 1.0f;
  std::string error;
  const Image img = Render(scene, opt, &error).image;
  ASSERT_EQ(img.width, 64) << error;
  // A row between horizontal isolines: raster [22, 23) is world y ∈ (0.5625, 0.625], v of the
  // upper patches ≥ 1 px from both ½ (row 24) and ¾ (row 20).
  const int y = 22;
  EXPECT_GT(img.Pixel(31, y)[0] + img.Pixel(32, y)[0], 0.9f);  // boundary: white line
  EXPECT_GT(img.Pixel(23, y)[0] + img.Pixel(24, y)[0], 0.3f);  // isoline: grey line
  EXPECT_LT(img.Pixel(18, y)[0], 0.2f);                        // fill: dark
  EXPECT_EQ(img.Pixel(18, y)[3], 1.0f);                        // but covered
}

TEST(RenderTest, FilterWeightsAreNormalized) {
  // A flat colour filling the whole view: whatever the filter (separable or not, with negative
  // lobes, by alias), Σw·c/Σw is c and coverage is 1 at every pixel. OpenImageIO's raw weights
  // sum to anything but 1, so this fails without the normalization.
  Scene scene;
  scene.objects.push_back({MakePlane({-5, -5, 0}, {10, 0, 0}, {0, 10, 0})});
  scene.materials = {FlatColour({0.2f, 0.4f, 0.6f})};
  scene.camera = TopDown(2.0);
  for (const char* filter : {"gaussian", "mitchell", "catrom", "lanczos3", "disk", "box"}) {
    RenderOptions opt{.mode = RenderMode::Flat, .width = 24, .height = 16, .samplesPerPixel = 4};
    opt.filter = filter;
    std::string error;
    const Image img = Render(scene, opt, &error).image;
    ASSERT_EQ(img.width, 24) << filter << ": " << error;
    for (size_t i = 0; i < img.rgba.size(); i += 4) {
      // 1e-5: a float sum of ≤ 16·36 weights of either sign, divided by itself.
      ASSERT_NEAR(img.rgba[i + 3], 1.0f, 1e-5f) << filter;
      ASSERT_NEAR(img.rgba[i + 2], 0.6f, 1e-5f) << filter;
    }
  }
}

TEST(RenderTest, PhongMatchesClosedFormOnAnEllipsoid) {
  // Oracle: a sphere scaled to an ellipsoid (semi-axes a, b, c: the normal needs the inverse
  // transpose), seen orthographically from +z, lit by a point light. Each pixel (box filter)
  // must equal the mean of Shade() at its samples' exact ray hits with the closed-form normal
  // ∇(x²/a² + y²/b² + z²/c²).
  const double a = 1.6, b = 1.0, c = 0.7;
  const glm::dvec3 centre(0.2, 0.0, 0.0);
  Scene scene;
  SceneObject obj{MakeSphere({0, 0, 0}, 1.0, 8, 4)};
  obj.worldFromObject = glm::dmat4(glm::dvec4(a, 0, 0, 0), glm::dvec4(0, b, 0, 0),
                                   glm::dvec4(0, 0, c, 0), glm::dvec4(centre, 1));
  scene.objects.push_back(obj);
  Light light;
  light.position = glm::vec3(2.0f, 1.5f, 4.0f);
  scene.lights = {light};
  scene.ambient = glm::vec3(0.5f);
  scene.camera = TopDown(4.0);
  const int w = 64, h = 64, spp = 16;
  RenderOptions opt{.width = w, .height = h, .samplesPerPixel = spp, .seed = 3};
  opt.filter = "box";
  opt.filterWidth = 1.0f;
  // The oracle shades every sample; per-pixel shading is checked against per-sample below.
  opt.shade = ShadeFrequency::PerSample;
  std::string error;
  const Image img = Render(scene, opt, &error).image;
  ASSERT_EQ(img.width, w) << error;
  const Camera cam(scene.camera, w, h);
  const double ppu = cam.PixelsPerUnit();
  int compared = 0;
  float maxErr = 0.0f;
  double sumErr = 0.0;
  for (int py = 0; py < h; ++py) {
    for (int px = 0; px < w; ++px) {
      glm::vec3 sum(0.0f);
      bool usable = img.Pixel(px, py)[3] == 1.0f;
      for (int s = 0; s < spp && usable; ++s) {
        const glm::vec2 o = SampleOffset(px, py, s, 4, opt.seed);
        // Raster → world on the view plane (eye on +z looking down, up = +y).
        const double x = (px + o.x - 0.5 * w) / ppu, y = -(py + o.y - 0.5 * h) / ppu;
        const double qx = (x - centre.x) / a, qy = (y - centre.y) / b;
        const double r2 = 1.0 - qx * qx - qy * qy;
        if (r2 <= 0.0) {
          usable = false;
          break;
        }
        const double z = centre.z + c * std::sqrt(r2);
        const glm::dvec3 P(x, y, z);
        const glm::dvec3 N = glm::normalize(glm::dvec3(
            (x - centre.x) / (a * a), (y - centre.y) / (b * b), (z - centre.z) / (c * c)));
        if (N.z < 0.3) usable = false;  // grazing: colour changes fast across a pixel
        sum += Shade(ShadingPoint{glm::vec3(P), glm::vec3(N), glm::vec3(0, 0, 1)},
                     scene.materials[0], scene.lights, scene.ambient);
      }
      if (!usable) continue;
      ++compared;
      for (int ch = 0; ch < 3; ++ch) {
        const float e = std::abs(img.Pixel(px, py)[ch] - sum[ch] / float(spp));
        maxErr = std::max(maxErr, e);
        sumErr += e / 3.0;
      }
    }
  }
  ASSERT_GT(compared, 1000);
  RecordProperty("meanError", std::to_string(sumErr / compared));
  RecordProperty("maxError", std::to_string(maxErr));
  // The shaded point is the surface at the sample's (u,v), interpolated linearly across a
  // ~1 px micropolygon, so it projects up to a few hundredths of a pixel away from the
  // sample (the parameterization's curvature); in the specular highlight (gradients up to
  // ~0.2 per px) that is a few 1e-3. A wrong normal (e.g. not the inverse transpose on this
  // 1.6 : 1 : 0.7 ellipsoid) is off by tens of degrees, i.e. errors of 0.1 and more.
  EXPECT_LT(maxErr, 6e-3f);
  EXPECT_LT(sumErr / compared, 1e-3);  // measured 4.5e-4 (max 3.0e-3) at seed 3
}

// Per-channel differences between the default teapot shaded once per pixel and once per
// sample at `width` × (width·9/16), 16 spp: mean, 99th percentile and maximum over covered
// pixels. Coverage (alpha) must be identical: only shading changes, visibility does not.
struct ShadeDifference {
  double mean = 0.0;
  float p99 = 0.0f, max = 0.0f;
};
ShadeDifference PerPixelVersusPerSample(int width) {
  std::string error;
  Scene scene;
  scene.objects.push_back({BuiltinModel("builtin:teapot", &error)});
  scene.autoCamera = true;
  RenderOptions opt{.width = width, .height = width * 9 / 16, .samplesPerPixel = 16};
  opt.shade = ShadeFrequency::PerPixel;
  const Image perPixel = Render(scene, opt, &error).image;
  opt.shade = ShadeFrequency::PerSample;
  const Image perSample = Render(scene, opt, &error).image;
  EXPECT_EQ(perPixel.width, width) << error;
  EXPECT_EQ(perSample.width, width) << error;
  std::vector<float> diffs;
  for (size_t i = 0; i < perPixel.rgba.size() && i < perSample.rgba.size(); i += 4) {
    EXPECT_EQ(perPixel.rgba[i + 3], perSample.rgba[i + 3]) << "pixel " << i / 4;
    if (perPixel.rgba[i + 3] == 0.0f) continue;
    for (int c = 0; c < 3; ++c)
      diffs.push_back(std::abs(perPixel.rgba[i + c] - perSample.rgba[i + c]));
  }
  ShadeDifference d;
  if (diffs.empty()) return d;
  std::sort(diffs.begin(), diffs.end());
  for (float x : diffs) d.mean += x;
  d.mean /= double(diffs.size());
  d.p99 = diffs[diffs.size() * 99 / 100];
  d.max = diffs.back();
  std::printf("per-pixel vs per-sample at %d px: mean %.3g, p99 %.3g, max %.3g\n", width, d.mean,
              d.p99, d.max);
  return d;
}

TEST(RenderTest, PerPixelShadingAgreesWithPerSample) {
  // Shading once per pixel and patch at the mean (u,v) of its samples differs from the mean of
  // the samples' shading by the shading's variation over the pixel: f(mean) − mean(f) ≈
  // ½·tr(H·Σ) where it is smooth (Σ the samples' spread, 1/12 px² per axis), so the difference
  // must vanish as pixels shrink. Doubling the resolution halved the mean difference here
  // (measured 2.1×; ~4× is the smooth-region rate, the pixels whose footprint holds a fast
  // change of shading — the lid knob's highlight near its pole — converge more slowly);
  // asserted > 1.6×, i.e. at least first order.
  const ShadeDifference coarse = PerPixelVersusPerSample(240);
  const ShadeDifference fine = PerPixelVersusPerSample(480);
  // The stated agreement at 480 px (linear colour 0..1; measured mean 3.4e-4, p99 5.7e-3,
  // max 0.091): mean below 1e-3 (a quarter of an 8-bit step), 99% of channels below 1e-2,
  // every channel below 0.15.
  EXPECT_LT(fine.mean, 1e-3);
  EXPECT_LT(fine.p99, 1e-2f);
  EXPECT_LT(fine.max, 0.15f);
  EXPECT_GT(coarse.mean / fine.mean, 1.6);
}

TEST(RenderTest, DefaultTeapotIsFramedAndHasAHighlight) {
  // No camera, no lights: FrameBounds and DefaultLights. The whole teapot is in the frame
  // (no coverage on the border), fills a fair part of it, and the key light leaves a specular
  // highlight: diffuse alone peaks at ka·C·Ia + kd·C·Ii ≈ 0.08 + 0.48 (plus a weak fill),
  // the highlight adds up to ks·Ii ≈ 0.43.
  std::string error;
  Scene scene;
  scene.objects.push_back({BuiltinModel("builtin:teapot", &error)});
  ASSERT_TRUE(scene.objects[0].surface) << error;
  scene.autoCamera = true;
  // 384 px wide: the highlight spans a few pixels (at 192 it is smaller than one).
  RenderOptions opt{.width = 384, .height = 216, .samplesPerPixel = 4};
  const Image img = Render(scene, opt, &error).image;
  ASSERT_EQ(img.width, 384) << error;
  double coverage = 0.0;
  float peak = 0.0f;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const float* p = img.Pixel(x, y);
      for (int c = 0; c < 4; ++c) ASSERT_TRUE(std::isfinite(p[c]));
      coverage += p[3];
      if (p[3] == 1.0f) peak = std::max(peak, p[1]);
      if (x == 0 || y == 0 || x == img.width - 1 || y == img.height - 1) {
        ASSERT_EQ(p[3], 0.0f) << "teapot touches the border at " << x << "," << y;
      }
    }
  }
  coverage /= double(img.width) * img.height;
  EXPECT_GT(coverage, 0.12);
  EXPECT_LT(coverage, 0.7);
  EXPECT_GT(peak, 0.8f);  // measured 0.90 at 960 px
}

TEST(DicerTest, EdgeRateIsSymmetricAndCollapsedEdgesGetOne) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> d(0.0, 300.0);
  DiceOptions opt;
  for (int iter = 0; iter < 1000; ++iter) {
    std::vector<glm::dvec3> pts(9);
    for (auto& p : pts) p = {d(rng), d(rng), 1.0 + d(rng)};
    std::vector<glm::dvec3> rev(pts.rbegin(), pts.rend());
    ASSERT_EQ(EdgeRate(pts, opt), EdgeRate(rev, opt));
    ASSERT_GE(EdgeRate(pts, opt), 1);
    ASSERT_LE(EdgeRate(pts, opt), opt.maxRate);
  }
  const std::vector<glm::dvec3> point(9, glm::dvec3(10, 20, 5));
  EXPECT_EQ(EdgeRate(point, opt), 1);
  // A straight 10.5 px edge at shading rate 1 needs 11 segments.
  std::vector<glm::dvec3> line;
  for (int j = 0; j <= 8; ++j) line.push_back({3.0 + 10.5 * j / 8.0, 7.0, 2.0});
  EXPECT_EQ(EdgeRate(line, opt), 11);
}

TEST(DicerTest, CurvedEdgesAreSplitUntilFlat) {
  // A quarter circle of radius R = 100 px, sampled at 9 points as ChooseRates does. Its length
  // (157 px) asks for 3 segments at shading rate 64, but a chord over an angle θ strays
  // R·(1 − cos(θ/2)) from the arc, so staying within 0.02 px needs θ ≤ 0.04 rad: at least
  // 40 segments over π/2. The estimate from second differences must find that (within one
  // segment: it reads the chord polygon, not the arc), symmetric under reversal.
  const double radius = 100.0, quarter = std::acos(-1.0) / 2.0;
  std::vector<glm::dvec3> arc;
  for (int j = 0; j <= 8; ++j) {
    const double t = quarter * j / 8.0;
    arc.push_back({500.0 + radius * std::cos(t), 300.0 + radius * std::sin(t), 10.0});
  }
  DiceOptions opt;
  opt.shadingRate = 64.0;
  opt.flatness = 0.02;
  const int rate = EdgeRate(arc, opt);
  EXPECT_GE(rate, 40);
  EXPECT_LE(rate, 41);
  EXPECT_LE(radius * (1.0 - std::cos(quarter / rate / 2.0)), opt.flatness);
  const std::vector<glm::dvec3> reversed(arc.rbegin(), arc.rend());
  EXPECT_EQ(EdgeRate(reversed, opt), rate);
  opt.flatness = 0.0;  // off: the length alone
  EXPECT_EQ(EdgeRate(arc, opt), 3);
}

TEST(DicerTest, NeighboursAgreeOnSharedEdgeRates) {
  // Torus and sphere grids: patch (i,j)'s u=1 edge (edge 1) is patch (i+1,j)'s u=0 edge
  // (edge 3), and its v=1 edge (edge 2) is patch (i,j+1)'s v=0 edge (edge 0). Both sides must
  // pick the same rate from any view. The sphere's pole edges collapse: rate 1.
  CameraDesc desc;
  desc.eye = {3.0, -4.0, 2.5};
  const Camera cam(desc, 640, 480);
  const int nu = 8, nv = 4;
  for (int shape = 0; shape < 2; ++shape) {
    auto set =
        shape == 0 ? MakeTorus({0, 0, 0}, 1.0, 0.4, nu, nv) : MakeSphere({0, 0, 0}, 1, nu, nv);
    std::vector<std::array<int, 4>> rates(nu * nv);
    for (int p = 0; p < nu * nv; ++p) {
      std::array<int, 2> inner;
      ChooseRates(*set, p, glm::dmat4(1.0), cam, DiceOptions{}, &rates[p], &inner);
    }
    for (int j = 0; j < nv; ++j) {
      for (int i = 0; i < nu; ++i) {
        const int p = j * nu + i, right = j * nu + (i + 1) % nu;
        EXPECT_EQ(rates[p][1], rates[right][3]) << "patch " << p;
        if (j + 1 < nv) {
          EXPECT_EQ(rates[p][2], rates[(j + 1) * nu + i][0]) << "patch " << p;
        }
        if (shape == 0 && j + 1 == nv) {
          EXPECT_EQ(rates[p][2], rates[i][0]);  // the torus wraps around in v
        }
        if (shape == 1 && j == 0) {
          EXPECT_EQ(rates[p][0], 1);  // south pole
        }
        if (shape == 1 && j + 1 == nv) {
          EXPECT_EQ(rates[p][2], 1);  // north pole
        }
      }
    }
  }
}

TEST(DicerTest, FrustumCullingIsExact) {
  // A culled patch, diced anyway, has no micropolygon vertex in front of the eye whose raster
  // position reaches the image widened by the margin: the rasterizer only covers samples inside
  // the in-front vertices' bounds, so culling it changes no sample. Cameras look at random
  // points near the teapot from random directions, so patches fall on both sides of every edge
  // of the view and behind the eye.
  std::string error;
  auto teapot = BuiltinModel("builtin:teapot", &error);
  ASSERT_TRUE(teapot) << error;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  DiceOptions cull;
  cull.margin = 2.0;
  cull.maxRate = 64;  // coarse grids keep the test fast; bounds are what is tested
  DiceOptions keep = cull;
  keep.cull = false;
  int culled = 0, kept = 0;
  for (int view = 0; view < 40; ++view) {
    CameraDesc desc;
    desc.target = {1.5 * unit(rng), 1.5 * unit(rng), 1.5 + 1.5 * unit(rng)};
    glm::dvec3 dir(unit(rng), unit(rng), unit(rng));
    if (glm::length(dir) < 0.1) dir = {1, 0, 0};
    desc.eye = desc.target + (1.0 + 3.0 * (unit(rng) + 1.0)) * glm::normalize(dir);
    desc.up = std::abs(glm::normalize(dir).z) > 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
    desc.fovDegrees = 20.0 + 30.0 * (unit(rng) + 1.0);
    const Camera cam(desc, 320, 240);
    for (int p = 0; p < teapot->NumPatches(); ++p) {
      DicedPatch d;
      if (DicePatch(*teapot, 0, p, glm::dmat4(1.0), cam, cull, &d)) {
        ++kept;
        continue;
      }
      ++culled;
      ASSERT_TRUE(DicePatch(*teapot, 0, p, glm::dmat4(1.0), cam, keep, &d));
      for (const DicedVertex& v : d.vertices) {
        if (!(v.z > keep.nearDepth)) continue;
        const bool reaches = v.x >= -keep.margin && v.y >= -keep.margin &&
                             v.x <= 320 + keep.margin && v.y <= 240 + keep.margin;
        ASSERT_FALSE(reaches) << "view " << view << " patch " << p << " vertex " << v.x << ","
                              << v.y;
      }
    }
  }
  // Both outcomes occur, so the loop tests something.
  EXPECT_GT(culled, 100);
  EXPECT_GT(kept, 100);
}

TEST(RenderTest, ClearErrors) {
  Scene scene;
  scene.objects.push_back({MakeSphere({0, 0, 0}, 1.0)});
  std::string error;
  RenderOptions opt{.mode = RenderMode(99), .width = 8, .height = 8};
  EXPECT_EQ(Render(scene, opt, &error).image.width, 0);
  EXPECT_NE(error.find("render mode"), std::string::npos) << error;
  opt.mode = RenderMode::Phong;
  opt.filter = "no-such-filter";
  EXPECT_EQ(Render(scene, opt, &error).image.width, 0);
  EXPECT_NE(error.find("no-such-filter"), std::string::npos) << error;
  opt.filter = "gaussian";
  opt.width = 0;
  EXPECT_EQ(Render(scene, opt, &error).image.width, 0);
  opt.width = 8;
  scene.objects[0].material = 3;
  EXPECT_EQ(Render(scene, opt, &error).image.width, 0);
  EXPECT_NE(error.find("material"), std::string::npos) << error;
}

}  // namespace
}  // namespace patchlight
