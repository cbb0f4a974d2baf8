// Framing: a three-quarter view that fits a scene's surfaces, and a key and a fill light.
#include "render/scene/framing.h"

#include "render/camera.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>
#include <span>
#include <type_traits>
#include <unordered_map>
#include <vector>

namespace patchlight {

namespace {

// The three passes of FrameVisited over the points, each a reduction by minima and maxima:
// Add takes one point, Join another part's result. Minima and maxima are the same in any
// order, so any split of the points gives the result of one pass over a list bit for bit.
struct BoundsPass {
  Bounds3 bounds;
  void Add(const glm::dvec3& p) { bounds.Extend(p); }
  void Join(const BoundsPass& o) { bounds.Extend(o.bounds); }
};

struct ExtentPass {  // the points' extent along `right` and `camUp`, about c
  glm::dvec3 c, right, camUp;
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  void Add(const glm::dvec3& p) {
    x0 = std::min(x0, glm::dot(p - c, right));
    x1 = std::max(x1, glm::dot(p - c, right));
    y0 = std::min(y0, glm::dot(p - c, camUp));
    y1 = std::max(y1, glm::dot(p - c, camUp));
  }
  void Join(const ExtentPass& o) {
    x0 = std::min(x0, o.x0);
    x1 = std::max(x1, o.x1);
    y0 = std::min(y0, o.y0);
    y1 = std::max(y1, o.y1);
  }
};

// A point at (x, y, z) along (right, camUp, toEye) about the target needs |x| ≤ tanH·(D − z)
// and |y| ≤ tanV·(D − z): the distance D is the largest bound of any point.
struct DistancePass {
  glm::dvec3 target, right, camUp, toEye;
  double tanH, tanV, radius, distance;
  void Add(const glm::dvec3& p) {
    const glm::dvec3 r = p - target;
    const double x = glm::dot(r, right), y = glm::dot(r, camUp), z = glm::dot(r, toEye);
    distance = std::max(
        {distance, z + std::abs(x) / tanH, z + std::abs(y) / tanV, z + 0.01 * radius + 1e-9});
  }
  void Join(const DistancePass& o) { distance = std::max(distance, o.distance); }
};

// FramePoints of the points `reduce` passes: reduce(pass) returns `pass` after Add of every
// point (in any order and any number of parts, joined).
template <typename Reduce>
CameraDesc FrameVisited(const Reduce& reduce, double aspect) {
  CameraDesc desc;
  desc.fovDegrees = 30.0;
  desc.up = glm::dvec3(0, 0, 1);
  const Bounds3 bounds = reduce(BoundsPass{}).bounds;
  if (bounds.Empty()) return desc;
  // Three-quarter view from the front (−y), to the right (+x) and above (+z).
  const glm::dvec3 toEye = glm::normalize(glm::dvec3(0.5, -1.0, 0.65));
  const glm::dvec3 forward = -toEye;
  const glm::dvec3 right = glm::normalize(glm::cross(forward, desc.up));
  const glm::dvec3 camUp = glm::cross(right, forward);

  // Aim at the middle of the points' extent across the view (not the bounds' centre, which a
  // three-quarter view shows off-centre), so the model sits in the middle of the image.
  const glm::dvec3 c = bounds.Center();
  const ExtentPass extent = reduce(ExtentPass{.c = c, .right = right, .camUp = camUp});
  desc.target = c + 0.5 * (extent.x0 + extent.x1) * right + 0.5 * (extent.y0 + extent.y1) * camUp;

  // Back off until every point is inside the view with a margin.
  constexpr double kMargin = 0.12;
  const double tanV = std::tan(0.5 * glm::radians(desc.fovDegrees)) * (1.0 - kMargin);
  const double tanH = tanV * std::max(aspect, 1e-6);
  const double radius = 0.5 * glm::length(bounds.Diagonal());
  const double distance = reduce(DistancePass{.target = desc.target,
                                              .right = right,
                                              .camUp = camUp,
                                              .toEye = toEye,
                                              .tanH = tanH,
                                              .tanV = tanV,
                                              .radius = radius,
                                              .distance = radius * 1e-3 + 1e-9})
                              .distance;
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
      [&](auto pass) {
        for (const glm::dvec3& p : points) pass.Add(p);
        return pass;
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
  // on each of FrameVisited's passes (the same products as FramingPoints', so the same bits),
  // the objects in parallel (100,000 instanced teapots place 80 M points a pass).
  std::unordered_map<const PatchSet*, size_t> index;
  std::vector<std::vector<glm::dvec3>> models;
  std::vector<size_t> modelOf;
  for (const SceneObject& object : scene.objects) {
    const auto [it, added] = index.try_emplace(object.surface.get(), models.size());
    if (added) models.push_back(SurfacePoints(*object.surface));
    modelOf.push_back(it->second);
  }
  return FrameVisited(
      [&](const auto& pass) {
        using Pass = std::decay_t<decltype(pass)>;
        return tbb::parallel_reduce(
            tbb::blocked_range<size_t>(0, scene.objects.size()), pass,
            [&](const tbb::blocked_range<size_t>& range, Pass part) {
              for (size_t o = range.begin(); o != range.end(); ++o)
                for (const glm::dvec3& p : models[modelOf[o]])
                  part.Add(glm::dvec3(scene.objects[o].worldFromObject * glm::dvec4(p, 1.0)));
              return part;
            },
            [](Pass a, const Pass& b) {
              a.Join(b);
              return a;
            });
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
