// Animated cameras (render/scene/camera_path.h): key tracks, turntables, the frame seed, the
// scene file's animation blocks and ResolveFrame.
#include "render/scene/camera_path.h"
#include "render/renderer.h"
#include "render/scene/scene_file.h"
#include "surfaces/builtin_models.h"

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <vector>

namespace patchlight {
namespace {

// Irregular key spacing, local extrema (x and y at 7), a flat stretch (z from 10 on) and an
// interior -0.0, which only a bit-exact key survives (−0 + 0 is +0).
KeyTrack<3> SampleTrack() {
  KeyTrack<3> t;
  t.frames = {0, 7, 10, 31, 40};
  t.values = {glm::dvec3(1.0, 1.0, 0.1), glm::dvec3(-0.0, 9.75, 0.3),
              glm::dvec3(3.0, -4.0, 1.0 / 3.0), glm::dvec3(11.0, -3.0, 1.0 / 3.0),
              glm::dvec3(4.0, 0.0, 1.0 / 3.0)};
  return t;
}

double LargestSecant(const KeyTrack<3>& t) {
  double largest = 0.0;
  for (size_t k = 0; k + 1 < t.frames.size(); ++k)
    for (int c = 0; c < 3; ++c)
      largest = std::max(largest, std::abs(t.values[k + 1][c] - t.values[k][c]) /
                                      double(t.frames[k + 1] - t.frames[k]));
  return largest;
}

TEST(CameraPath, KeysAreHitBitForBit) {
  const KeyTrack<3> t = SampleTrack();
  for (size_t k = 0; k < t.frames.size(); ++k) {
    const glm::dvec3 v = EvaluateTrack(t, double(t.frames[k]));
    EXPECT_EQ(std::memcmp(&v, &t.values[k], sizeof v), 0) << "key " << k;
  }
  // Held outside the keys.
  EXPECT_EQ(EvaluateTrack(t, -5.0), t.values.front());
  EXPECT_EQ(EvaluateTrack(t, 1e6), t.values.back());
  // One key: constant.
  KeyTrack<1> one;
  one.frames = {12};
  one.values = {glm::dvec1(33.0)};
  EXPECT_EQ(EvaluateTrack(one, 0.0).x, 33.0);
  EXPECT_EQ(EvaluateTrack(one, 99.0).x, 33.0);
}

TEST(CameraPath, TracksAreSmoothAndStayBetweenKeys) {
  const KeyTrack<3> t = SampleTrack();
  const double dmax = LargestSecant(t);
  const double hmin = 3.0;  // the narrowest segment, frames 7..10
  // On a segment of width h with end tangents m0, m1 (PCHIP keeps |m| ≤ 3·|secant| ≤ 3·dmax),
  // the Hermite cubic's derivative is 6s(1−s)δ + (1−4s+3s²)m0 + (3s²−2s)m1, at most
  // 1.5·dmax + 3·dmax + 3·dmax = 7.5·dmax; its second derivative is at most
  // (6·dmax + 4·3·dmax + 2·3·dmax)/h ≤ 24·dmax/hmin.
  const double slopeBound = 7.5 * dmax, curvatureBound = 24.0 * dmax / hmin;
  const double dt = 1.0 / 64.0;  // exact in binary, so t lands on every key
  for (double t0 = 0.0; t0 < 40.0; t0 += dt) {
    const glm::dvec3 a = EvaluateTrack(t, t0), b = EvaluateTrack(t, t0 + dt);
    for (int c = 0; c < 3; ++c) EXPECT_LE(std::abs(b[c] - a[c]) / dt, slopeBound) << t0;
    // Never beyond the keys of its segment (no overshoot), coordinate by coordinate.
    // In exact arithmetic; here up to the rounding of one evaluation's few operations (4 ulp
    // of the largest value, |y| ≤ 11).
    const double rounding = 4.0 * 11.0 * std::numeric_limits<double>::epsilon();
    const size_t k = std::upper_bound(t.frames.begin(), t.frames.end(), t0) - t.frames.begin() - 1;
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(a[c], std::min(t.values[k][c], t.values[k + 1][c]) - rounding) << t0;
      EXPECT_LE(a[c], std::max(t.values[k][c], t.values[k + 1][c]) + rounding) << t0;
    }
    // A flat stretch (z from frame 10 on) is exactly flat.
    if (t0 >= 10.0) {
      EXPECT_EQ(a.z, 1.0 / 3.0) << t0;
    }
  }
  // C1 at the interior keys: one-sided differences over e differ from the derivative by at most
  // e/2 · curvatureBound each, so they differ from each other by at most e · curvatureBound
  // (a kink, e.g. straight lines between keys, gives a jump of order dmax = 3.5 here).
  const double e = 1e-4;
  for (size_t k = 1; k + 1 < t.frames.size(); ++k) {
    const double f = t.frames[k];
    const glm::dvec3 left = (EvaluateTrack(t, f) - EvaluateTrack(t, f - e)) / e;
    const glm::dvec3 right = (EvaluateTrack(t, f + e) - EvaluateTrack(t, f)) / e;
    for (int c = 0; c < 3; ++c) EXPECT_LE(std::abs(right[c] - left[c]), e * curvatureBound) << k;
  }
}

TEST(CameraPath, KeyedCameraGivesOnlyTheKeyedParts) {
  CameraKeys keys;
  keys.fovDegrees.frames = {0, 10};
  keys.fovDegrees.values = {glm::dvec1(20.0), glm::dvec1(40.0)};
  const CameraSettings c = KeyedCameraAt(keys, 5.0);
  EXPECT_FALSE(c.eye || c.target || c.up || c.orthoHeight || c.projection);
  ASSERT_TRUE(c.fovDegrees);
  EXPECT_NEAR(*c.fovDegrees, 30.0, 1e-12);  // two keys: a straight line
}

CameraDesc TiltedCamera() {
  return CameraDesc{.eye = {3.0, -7.0, 4.0}, .target = {0.5, 0.2, 1.0}, .up = {0.0, 0.3, 2.0}};
}

TEST(CameraPath, TurntableClosesAndKeepsItsDistance) {
  const CameraDesc base = TiltedCamera();
  const glm::dvec3 up = glm::normalize(base.up);
  const double radius = glm::distance(base.eye, base.target);
  const double height = glm::dot(base.eye - base.target, up);
  for (int n : {1, 2, 7, 120}) {
    const Turntable t{.frames = n, .startDegrees = 0.0, .elevationDegrees = std::nullopt};
    const CameraDesc first = TurntableCamera(base, t, 0);
    EXPECT_LE(glm::distance(first.eye, base.eye), 1e-12 * radius) << n;  // start 0: the base
    EXPECT_LE(glm::distance(TurntableCamera(base, t, n).eye, first.eye), 1e-12 * radius) << n;
    EXPECT_LE(glm::distance(TurntableCamera(base, t, 3 * n).eye, first.eye), 1e-12 * radius);
    glm::dvec3 previous = first.eye;
    for (int f = 1; f <= n; ++f) {
      const CameraDesc c = TurntableCamera(base, t, f);
      EXPECT_EQ(c.target, base.target);
      EXPECT_EQ(c.up, base.up);
      EXPECT_NEAR(glm::distance(c.eye, c.target), radius, 1e-12 * radius) << f;
      EXPECT_NEAR(glm::dot(c.eye - c.target, up), height, 1e-12 * radius) << f;
      // Successive eyes are 360°/N apart about up: a chord of 2·r_h·sin(π/N), with r_h the
      // eye's distance from the axis.
      const double axisDistance = std::sqrt(radius * radius - height * height);
      EXPECT_NEAR(glm::distance(c.eye, previous),
                  2.0 * axisDistance * std::sin(glm::pi<double>() / n), 1e-12 * radius)
          << n << " " << f;
      previous = c.eye;
    }
  }
}

TEST(CameraPath, TurntableStartAndElevation) {
  const CameraDesc base = TiltedCamera();
  const glm::dvec3 up = glm::normalize(base.up);
  const double radius = glm::distance(base.eye, base.target);
  const Turntable t{.frames = 8, .startDegrees = 90.0, .elevationDegrees = 30.0};
  for (int f = 0; f < 8; ++f) {
    const CameraDesc c = TurntableCamera(base, t, f);
    EXPECT_NEAR(glm::dot(glm::normalize(c.eye - c.target), up), 0.5, 1e-12);  // sin 30°
    EXPECT_NEAR(glm::distance(c.eye, c.target), radius, 1e-12 * radius);
  }
  // Frame 2 of 8 from 90° is frame 0 of a turntable starting at 180°.
  const Turntable half{.frames = 8, .startDegrees = 180.0, .elevationDegrees = 30.0};
  EXPECT_LE(glm::distance(TurntableCamera(base, t, 2).eye, TurntableCamera(base, half, 0).eye),
            1e-12 * radius);
  // Right-handed about up: a quarter turn takes the horizontal direction a to up × a.
  const glm::dvec3 d = base.eye - base.target;
  const glm::dvec3 a = glm::normalize(d - glm::dot(d, up) * up);
  const CameraDesc quarter =
      TurntableCamera(base, Turntable{.frames = 4, .startDegrees = 0.0, .elevationDegrees = {}}, 1);
  const glm::dvec3 q = quarter.eye - quarter.target;
  EXPECT_NEAR(glm::dot(glm::normalize(q - glm::dot(q, up) * up), glm::cross(up, a)), 1.0, 1e-12);
}

TEST(CameraPath, FrameSeedKeepsFrameZeroAndSeparatesFrames) {
  for (uint32_t seed : {0u, 1u, 7u, 0xffffffffu}) EXPECT_EQ(FrameSeed(seed, 0), seed);
  std::set<uint32_t> seen;
  for (int f = 0; f < 10000; ++f) seen.insert(FrameSeed(7u, f));
  EXPECT_EQ(seen.size(), 10000u);
}

std::optional<SceneFile> Parse(const std::string& text, std::string* error) {
  return ReadSceneText(text, "scene.json", "", error);
}

TEST(CameraPath, SceneKeysAndTurntable) {
  std::string error;
  std::optional<SceneFile> s = Parse(
      R"({"camera": {"fov": 30, "keys": [{"frame": 0, "eye": [0, -10, 2], "up": [0, 0, 1]},
                                          {"frame": 24, "eye": [10, 0, 2]},
                                          {"frame": 48, "target": [0, 0, 1]}]}})",
      &error);
  ASSERT_TRUE(s) << error;
  const CameraKeys& k = s->cameraPath.keys;
  EXPECT_EQ(k.eye.frames, (std::vector<int>{0, 24}));
  EXPECT_EQ(k.up.frames, (std::vector<int>{0}));
  EXPECT_EQ(k.target.frames, (std::vector<int>{48}));
  EXPECT_TRUE(k.fovDegrees.Empty());
  EXPECT_FALSE(s->cameraPath.turntable);
  // A keyed eye makes the camera whole, like a still one: the unkeyed parts are the defaults.
  EXPECT_FALSE(s->settings.camera.target || s->settings.camera.up);
  EXPECT_EQ(s->settings.camera.orthoHeight, CameraDesc{}.orthoHeight);
  EXPECT_EQ(s->settings.camera.fovDegrees, 30.0);

  s = Parse(R"({"camera": {"turntable": {"frames": 36, "start": 45, "elevation": -10}}})", &error);
  ASSERT_TRUE(s) << error;
  ASSERT_TRUE(s->cameraPath.turntable);
  EXPECT_EQ(s->cameraPath.turntable->frames, 36);
  EXPECT_EQ(s->cameraPath.turntable->startDegrees, 45.0);
  EXPECT_EQ(s->cameraPath.turntable->elevationDegrees, -10.0);
  EXPECT_TRUE(s->settings.camera.Empty());  // still framed
}

TEST(CameraPath, SceneErrorsNameTheJsonPath) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"camera": {"keys": []}})", "scene.json: /camera/keys: expected a non-empty array"},
      {R"({"camera": {"keys": [{"eye": [0, 1, 2]}]}})",
       "scene.json: /camera/keys/0/frame: missing (expected the key's frame"},
      {R"({"camera": {"keys": [{"frame": 3, "eye": [0, 1, 2]}, {"frame": 3, "fov": 20}]}})",
       "scene.json: /camera/keys/1/frame: expected frames in increasing order, got 3 after 3"},
      {R"({"camera": {"keys": [{"frame": -1, "eye": [0, 1, 2]}]}})",
       "scene.json: /camera/keys/0/frame: expected an integer in [0, 999999999], got -1"},
      {R"({"camera": {"keys": [{"frame": 0}]}})",
       "scene.json: /camera/keys/0: the key gives only its frame"},
      {R"({"camera": {"keys": [{"frame": 0, "fov": 180}]}})",
       "scene.json: /camera/keys/0/fov: expected degrees in (0, 180), got 180"},
      {R"({"camera": {"keys": [{"frame": 0, "up": [0, 0, 0]}]}})",
       "scene.json: /camera/keys/0/up: expected a non-zero vector"},
      {R"({"camera": {"keys": [{"frame": 0, "ortho_height": 0}]}})",
       "scene.json: /camera/keys/0/ortho_height: expected a number > 0"},
      {R"({"camera": {"keys": [{"frame": 0, "eye": [1, 2]}]}})",
       "scene.json: /camera/keys/0/eye: expected an array of 3 numbers"},
      {R"({"camera": {"keys": [{"frame": 0, "zoom": 2}]}})",
       "scene.json: /camera/keys/0/zoom: unknown key"},
      {R"({"camera": {"eye": [0, -5, 0], "keys": [{"frame": 0, "eye": [0, 1, 2]}]}})",
       "scene.json: /camera/keys/0/eye: eye is also given outside the keys"},
      {R"({"camera": {"turntable": {"frames": 0}}})",
       "scene.json: /camera/turntable/frames: expected an integer in [1, 999999999], got 0"},
      {R"({"camera": {"turntable": {}}})",
       "scene.json: /camera/turntable/frames: missing (expected the frames of a full turn"},
      {R"({"camera": {"turntable": {"frames": 10, "elevation": 90}}})",
       "scene.json: /camera/turntable/elevation: expected a number ≥ -89 and ≤ 89, got 90"},
      {R"({"camera": {"turntable": {"frames": 10, "spin": 1}}})",
       "scene.json: /camera/turntable/spin: unknown key"},
      {R"({"camera": {"turntable": {"frames": 4}, "keys": [{"frame": 0, "fov": 20}]}})",
       "scene.json: /camera/turntable: a camera has keys or a turntable, not both"},
  };
  for (const auto& [text, expected] : cases) {
    std::string error;
    EXPECT_FALSE(Parse(text, &error)) << text;
    EXPECT_TRUE(error.starts_with(expected)) << text << "\n  got: " << error;
    EXPECT_EQ(error.find('\n'), std::string::npos);
  }
}

struct Teapot {
  std::vector<std::shared_ptr<const PatchSet>> surfaces;
  Teapot() {
    std::string error;
    surfaces.push_back(BuiltinModel("builtin:teapot", &error));
  }
};

SceneFile TeapotScene(const std::string& camera) {
  std::string error;
  std::optional<SceneFile> s =
      Parse(R"({"image": {"seed": 5}, "objects": [{"model": "builtin:teapot"}], "camera": )" +
                camera + "}",
            &error);
  EXPECT_TRUE(s) << error;
  return s.value_or(SceneFile{});
}

TEST(CameraPath, FrameZeroOfAStillSceneIsResolve) {
  const Teapot teapot;
  for (const char* camera : {R"({"fov": 25})", R"({"eye": [1, -9, 3]})"}) {
    const SceneFile file = TeapotScene(camera);
    const ResolvedRender plain =
        Resolve(file.settings, file.materials, file.objects, teapot.surfaces);
    std::string error;
    const std::optional<ResolvedRender> frame0 =
        ResolveFrame(file, "scene.json", RenderSettings{}, teapot.surfaces, 0, &error);
    ASSERT_TRUE(frame0) << error;
    EXPECT_EQ(frame0->options.seed, plain.options.seed);
    EXPECT_EQ(frame0->scene.camera.eye, plain.scene.camera.eye);
    EXPECT_EQ(frame0->scene.camera.fovDegrees, plain.scene.camera.fovDegrees);
    const std::optional<ResolvedRender> frame3 =
        ResolveFrame(file, "scene.json", RenderSettings{}, teapot.surfaces, 3, &error);
    ASSERT_TRUE(frame3) << error;
    EXPECT_EQ(frame3->options.seed, FrameSeed(5, 3));
    EXPECT_EQ(frame3->scene.camera.eye, plain.scene.camera.eye);  // a still camera
  }
}

TEST(CameraPath, ResolveFrameTurnsTheFramedCamera) {
  const Teapot teapot;
  const SceneFile file = TeapotScene(R"({"turntable": {"frames": 12}})");
  const ResolvedRender still =
      Resolve(file.settings, file.materials, file.objects, teapot.surfaces);
  ASSERT_TRUE(still.scene.autoCamera);
  const CameraDesc framed = FrameScene(still.scene, still.options);
  const double radius = glm::distance(framed.eye, framed.target);
  std::string error;
  for (int f : {0, 5, 12}) {
    const std::optional<ResolvedRender> r =
        ResolveFrame(file, "scene.json", RenderSettings{}, teapot.surfaces, f, &error);
    ASSERT_TRUE(r) << error;
    EXPECT_FALSE(r->scene.autoCamera);
    EXPECT_EQ(r->scene.camera.target, framed.target);
    EXPECT_NEAR(glm::distance(r->scene.camera.eye, framed.target), radius, 1e-12 * radius);
    if (f % 12 == 0) {
      EXPECT_LE(glm::distance(r->scene.camera.eye, framed.eye), 1e-12 * radius);
    }
  }
  // The command line's eye is where the turn starts.
  RenderSettings over;
  over.camera.eye = glm::dvec3(0.0, -20.0, 1.0);
  const std::optional<ResolvedRender> r =
      ResolveFrame(file, "scene.json", over, teapot.surfaces, 0, &error);
  ASSERT_TRUE(r) << error;
  EXPECT_LE(glm::distance(r->scene.camera.eye, *over.camera.eye), 1e-12 * 20.0);
}

TEST(CameraPath, ResolveFrameRefusesADegenerateFrame) {
  const Teapot teapot;
  // Two keys: a straight line through the target, reached exactly at frame 5.
  const SceneFile file = TeapotScene(
      R"({"target": [0, 0, 0], "keys": [{"frame": 0, "eye": [0, -5, 0]},
                                         {"frame": 10, "eye": [0, 5, 0]}]})");
  std::string error;
  EXPECT_TRUE(ResolveFrame(file, "scene.json", RenderSettings{}, teapot.surfaces, 4, &error));
  EXPECT_FALSE(ResolveFrame(file, "scene.json", RenderSettings{}, teapot.surfaces, 5, &error));
  EXPECT_EQ(error, "scene.json: frame 5: the camera's eye and target coincide");
}

}  // namespace
}  // namespace patchlight
