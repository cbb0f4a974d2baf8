// Framing: a three-quarter view that fits a scene's surfaces, and a key and a fill light.
#include "render/scene/framing.h"

#include "render/camera.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>
#include <span>
#include <unordered_map>
#include <vector>

namespace patchlight {

namespace {

// FramePoints of the points `visit` passes to its callback (every point, on each call, in any
// order): the bounds, extents and distance are minima and maxima, the same in any order, so the
// result is FramePoints' of the list bit for bit.
template <typename Visit>
CameraDesc FrameVisited(const Visit& visit, double aspect) {
  CameraDesc desc;
  desc.fovDegrees = 30.0;
  desc.up = glm::dvec3(0, 0, 1);
  Bounds3 bounds;
  visit([&](const glm::dvec3& p) { bounds.Extend(p); });
  if (bounds.Empty()) return desc;
  // Three-quarter view from the front (−y), to the right (+x) and above (+z).
  const glm::dvec3 toEye = glm::normalize(glm::dvec3(0.5, -1.0, 0.65));
  const glm::dvec3 forward = -toEye;
  const glm::dvec3 right = glm::normalize(glm::cross(forward, desc.up));
  const glm::dvec3 camUp = glm::cross(right, forward);

  // Aim at the middle of the points' extent across the view (not the bounds' centre, which a
  // three-quarter view shows off-centre), so the model sits in the middle of the image.
  const glm::dvec3 c = bounds.Center();
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  visit([&](const glm::dvec3& p) {
    x0 = std::min(x0, glm::dot(p - c, right));
    x1 = std::max(x1, glm::dot(p - c, right));
    y0 = std::min(y0, glm::dot(p - c, camUp));
    y1 = std::max(y1, glm::dot(p - c, camUp));
  });
  desc.target = c + 0.5 * (x0 + x1) * right + 0.5 * (y0 + y1) * camUp;

  // Back off until every point is inside the view with a margin: a point at (x, y, z) along
  // (right, camUp, toEye) about the target needs |x| ≤ tanH·(D − z) and |y| ≤ tanV·(D − z).
  constexpr double kMargin = 0.12;
  const double tanV = std::tan(0.5 * glm::radians(desc.fovDegrees)) * (1.0 - kMargin);
  const double tanH = tanV * std::max(aspect, 1e-6);
  const double radius = 0.5 * glm::length(bounds.Diagonal());
  double distance = radius * 1e-3 + 1e-9;
  visit([&](const glm::dvec3& p) {
    const glm::dvec3 r = p - desc.target;
    const double x = glm::dot(r, right), y = glm::dot(r, camUp), z = glm::dot(r, toEye);
    distance = std::max(
        {distance, z + std::abs(x) / tanH, z + std::abs(y) / tanV, z + 0.01 * radius + 1e-9});
  });
  desc.eye = desc.target + distance * toEye;
  // Orthographic users get the same framing: the view height that fits at the target depth.
  desc.orthoHeight = 2.0 * distance * std::tan(0.5 * glm::radians(desc.fovDegrees));
  return desc;
}

// A 5×5 grid per patch, object space: enough to find a model's silhouette extent within a
// few percent, at 25 evaluations per patch (40 k for OpenSubdiv's 1575-face car).
std::vector<glm::dvec3> SurfacePoints(const PatchSet& surface) {
  constexpr int kGrid = 5;
  std::vector<glm::dvec2> uv;
  for (int j = 0; j < kGrid; ++j)
    for (int i = 0; i < kGrid; ++i) uv.emplace_back(i / (kGrid - 1.0), j / (kGrid - 1.0));
  std::vector<glm::dvec2> triangleUV;
  for (const glm::dvec2& p : uv)
    if (p.x + p.y <= 1.0) triangleUV.push_back(p);
  // Patch by patch in order, the patches in parallel (a cage's 1575 faces take ~10 ms).
  const int patches = surface.NumPatches();
  const auto at = [&](int patch) -> std::span<const glm::dvec2> {
    return surface.Domain(patch) == PatchDomain::Triangle ? triangleUV : uv;
  };
  std::vector<size_t> first(size_t(patches) + 1, 0);
  for (int patch = 0; patch < patches; ++patch) first[patch + 1] = first[patch] + at(patch).size();
  std::vector<glm::dvec3> points(first.back());
  tbb::parallel_for(tbb::blocked_range<int>(0, patches, 16), [&](const auto& range) {
    std::vector<SurfaceSample> samples(uv.size());
    for (int patch = range.begin(); patch != range.end(); ++patch) {
      std::span<SurfaceSample> out(samples.data(), at(patch).size());
      surface.Evaluate(patch, at(patch), out);
      for (size_t k = 0; k < out.size(); ++k) points[first[patch] + k] = out[k].P;
    }
  });
  return points;
}

}  // namespace

CameraDesc FramePoints(std::span<const glm::dvec3> points, double aspect) {
  return FrameVisited(
      [&](const auto& f) {
        for (const glm::dvec3& p : points) f(p);
      },
      aspect);
}

CameraDesc FrameBounds(const Bounds3& bounds, double aspect) {
  std::vector<glm::dvec3> corners;
  if (!bounds.Empty())
    for (int k = 0; k < 8; ++k)
      corners.emplace_back((k & 1) ? bounds.max.x : bounds.min.x,
                           (k & 2) ? bounds.max.y : bounds.min.y,
                           (k & 4) ? bounds.max.z : bounds.min.z);
  return FramePoints(corners, aspect);
}

std::vector<glm::dvec3> FramingPoints(const Scene& scene) {
  std::vector<glm::dvec3> points;
  for (const SceneObject& object : scene.objects)
    for (const glm::dvec3& p : SurfacePoints(*object.surface))
      points.emplace_back(object.worldFromObject * glm::dvec4(p, 1.0));
  return points;
}

CameraDesc FrameSceneSurfaces(const Scene& scene, double aspect) {
  // Each distinct model evaluated once; its points placed by every object that references it,
  // on each of FrameVisited's passes (the same products as FramingPoints', so the same bits).
  // The same order as FramingPoints' list too: object by object.
  std::unordered_map<const PatchSet*, size_t> index;
  std::vector<std::vector<glm::dvec3>> models;
  std::vector<size_t> modelOf;
  for (const SceneObject& object : scene.objects) {
    const auto [it, added] = index.try_emplace(object.surface.get(), models.size());
    if (added) models.push_back(SurfacePoints(*object.surface));
    modelOf.push_back(it->second);
  }
  return FrameVisited(
      [&](const auto& f) {
        for (size_t o = 0; o < scene.objects.size(); ++o)
          for (const glm::dvec3& p : models[modelOf[o]])
            f(glm::dvec3(scene.objects[o].worldFromObject * glm::dvec4(p, 1.0)));
      },
      aspect);
}

std::vector<Light> DefaultLights(const CameraDesc& camera, const Bounds3& bounds) {
  const glm::dvec3 target = bounds.Empty() ? camera.target : bounds.Center();
  glm::dvec3 toEye = camera.eye - target;
  double distance = glm::length(toEye);
  if (distance <= 0.0) {
    toEye = glm::dvec3(0, -1, 0);
    distance = 1.0;
  }
  toEye /= distance;
  const glm::dvec3 up = UsableUp(-toEye, camera.up);
  const glm::dvec3 right = glm::normalize(glm::cross(-toEye, up));
  const glm::dvec3 camUp = glm::cross(right, -toEye);

  // Key: a point light to the left of the camera and a little above its line of sight. The
  // framed view already looks down 30°, so a key much higher than the camera would put the
  // highlight (where N ≈ H = (L+V)/|L+V|) on surfaces facing steeply up, such as the teapot's
  // lid; here it falls on the upper left of the body, and the forms read from the gradient.
  Light key;
  key.type = LightType::Point;
  key.position = glm::vec3(target + distance * (0.8 * toEye - 0.8 * right + 0.1 * camUp));
  key.intensity = glm::vec3(0.85f);
  // Fill: a dim, slightly cool directional light from the right and a little below, so the
  // side turned away from the key is not black.
  Light fill;
  fill.type = LightType::Directional;
  fill.direction = glm::vec3(glm::normalize(-(0.5 * toEye + 0.9 * right - 0.3 * camUp)));
  fill.intensity = glm::vec3(0.16f, 0.18f, 0.22f);
  return {key, fill};
}

}  // namespace patchlight
