// Animated cameras: PCHIP key tracks, the turntable orbit, the frame seed, and the render of one
// frame of a scene file.
#include "render/scene/camera_path.h"

#include "render/renderer.h"  // FrameScene
#include "render/scene/scene_file.h"

#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>

namespace patchlight {
namespace {

// -1, 0 or +1.
double Sign(double v) {
  return double(v > 0.0) - double(v < 0.0);
}

// PCHIP's tangent at key k of one coordinate (Fritsch & Carlson 1980, in the form of Moler,
// "Numerical Computing with MATLAB" §3.4): at an interior key the weighted harmonic mean of the
// two secants, 0 where they differ in sign or one is 0 (a local extremum stays one, so no
// overshoot); at an end key a one-sided three-point estimate, limited to keep the end segment
// monotone. h[i] is the width of segment i, d[i] its secant slope.
double PchipTangent(const double* h, const double* d, int segments, int k) {
  if (segments == 1) return d[0];  // two keys: the straight line
  auto endTangent = [](double h0, double h1, double d0, double d1) {
    const double m = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (Sign(m) != Sign(d0)) return 0.0;
    if (Sign(d0) != Sign(d1) && std::abs(m) > std::abs(3.0 * d0)) return 3.0 * d0;
    return m;
  };
  if (k == 0) return endTangent(h[0], h[1], d[0], d[1]);
  if (k == segments)
    return endTangent(h[segments - 1], h[segments - 2], d[segments - 1], d[segments - 2]);
  if (Sign(d[k - 1]) * Sign(d[k]) <= 0.0) return 0.0;
  const double w1 = 2.0 * h[k] + h[k - 1], w2 = h[k] + 2.0 * h[k - 1];
  return (w1 + w2) / (w1 / d[k - 1] + w2 / d[k]);
}

// The look-at frame exists: eye ≠ target, up non-zero and not along the view (the same 1e-9
// bound on |sin| as the scene reader's: below it the camera's x axis is pure rounding).
const char* LookAtProblem(const CameraDesc& c) {
  const glm::dvec3 view = c.target - c.eye;
  if (view == glm::dvec3(0.0)) return "the camera's eye and target coincide";
  const double upLength = glm::length(c.up);
  if (!(upLength > 0.0) || glm::length(glm::cross(glm::normalize(view), c.up / upLength)) < 1e-9)
    return "up is zero or parallel to the view direction";
  return nullptr;
}

}  // namespace

template <int N>
glm::vec<N, double> EvaluateTrack(const KeyTrack<N>& track, double t) {
  const std::vector<int>& f = track.frames;
  const int n = int(f.size());
  if (!(t > f.front())) return track.values.front();
  if (!(t < f.back())) return track.values.back();
  // Segment i: f[i] <= t < f[i+1]; a key frame returns its value as written.
  const int i = int(std::upper_bound(f.begin(), f.end(), t) - f.begin()) - 1;
  if (t == f[i]) return track.values[i];
  const double h = double(f[i + 1]) - double(f[i]);
  const double s = (t - double(f[i])) / h;
  // Cubic Hermite basis (h10, h01, h11; h00 = 1 − h01) at s.
  const double s2 = s * s, s3 = s2 * s;
  const double h10 = s3 - 2.0 * s2 + s;
  const double h01 = -2.0 * s3 + 3.0 * s2, h11 = s3 - s2;
  // Every segment's width and, per coordinate, secant: a track has a handful of keys, and the
  // tangents at keys i and i+1 read the secants next to them.
  std::vector<double> widths(n - 1), slopes(n - 1);
  for (int k = 0; k + 1 < n; ++k) widths[k] = double(f[k + 1]) - double(f[k]);
  glm::vec<N, double> result;
  for (int c = 0; c < N; ++c) {
    for (int k = 0; k + 1 < n; ++k)
      slopes[k] = (track.values[k + 1][c] - track.values[k][c]) / widths[k];
    const double m0 = PchipTangent(widths.data(), slopes.data(), n - 1, i);
    const double m1 = PchipTangent(widths.data(), slopes.data(), n - 1, i + 1);
    // h00·y0 + h01·y1 written as y0 + h01·(y1 − y0) (h00 = 1 − h01): a flat segment stays
    // exactly flat.
    const double y0 = track.values[i][c], y1 = track.values[i + 1][c];
    result[c] = y0 + h01 * (y1 - y0) + h * (h10 * m0 + h11 * m1);
  }
  return result;
}

template glm::vec<1, double> EvaluateTrack(const KeyTrack<1>&, double);
template glm::vec<3, double> EvaluateTrack(const KeyTrack<3>&, double);

CameraSettings KeyedCameraAt(const CameraKeys& keys, double t) {
  CameraSettings c;
  if (!keys.eye.Empty()) c.eye = EvaluateTrack(keys.eye, t);
  if (!keys.target.Empty()) c.target = EvaluateTrack(keys.target, t);
  if (!keys.up.Empty()) c.up = EvaluateTrack(keys.up, t);
  if (!keys.fovDegrees.Empty()) c.fovDegrees = EvaluateTrack(keys.fovDegrees, t).x;
  if (!keys.orthoHeight.Empty()) c.orthoHeight = EvaluateTrack(keys.orthoHeight, t).x;
  return c;
}

CameraDesc TurntableCamera(const CameraDesc& base, const Turntable& turntable, int frame) {
  // The eye in spherical coordinates about the target: azimuth in the plane normal to up
  // (from the base eye's direction a towards b = up × a), elevation above that plane.
  const glm::dvec3 up = glm::normalize(base.up);
  const glm::dvec3 d = base.eye - base.target;
  const double radius = glm::length(d);
  const double along = glm::dot(d, up);
  const glm::dvec3 across = d - along * up;
  const glm::dvec3 a = glm::normalize(across);
  const glm::dvec3 b = glm::cross(up, a);
  const double elevation = turntable.elevationDegrees ? glm::radians(*turntable.elevationDegrees)
                                                      : std::atan2(along, glm::length(across));
  // The frame's step of the turn, taken modulo N first: frame N is frame 0 bit for bit.
  const int step = frame % turntable.frames;
  const double azimuth = glm::radians(turntable.startDegrees) +
                         glm::two_pi<double>() * double(step) / double(turntable.frames);
  CameraDesc c = base;
  c.eye = base.target +
          radius * (std::cos(elevation) * (std::cos(azimuth) * a + std::sin(azimuth) * b) +
                    std::sin(elevation) * up);
  return c;
}

uint32_t FrameSeed(uint32_t seed, int frame) {
  // murmur3's fmix32: a bijection of 32-bit words with fmix32(0) = 0.
  uint32_t h = uint32_t(frame);
  h ^= h >> 16;
  h *= 0x85ebca6bu;
  h ^= h >> 13;
  h *= 0xc2b2ae35u;
  h ^= h >> 16;
  return seed ^ h;
}

std::optional<ResolvedRender> ResolveFrame(
    const SceneFile& file, const std::string& sceneName, const RenderSettings& over,
    std::span<const std::shared_ptr<const PatchSet>> surfaces, int frame, std::string* error) {
  const CameraPath& path = file.cameraPath;
  RenderSettings settings = file.settings;
  if (!path.keys.Empty()) {
    RenderSettings keyed;
    keyed.camera = KeyedCameraAt(path.keys, double(frame));
    settings.Overlay(keyed);
  }
  settings.Overlay(over);
  ResolvedRender render = Resolve(settings, file.materials, file.objects, surfaces);
  render.options.seed = FrameSeed(render.options.seed, frame);
  if (!path.Animated()) return render;

  auto fail = [&](const char* problem) {
    if (error) *error = sceneName + ": frame " + std::to_string(frame) + ": " + problem;
    return std::nullopt;
  };
  if (path.turntable) {
    const CameraDesc base =
        render.scene.autoCamera ? FrameScene(render.scene, render.options) : render.scene.camera;
    if (const char* problem = LookAtProblem(base)) return fail(problem);
    render.scene.camera = TurntableCamera(base, *path.turntable, frame);
    render.scene.autoCamera = false;
  }
  if (const char* problem = LookAtProblem(render.scene.camera)) return fail(problem);
  return render;
}

}  // namespace patchlight
