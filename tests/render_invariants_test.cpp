// Render invariants: no crack on closed surfaces from random views at low and high
// shading rates, culling never changes the image, images do not depend on threads or tiles,
// and adaptive dicing agrees with uniform dicing. render_test.cpp holds the single-view
// versions (watertight sphere from five views, one determinism scene, culling bounds per
// patch); these are the seeded random-view loops.
#include "render/camera.h"
#include "render/dicer.h"
#include "render/film.h"
#include "render/rasterizer.h"
#include "render/renderer.h"
#include "render/sample_shading.h"
#include "surfaces/builtin_models.h"
#include "surfaces/model_loader.h"
#include "surfaces/tessellation.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace patchlight {
namespace {

const std::string kCatmarkTorus =
    std::string(PATCHLIGHT_TEST_DATA_DIR) + "/subdiv/catmark_torus.obj";

std::shared_ptr<const PatchSet> Load(const std::string& spec) {
  std::string error;
  LoadedModel m = LoadModel(spec, {}, &error);
  EXPECT_TRUE(m.surface) << spec << ": " << error;
  return m.surface;
}

// A random look-at camera: the eye at distance [minDist, maxDist] from `centre` in a uniformly
// random direction, aimed within `jitter` of the centre, vertical field of view 25°..60°.
CameraDesc RandomView(std::mt19937& rng, glm::dvec3 centre, double minDist, double maxDist,
                      double jitter) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  glm::dvec3 dir;
  do {
    dir = {unit(rng), unit(rng), unit(rng)};
  } while (glm::length(dir) > 1.0 || glm::length(dir) < 0.1);
  dir = glm::normalize(dir);
  CameraDesc c;
  c.eye = centre + (minDist + (maxDist - minDist) * 0.5 * (unit(rng) + 1.0)) * dir;
  c.target = centre + jitter * glm::dvec3(unit(rng), unit(rng), unit(rng));
  c.up = std::abs(dir.z) > 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
  c.fovDegrees = 25.0 + 17.5 * (unit(rng) + 1.0);
  return c;
}

Scene OneObject(std::shared_ptr<const PatchSet> surface, const CameraDesc& camera) {
  Scene scene;
  scene.objects.push_back({surface});
  scene.camera = camera;
  Light key;
  key.position = glm::vec3(camera.eye + glm::dvec3(2.0, 1.0, 3.0));
  Light fill;
  fill.type = LightType::Directional;
  fill.direction = glm::vec3(-0.3f, 0.5f, -0.8f);
  fill.intensity = glm::vec3(0.3f);
  scene.lights = {key, fill};
  return scene;
}

// The DiceOptions Render derives from its options (dicer.h's RenderDiceOptions).
DiceOptions RenderDiceOptions(const Scene& scene, const RenderOptions& opt, int filterMargin) {
  return patchlight::RenderDiceOptions(SceneWorldBounds(scene), scene.camera.eye, opt.shadingRate,
                                       opt.Strata(), filterMargin);
}

// Every object diced with `dice` (culled patches dropped, as Render does) and rasterized into
// one tile covering the whole image plus `margin` px, nearest patch first as Render does.
struct Visibility {
  std::vector<DicedPatch> diced;
  TileSamples samples;
};

void DiceAndRasterize(const Scene& scene, const Camera& camera, const RenderOptions& opt,
                      const DiceOptions& dice, int margin, Visibility* out) {
  out->diced.clear();
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const SceneObject& obj = scene.objects[o];
    for (int p = 0; p < obj.surface->NumPatches(); ++p) {
      DicedPatch d;
      if (DicePatch(*obj.surface, int(o), p, obj.worldFromObject, camera, dice, &d) &&
          !d.chunks.empty())
        out->diced.push_back(std::move(d));
    }
  }
  SampleRegion region;
  region.x0 = region.y0 = -margin;
  region.width = opt.width + 2 * margin;
  region.height = opt.height + 2 * margin;
  region.strata = opt.Strata();
  // Render's order, nearest first, and its occlusion culling (off with the view culling).
  std::vector<DicedPatch> ordered;
  for (const uint32_t i : FrontToBack(out->diced)) ordered.push_back(std::move(out->diced[i]));
  out->diced = std::move(ordered);
  out->samples.Reset(region, opt.seed);
  out->samples.occlusionCulling = dice.cull;
  for (size_t k = 0; k < out->diced.size(); ++k)
    RasterizePatch(out->diced[k], uint32_t(k), float(dice.nearDepth), out->samples);
}

// Render's pipeline (Phong-type modes; scene.lights must be explicit) with the dicing options
// given, in one tile: the way to render with culling off or with uniform rates, which
// RenderOptions does not expose. With Render's own DiceOptions it reproduces Render bit for
// bit (checked in CullingNeverChangesTheImage), since images do not depend on tiling.
Image RenderWithDice(const Scene& scene, const RenderOptions& opt, const DiceOptions& dice) {
  Image image;
  std::string error;
  FilterTable filter;
  if (!FilterTable::Create(opt.filter, opt.filterWidth, &filter, &error)) {
    ADD_FAILURE() << error;
    return image;
  }
  const Camera camera(scene.camera, opt.width, opt.height);
  ShadingSetup setup;
  if (!MakeShadingSetup(scene, camera, opt, scene.lights, &setup, &error)) {
    ADD_FAILURE() << error;
    return image;
  }
  Visibility vis;
  DiceAndRasterize(scene, camera, opt, dice, filter.Margin(), &vis);
  std::vector<const DicedPatch*> patches;
  for (const DicedPatch& d : vis.diced) patches.push_back(&d);
  ShadingScratch scratch;
  std::vector<glm::vec3> colour;
  float minDepth = 1e30f, maxDepth = -1e30f;
  ShadeSamples(vis.samples, patches, setup, scratch, colour, 0, 0, opt.width, opt.height, &minDepth,
               &maxDepth);
  image.width = opt.width;
  image.height = opt.height;
  image.rgba.assign(size_t(opt.width) * opt.height * 4, 0.0f);
  FilmScratch film;
  ResolvePixels(vis.samples, colour, filter, 0, 0, opt.width, opt.height, film, &image);
  return image;
}

// ---- no crack -------------------------------------------------------------------------------

// A closed analytic solid {f < rho}, f 1-Lipschitz (a distance), within `boundRadius` of the
// origin.
struct Solid {
  double rho;
  double (*f)(const glm::dvec3&);
  double boundRadius;
};

double SphereDistance(const glm::dvec3& p) {
  return glm::length(p);
}
double TorusDistance(const glm::dvec3& p) {
  // Distance to the core circle of radius kTorusMajorRadius in the xy plane.
  const double q = std::sqrt(p.x * p.x + p.y * p.y) - kTorusMajorRadius;
  return std::sqrt(q * q + p.z * p.z);
}

// Ray through raster (x, y): eye + t·dir with t the depth (dir has camera z = −1).
glm::dvec3 RayDir(const Camera& cam, double x, double y) {
  const double s = cam.PixelsPerUnit();
  const glm::dvec3 dirCam((x - 0.5 * cam.Width()) / s, -(y - 0.5 * cam.Height()) / s, -1.0);
  return glm::dvec3(cam.worldFromCamera() * glm::dvec4(dirCam, 0.0));
}

// How deep the rays through pixel (x, y)'s square dip into the solid: g(t) = f(p) + h·t/ppu at
// 129 depths t along the centre ray (p = eye + t·dir, t the depth), with h the pixel's
// half-diagonal plus 0.01 px (float raster coordinates and barycentrics: ~1e-5 px here). A ray
// through any point of the pixel passes, at depth t, within h·t/ppu of p, so where
// g(t) < rho − δ every ray through the pixel is inside the solid shrunk by δ at depth t (f is
// 1-Lipschitz). The samples are real points, so this never overstates the depth. Empty when
// the ray misses the bounding ball.
struct RayProfile {
  std::vector<double> t, g;
  // The first depth at which every ray through the pixel is deeper than `delta` inside the
  // solid; +inf if none.
  double FirstDeeperThan(double rho, double delta) const {
    for (size_t i = 0; i < t.size(); ++i)
      if (g[i] < rho - delta) return t[i];
    return std::numeric_limits<double>::infinity();
  }
};

RayProfile PixelProfile(const Camera& cam, const Solid& solid, int x, int y) {
  const double h = 0.70711 + 0.01;
  const glm::dvec3 o = cam.Eye(), d = RayDir(cam, x + 0.5, y + 0.5);
  // |o + t·d|² = R²: a t² + 2 b t + c = 0.
  const double a = glm::dot(d, d), b = glm::dot(o, d);
  const double c = glm::dot(o, o) - solid.boundRadius * solid.boundRadius;
  const double disc = b * b - a * c;
  RayProfile prof;
  if (disc <= 0.0) return prof;
  const double t0 = std::max(0.0, (-b - std::sqrt(disc)) / a), t1 = (-b + std::sqrt(disc)) / a;
  if (t1 <= t0) return prof;
  constexpr int kSteps = 128;
  for (int i = 0; i <= kSteps; ++i) {
    const double t = t0 + (t1 - t0) * i / kSteps;
    prof.t.push_back(t);
    prof.g.push_back(solid.f(o + t * d) + h * t / cam.PixelsPerUnit());
  }
  return prof;
}

// The lowest f over the triangle abc whose vertices are within 1e-12 of the surface f = rho,
// as a certain lower bound. The triangle is cut into n² similar pieces of edge ≤ e/n, f taken
// at their corners. Over a piece, f ≥ fc − e'/√3 > 0 (every point within e'/√3 of a corner,
// f 1-Lipschitz), where fc is the lowest corner value and e' the piece's longest edge, and f's
// Hessian (a distance to a point or a circle) has eigenvalues ≤ 1/f ≤ Λ = 1/(fc − e'); Taylor
// from a point p to the corners c_i with its barycentrics w_i gives f(p) ≥ Σ w_i f(c_i) −
// Λ/2·Σ w_i|c_i − p|², and Σ w_i|c_i − p|² ≤ (radius of the smallest enclosing disc)² ≤ e'²/3
// (Jung), so f ≥ fc − e'²/(6(fc − e')) on the piece.
double LowestF(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, double rho,
               double (*f)(const glm::dvec3&)) {
  const double e = std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
  const int n = std::clamp(int(std::ceil(e / (0.05 * rho))), 1, 64);
  const double ep = e / n;
  if (ep >= 0.5 * rho) return 0.0;  // too coarse to promise anything
  double lowest = 1e300;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      const double wb = double(i) / n, wc = double(j) / n;
      lowest = std::min(lowest, f(a + wb * (b - a) + wc * (c - a)));
    }
  lowest -= 1e-12;  // the vertices' own rounding (double evaluation of unit-size shapes)
  if (lowest - ep <= 0.0) return 0.0;
  return lowest - ep * ep / (6.0 * (lowest - ep));
}

// The deepest any diced micropolygon dips into the solid {f < rho} (world units), with the
// rates the dicer picks for this view.
double ChordErrorBound(const PatchSet& surface, const Camera& cam, const DiceOptions& dice,
                       double rho, double (*f)(const glm::dvec3&)) {
  double bound = 0.0;
  std::vector<SurfaceSample> samples;
  for (int p = 0; p < surface.NumPatches(); ++p) {
    DicedPatch d;
    if (!DicePatch(surface, 0, p, glm::dmat4(1.0), cam, dice, &d)) continue;
    const Tessellation t = TessellateDomain(surface.Domain(p), d.edgeRates, d.innerRates);
    samples.resize(t.uv.size());
    surface.Evaluate(p, t.uv, samples);
    for (const auto& tri : t.triangles)
      bound = std::max(
          bound, rho - LowestF(samples[tri[0]].P, samples[tri[1]].P, samples[tri[2]].P, rho, f));
  }
  return bound;
}

struct CrackTally {
  int views = 0;
  long certain = 0;  // pixels the criterion said must be fully covered
};

constexpr int kCrackViews = 50;
constexpr int kCrackSize = 64;  // pixels per side of the crack tests' images
constexpr double kRates[] = {0.5, 8.0};

RenderOptions CrackOptions(double rate, uint32_t seed) {
  // Box filter of width 1: a pixel's alpha is the fraction of its own 4 samples that hit,
  // Σw·1/Σw = 1 exactly (x/x in IEEE) when all do, so a single background sample shows.
  RenderOptions opt{.width = kCrackSize, .height = kCrackSize, .samplesPerPixel = 4, .seed = seed};
  opt.filter = "box";
  opt.filterWidth = 1.0f;
  opt.shadingRate = rate;
  return opt;
}

void ExpectNoCrackAnalytic(const char* name, const Solid& solid) {
  auto surface = Load(name);
  ASSERT_TRUE(surface);
  std::mt19937 rng(20261213);
  CrackTally tally[2];
  for (int view = 0; view < kCrackViews; ++view) {
    const CameraDesc desc = RandomView(rng, glm::dvec3(0.0), 2.5, 6.0, 0.3);
    const Scene scene = OneObject(surface, desc);
    const Camera cam(desc, kCrackSize, kCrackSize);
    std::vector<RayProfile> profile(kCrackSize * kCrackSize);
    for (int y = 0; y < kCrackSize; ++y)
      for (int x = 0; x < kCrackSize; ++x)
        profile[y * kCrackSize + x] = PixelProfile(cam, solid, x, y);
    for (int r = 0; r < 2; ++r) {
      const RenderOptions opt = CrackOptions(kRates[r], uint32_t(view));
      std::string error;
      const Image img = Render(scene, opt, &error).image;
      ASSERT_EQ(img.width, kCrackSize) << error;
      const DiceOptions dice = RenderDiceOptions(scene, opt, 0);
      const double delta = ChordErrorBound(*surface, cam, dice, solid.rho, solid.f);
      // The same samples as Render's (same dicing, rasterizer and sample positions), for
      // their depths: a crack in a closed surface mostly shows its far wall, not background.
      Visibility vis;
      DiceAndRasterize(scene, cam, opt, dice, 0, &vis);
      ++tally[r].views;
      for (int y = 0; y < kCrackSize; ++y) {
        for (int x = 0; x < kCrackSize; ++x) {
          const double tDeep = profile[y * kCrackSize + x].FirstDeeperThan(solid.rho, delta);
          if (!std::isfinite(tDeep)) continue;
          ++tally[r].certain;
          ASSERT_EQ(img.Pixel(x, y)[3], 1.0f)
              << name << ": background inside the silhouette at pixel " << x << "," << y
              << ", view " << view << " (eye " << desc.eye.x << "," << desc.eye.y << ","
              << desc.eye.z << "), shading rate " << kRates[r] << ", chord bound " << delta;
          // Every ray through the pixel is inside the mesh by depth tDeep, so each sample's
          // visible point is at most that deep (1e-5 relative: float depth interpolation).
          for (int k = 0; k < 4; ++k) {
            const size_t q = (size_t(y) * kCrackSize + x) * 4 + k;
            ASSERT_NE(vis.samples.id[q], kNoHit) << name << " view " << view;
            ASSERT_LE(vis.samples.depth[q], tDeep * (1.0 + 1e-5))
                << name << ": a sample sees through the surface at pixel " << x << "," << y
                << ", view " << view << ", shading rate " << kRates[r] << ", chord bound " << delta;
          }
        }
      }
    }
  }
  for (int r = 0; r < 2; ++r) {
    ::testing::Test::RecordProperty(std::string("certainPixelsAtRate") + std::to_string(r),
                                    int(tally[r].certain));
    // The criterion looked at real interiors: on average ≥ 300 pixels of the 64² a view
    // (measured: sphere 1522 and 1372, torus 1014 and 685 at rates 0.5 and 8).
    EXPECT_GT(tally[r].certain, 300L * kCrackViews) << "rate " << kRates[r];
  }
}

TEST(RenderInvariantsTest, RationalSphereHasNoCrackFromRandomViews) {
  ExpectNoCrackAnalytic("builtin:sphere", Solid{1.0, &SphereDistance, 1.01});
}

TEST(RenderInvariantsTest, RationalTorusHasNoCrackFromRandomViews) {
  ExpectNoCrackAnalytic("builtin:torus",
                        Solid{kTorusMinorRadius, &TorusDistance, kTorusMajorRadius + 0.26});
}

// Pixels of a visibility buffer (no margin) that are fully covered, and whose samples and
// their 8 neighbours' see one smooth sheet: depths within 3·(2√2 px)·depth/ppu of each other
// (a surface less steep than 71.6°, tan = 3, over the 2√2 px those samples span). That rules
// out contours, where the visible sheet changes: there two silhouettes (a fold of the torus's
// inner wall in front of another) can overlap by less than a coarse mesh's chord error, and
// the coarse mesh then rightly shows a sliver of background that is no crack.
std::vector<char> SmoothlyCoveredPixels(const TileSamples& s, const Camera& cam) {
  const int w = s.region.width, h = s.region.height, spp = s.region.SamplesPerPixel();
  std::vector<float> lo(size_t(w) * h, 1e30f), hi(size_t(w) * h, -1e30f);
  std::vector<char> full(size_t(w) * h, 1);
  for (size_t k = 0; k < s.id.size(); ++k) {
    if (s.id[k] == kNoHit) {
      full[k / spp] = 0;
      continue;
    }
    lo[k / spp] = std::min(lo[k / spp], s.depth[k]);
    hi[k / spp] = std::max(hi[k / spp], s.depth[k]);
  }
  std::vector<char> safe(size_t(w) * h, 0);
  for (int y = 1; y + 1 < h; ++y) {
    for (int x = 1; x + 1 < w; ++x) {
      bool ok = true;
      float a = 1e30f, b = -1e30f;
      for (int j = y - 1; j <= y + 1; ++j)
        for (int i = x - 1; i <= x + 1; ++i) {
          ok = ok && full[j * w + i];
          a = std::min(a, lo[j * w + i]);
          b = std::max(b, hi[j * w + i]);
        }
      safe[y * w + x] = ok && double(b - a) <= 3.0 * 2.0 * std::sqrt(2.0) * a / cam.PixelsPerUnit();
    }
  }
  return safe;
}

// The longest micropolygon edge in 3D, in pixels at its nearer end's depth (a chord seen end-on
// projects short, but its sagitta can lie across the view): both ends lifted back to camera
// space, x_cam = (x − W/2)·depth/ppu.
double LongestEdgePx(const std::vector<DicedPatch>& diced, const Camera& cam) {
  const double s = cam.PixelsPerUnit(), w2 = 0.5 * cam.Width(), h2 = 0.5 * cam.Height();
  auto lift = [&](const DicedVertex& v) {
    return glm::dvec3((v.x - w2) * v.z / s, (v.y - h2) * v.z / s, v.z);
  };
  double longest = 0.0;
  for (const DicedPatch& d : diced) {
    for (const auto& tri : d.triangles) {
      for (int e = 0; e < 3; ++e) {
        const DicedVertex &a = d.vertices[tri[e]], &b = d.vertices[tri[(e + 1) % 3]];
        if (!(a.z > 0.0f && b.z > 0.0f)) continue;
        longest = std::max(longest, glm::length(lift(b) - lift(a)) * s / std::min(a.z, b.z));
      }
    }
  }
  return longest;
}

// How far a diced mesh strays from its surface, in pixels at the depth of the point: the
// distance between the surface and the linear interpolation of its triangle's vertices at the
// three edge midpoints and the centroid (in (u,v)), the largest over all triangles, doubled
// because it is sampled (for a smooth surface the interpolation error is nearly quadratic
// over a micropolygon, so its extremes sit near those points).
double ChordErrorPx(const PatchSet& surface, const std::vector<DicedPatch>& diced,
                    const Camera& cam) {
  double worst = 0.0;
  std::vector<glm::dvec2> uv;
  std::vector<SurfaceSample> out;
  for (const DicedPatch& d : diced) {
    uv.clear();
    for (const auto& tri : d.triangles) {
      glm::dvec2 c[3];
      for (int e = 0; e < 3; ++e) c[e] = {d.vertices[tri[e]].u, d.vertices[tri[e]].v};
      uv.insert(uv.end(), {c[0], c[1], c[2], 0.5 * (c[0] + c[1]), 0.5 * (c[1] + c[2]),
                           0.5 * (c[2] + c[0]), (c[0] + c[1] + c[2]) / 3.0});
    }
    out.resize(uv.size());
    surface.Evaluate(d.patch, uv, out);
    for (size_t t = 0; t < d.triangles.size(); ++t) {
      const SurfaceSample* s = &out[7 * t];
      const glm::dvec3 lerp[4] = {0.5 * (s[0].P + s[1].P), 0.5 * (s[1].P + s[2].P),
                                  0.5 * (s[2].P + s[0].P), (s[0].P + s[1].P + s[2].P) / 3.0};
      for (int k = 0; k < 4; ++k) {
        const double depth = cam.RasterFromWorld(s[3 + k].P).z;
        if (!(depth > 0.0)) continue;
        worst = std::max(worst, glm::length(s[3 + k].P - lerp[k]) * cam.PixelsPerUnit() / depth);
      }
    }
  }
  return 2.0 * worst;
}

TEST(RenderInvariantsTest, CatmarkTorusHasNoCrackFromRandomViews) {
  // No implicit equation for a Catmull-Clark limit surface: the reference is the same surface
  // diced uniformly at rate 48 (sub-pixel micropolygons; every edge of every face at one rate,
  // so no rate mismatch can crack it) and rasterized with the same samples. A pixel must be
  // fully covered when every pixel within M px (Chebyshev) of it is fully covered in the
  // reference, away from contours (SmoothlyCoveredPixels), M = 1 + ⌈Lref/2 + E⌉: Lref the
  // reference's longest micropolygon edge (3D, in pixels at its depth; it interpolates the
  // limit surface and stays within a sagitta, at most half a chord, of it) and E the adaptive
  // mesh's chord error (ChordErrorPx); a silhouette moves by at most the mesh's distance from
  // the surface.
  auto surface = Load(kCatmarkTorus);
  ASSERT_TRUE(surface);
  std::mt19937 rng(612);
  long certain[2] = {0, 0};
  for (int view = 0; view < kCrackViews; ++view) {
    const CameraDesc desc = RandomView(rng, glm::dvec3(0.0), 2.8, 6.0, 0.3);
    const Scene scene = OneObject(surface, desc);
    const Camera cam(desc, kCrackSize, kCrackSize);
    RenderOptions refOpt = CrackOptions(1.0, uint32_t(view));
    DiceOptions refDice = RenderDiceOptions(scene, refOpt, 0);
    refDice.uniformRate = 48;
    Visibility ref;
    DiceAndRasterize(scene, cam, refOpt, refDice, 0, &ref);
    const std::vector<char> refSafe = SmoothlyCoveredPixels(ref.samples, cam);
    const double refEdge = LongestEdgePx(ref.diced, cam);
    for (int r = 0; r < 2; ++r) {
      const RenderOptions opt = CrackOptions(kRates[r], uint32_t(view));
      std::string error;
      const Image img = Render(scene, opt, &error).image;
      ASSERT_EQ(img.width, kCrackSize) << error;
      Visibility adaptive;
      DiceAndRasterize(scene, cam, opt, RenderDiceOptions(scene, opt, 0), 0, &adaptive);
      const double e = ChordErrorPx(*surface, adaptive.diced, cam);
      const int m = 1 + int(std::ceil(0.5 * refEdge + e));
      for (int y = m; y < kCrackSize - m; ++y) {
        for (int x = m; x < kCrackSize - m; ++x) {
          bool inside = true;
          for (int j = y - m; j <= y + m && inside; ++j)
            for (int i = x - m; i <= x + m && inside; ++i) inside = refSafe[j * kCrackSize + i];
          if (!inside) continue;
          ++certain[r];
          ASSERT_EQ(img.Pixel(x, y)[3], 1.0f)
              << "catmark_torus: background inside the silhouette at pixel " << x << "," << y
              << ", view " << view << ", shading rate " << kRates[r] << ", margin " << m;
          // And no sample sees through to a farther wall: its depth is the reference's to
          // within the two meshes' distance from the surface (Lref/2 + E px, 0.01 px of float
          // slack) along a ray at most 71.6° from the normal (SmoothlyCoveredPixels: ×√10,
          // rounded up to 4).
          for (int k = 0; k < 4; ++k) {
            const size_t q = (size_t(y) * kCrackSize + x) * 4 + k;
            const double dRef = ref.samples.depth[q];
            const double tol = 4.0 * (0.5 * refEdge + e + 0.01) * dRef / cam.PixelsPerUnit();
            ASSERT_LE(adaptive.samples.depth[q], dRef + tol)
                << "catmark_torus: a sample sees through the surface at pixel " << x << "," << y
                << ", view " << view << ", shading rate " << kRates[r];
          }
        }
      }
    }
  }
  RecordProperty("certainPixelsLowRate", int(certain[0]));
  RecordProperty("certainPixelsHighRate", int(certain[1]));
  // The margins leave real interiors to look at: ≥ 200 px a view at rate 0.5, ≥ 20 at 8
  // (measured 557 and 48: at rate 8 the coarse mesh's chord error is a few pixels of a tube
  // ~10 px wide).
  EXPECT_GT(certain[0], 200L * kCrackViews);
  EXPECT_GT(certain[1], 20L * kCrackViews);
}

// ---- culling ---------------------------------------------------------------------------------

TEST(RenderInvariantsTest, CullingNeverChangesTheImage) {
  // The teapot from random eyes near and inside its bounds looking at random points, narrow
  // and wide lenses: most patches are off-screen or behind the eye in many views. Render
  // (culling on) must equal, bit for bit, the same pipeline with culling off; and, so that the
  // comparison means something, the same pipeline with culling on (one tile) equals Render.
  auto teapot = Load("builtin:teapot");
  ASSERT_TRUE(teapot);
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int mostlyCulled = 0, nonEmpty = 0, mostlyCulledNonEmpty = 0;  // mostly: ≥ 1/3
  constexpr int kViews = 12;
  for (int view = 0; view < kViews; ++view) {
    // Even views: close-ups of a random point of the surface through a narrow lens (most
    // patches off-screen or behind the eye, the point itself in view); odd views: the teapot
    // from anywhere around it, near or far.
    CameraDesc desc;
    if (view % 2 == 0) {
      const int patch = int((unit(rng) + 1.0) * 0.5 * (teapot->NumPatches() - 1) + 0.5);
      const glm::dvec2 uv(0.5 + 0.4 * unit(rng), 0.5 + 0.4 * unit(rng));
      desc = RandomView(rng, teapot->EvaluateOne(patch, uv).P, 0.8, 3.0, 0.0);
      desc.fovDegrees = 15.0 + 7.5 * (unit(rng) + 1.0);
    } else {
      desc = RandomView(rng, glm::dvec3(0.25, 0.0, 1.5), 3.0, 10.0, 1.5);
    }
    const Scene scene = OneObject(teapot, desc);
    RenderOptions opt{.width = 64, .height = 48, .samplesPerPixel = 4, .seed = uint32_t(view)};
    opt.shadingRate = 2.0;
    std::string error;
    const RenderResult rendered = Render(scene, opt, &error);
    const RenderStats& stats = rendered.stats;
    const Image& img = rendered.image;
    ASSERT_EQ(img.width, 64) << error;
    FilterTable filter;
    ASSERT_TRUE(FilterTable::Create(opt.filter, opt.filterWidth, &filter, &error)) << error;
    DiceOptions dice = RenderDiceOptions(scene, opt, filter.Margin());
    const Image culled = RenderWithDice(scene, opt, dice);
    dice.cull = false;
    const Image unculled = RenderWithDice(scene, opt, dice);
    ASSERT_TRUE(culled.rgba == img.rgba) << "one-tile pipeline differs from Render, view " << view;
    ASSERT_TRUE(unculled.rgba == img.rgba) << "culling changed the image, view " << view;
    bool any = false;
    for (size_t i = 3; i < img.rgba.size(); i += 4) any = any || img.rgba[i] > 0.0f;
    const bool most = 3 * stats.patchesCulled >= stats.patches;
    mostlyCulled += most;
    nonEmpty += any;
    mostlyCulledNonEmpty += most && any;
  }
  RecordProperty("mostlyCulledViews", mostlyCulled);
  RecordProperty("mostlyCulledNonEmptyViews", mostlyCulledNonEmpty);
  // The views exercise both sides: several where culling removes a third of the model or more
  // (measured: 6 of the 8 close-ups, up to 24 of 32 patches; patches whose bounds straddle
  // the eye plane are never culled) while some of it is still in the image, where a wrong cull
  // would show, and ordinary ones.
  EXPECT_GE(mostlyCulledNonEmpty, 4);
  EXPECT_GE(nonEmpty - mostlyCulled, 4);
}

// ---- determinism -----------------------------------------------------------------------------

TEST(RenderInvariantsTest, SameImageWhateverThreadsTilesAndScheduling) {
  // Bézier (teapot), rational (sphere) and Catmull-Clark (catmark_torus, evaluated through
  // Bfr from several threads) objects, random views, both shading frequencies and a filter
  // wider than a pixel (tile margins): every thread count and tile size gives the image of one
  // thread and 32-px tiles, bit for bit.
  auto teapot = Load("builtin:teapot");
  auto sphere = Load("builtin:sphere");
  auto torus = Load(kCatmarkTorus);
  ASSERT_TRUE(teapot && sphere && torus);
  std::mt19937 rng(2026);
  for (int view = 0; view < 4; ++view) {
    Scene scene = OneObject(teapot, RandomView(rng, glm::dvec3(0.5, -1.0, 1.2), 6.0, 11.0, 1.0));
    SceneObject s{sphere};
    s.worldFromObject[3] = glm::dvec4(3.5, 1.5, 1.0, 1.0);
    SceneObject t{torus};
    t.worldFromObject[3] = glm::dvec4(-1.0, -3.0, 1.0, 1.0);
    t.material = 1;
    scene.objects.push_back(s);
    scene.objects.push_back(t);
    Material blue;
    blue.color = glm::vec3(0.2f, 0.3f, 0.9f);
    scene.materials.push_back(blue);
    for (ShadeFrequency freq : {ShadeFrequency::PerPixel, ShadeFrequency::PerSample}) {
      RenderOptions base{.width = 80, .height = 60, .samplesPerPixel = 16, .seed = uint32_t(view)};
      base.shade = freq;
      base.threads = 1;
      base.tileSize = 32;
      std::string error;
      const Image ref = Render(scene, base, &error).image;
      ASSERT_EQ(ref.width, 80) << error;
      bool any = false;
      for (size_t i = 3; i < ref.rgba.size(); i += 4) any = any || ref.rgba[i] > 0.0f;
      EXPECT_TRUE(any) << "view " << view << " shows nothing";
      const int variants[][2] = {{2, 32}, {2, 5}, {2, 1000}, {1, 13}, {2, 1}};
      for (const auto& v : variants) {
        RenderOptions o = base;
        o.threads = v[0];
        o.tileSize = v[1];
        const Image img = Render(scene, o, &error).image;
        ASSERT_EQ(img.rgba.size(), ref.rgba.size()) << error;
        EXPECT_TRUE(img.rgba == ref.rgba) << "view " << view << ", threads " << v[0] << ", tile "
                                          << v[1] << ", per-sample " << int(freq);
      }
    }
  }
}

// ---- adaptive vs uniform ---------------------------------------------------------------------

TEST(RenderInvariantsTest, AdaptiveDicingAgreesWithUniformDicing) {
  // Render (adaptive, shading rate 1 px) against the same pipeline diced uniformly at rate 48
  // per edge (sub-pixel micropolygons here), per-sample shading so that colour is a function
  // of each sample's (u,v) only; 96×96, 16 spp, gaussian filter.
  auto teapot = Load("builtin:teapot");
  auto sphere = Load("builtin:sphere");
  auto torus = Load(kCatmarkTorus);
  ASSERT_TRUE(teapot && sphere && torus);
  std::mt19937 rng(4242);
  struct Case {
    std::shared_ptr<const PatchSet> surface;
    glm::dvec3 centre;
    double minDist, maxDist;
  };
  const Case cases[] = {{teapot, {0.25, 0.0, 1.5}, 7.0, 10.0},
                        {sphere, {0, 0, 0}, 3.0, 5.0},
                        {torus, {0, 0, 0}, 3.0, 5.0}};
  for (int c = 0; c < 3; ++c) {
    for (int view = 0; view < 3; ++view) {
      const Case& k = cases[c];
      const Scene scene =
          OneObject(k.surface, RandomView(rng, k.centre, k.minDist, k.maxDist, 0.2));
      RenderOptions opt{.width = 96, .height = 96, .samplesPerPixel = 16, .seed = uint32_t(view)};
      opt.shade = ShadeFrequency::PerSample;
      std::string error;
      const Image adaptive = Render(scene, opt, &error).image;
      ASSERT_EQ(adaptive.width, 96) << error;
      FilterTable filter;
      ASSERT_TRUE(FilterTable::Create(opt.filter, opt.filterWidth, &filter, &error)) << error;
      DiceOptions dice = RenderDiceOptions(scene, opt, filter.Margin());
      dice.uniformRate = 48;
      const Image uniform = RenderWithDice(scene, opt, dice);
      ASSERT_EQ(uniform.width, 96);
      double sumColour = 0.0, sumAlpha = 0.0, maxColour = 0.0, maxAlpha = 0.0;
      int interior = 0;
      for (size_t i = 0; i < adaptive.rgba.size(); i += 4) {
        const double da = std::abs(adaptive.rgba[i + 3] - uniform.rgba[i + 3]);
        sumAlpha += da;
        maxAlpha = std::max(maxAlpha, da);
        if (adaptive.rgba[i + 3] < 1.0f || uniform.rgba[i + 3] < 1.0f) continue;
        ++interior;
        for (int ch = 0; ch < 3; ++ch) {
          const double d = std::abs(adaptive.rgba[i + ch] - uniform.rgba[i + ch]);
          sumColour += d / 3.0;
          maxColour = std::max(maxColour, d);
        }
      }
      const double meanColour = sumColour / std::max(1, interior), meanAlpha = sumAlpha / (96 * 96);
      RecordProperty("case" + std::to_string(c) + "view" + std::to_string(view),
                     std::to_string(meanColour) + " " + std::to_string(maxColour) + " " +
                         std::to_string(meanAlpha) + " " + std::to_string(maxAlpha));
      ASSERT_GT(interior, 500) << "case " << c << " view " << view;
      // Inside (pixels fully covered in both), colour depends only on each sample's (u,v),
      // which the coarser adaptive micropolygons interpolate a little differently (a few
      // hundredths of a pixel); where colour changes fastest (a highlight, ~0.2 per px; the
      // teapot's spout and handle entering the body, where the nearer surface can flip for a
      // sample) that is a few 1e-2: measured ≤ 0.030 max, ≤ 8e-4 mean over these 9 views.
      EXPECT_LT(maxColour, 0.06) << "case " << c << " view " << view;
      EXPECT_LT(meanColour, 2e-3) << "case " << c << " view " << view;
      // Coverage moves only on the silhouette, by the adaptive mesh's chord error (≪ 1 px at
      // shading rate 1): one or two of the ~30 samples in a pixel's gaussian footprint flip
      // (measured ≤ 0.09); averaged over the image it is ≤ 8e-4 (a 1-px band × a few %).
      EXPECT_LT(maxAlpha, 0.15) << "case " << c << " view " << view;
      EXPECT_LT(meanAlpha, 2e-3) << "case " << c << " view " << view;
    }
  }
}

TEST(RenderInvariantsTest, OutlineErrorStaysUnderTheSamplingError) {
  // RenderDiceOptions keeps the micropolygons' outline within kFlatnessPerSampleSpacing of the
  // sample spacing of the surface's (dicer.h): coarser at low sample counts, where the jitter's
  // own error at an edge is larger. Per sample count, over random views of the teapot small
  // in the frame (patches a few pixels across, where the flatness sets the rates): the
  // coverage's error from the dicing (RMS of alpha against the same samples diced 8 times
  // flatter) must stay a small part of the sampling's (RMS of alpha between two seeds, / √2
  // for the two independent draws).
  auto teapot = Load("builtin:teapot");
  ASSERT_TRUE(teapot);
  constexpr int kSize = 64, kViews = 6;
  for (const int spp : {1, 4, 16, 64}) {
    std::mt19937 rng(9000 + spp);
    double dicing = 0.0, sampling = 0.0;
    for (int view = 0; view < kViews; ++view) {
      const Scene scene =
          OneObject(teapot, RandomView(rng, glm::dvec3(0.25, 0.0, 1.5), 12.0, 20.0, 0.5));
      RenderOptions opt{.width = kSize, .height = kSize, .samplesPerPixel = spp};
      opt.seed = uint32_t(view);
      FilterTable filter;
      std::string error;
      ASSERT_TRUE(FilterTable::Create(opt.filter, opt.filterWidth, &filter, &error)) << error;
      DiceOptions dice = RenderDiceOptions(scene, opt, filter.Margin());
      const Image image = RenderWithDice(scene, opt, dice);
      dice.flatness /= 8.0;
      const Image flatter = RenderWithDice(scene, opt, dice);
      opt.seed += 1000;
      const Image reseeded = Render(scene, opt, &error).image;
      ASSERT_EQ(reseeded.width, kSize) << error;
      for (size_t i = 3; i < image.rgba.size(); i += 4) {
        dicing += std::pow(image.rgba[i] - flatter.rgba[i], 2);
        sampling += std::pow(image.rgba[i] - reseeded.rgba[i], 2) / 2.0;
      }
    }
    const double ratio = std::sqrt(dicing / sampling);
    RecordProperty(
        "spp" + std::to_string(spp),
        std::to_string(std::sqrt(dicing / (kViews * kSize * kSize))) + " " + std::to_string(ratio));
    // Measured over four sets of views: 0.36–0.48 at 1 spp, 0.36–0.47 at 4, 0.48–0.58 at 16
    // and 0.64–0.70 at 64 (the jitter's error falls a little faster than the spacing, see
    // dicer.h). Below 1 the dicing is not what limits an edge's accuracy; 0.85 leaves room for
    // the views' spread. The fixed 0.02 px used before at every count: 0.18, 0.34, 0.52, 1.10.
    EXPECT_GT(sampling, 0.0);
    EXPECT_LT(ratio, 0.85) << spp << " spp";
  }
}

}  // namespace
}  // namespace patchlight
