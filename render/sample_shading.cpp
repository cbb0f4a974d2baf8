// The shading pass: group by patch, batch-evaluate, exact normals to world, Phong or a view.
#include "render/sample_shading.h"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>

namespace patchlight {
namespace {

// A distinct, stable colour per (object, patch): hue from the golden-ratio sequence over a
// hashed index, so neighbouring patch numbers get far-apart hues.
glm::vec3 PatchColour(int object, int patch) {
  const uint32_t index = uint32_t(patch) + 7919u * uint32_t(object);
  const double hue = std::fmod(index * 0.6180339887498949 + 0.1, 1.0) * 6.0;
  const float s = 0.65f, v = 0.9f;
  const int sector = int(hue);
  const float f = float(hue - sector);
  const float p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (sector % 6) {
    case 0:
      return {v, t, p};
    case 1:
      return {q, v, p};
    case 2:
      return {p, v, t};
    case 3:
      return {p, q, v};
    case 4:
      return {t, p, v};
    default:
      return {v, p, q};
  }
}

bool Finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

glm::vec3 Sanitize(glm::vec3 c) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(c[i])) c[i] = 0.0f;
  return c;
}

}  // namespace

ShadingSetup MakeShadingSetup(const Scene& scene, const Camera& camera, RenderMode mode,
                              std::span<const Light> lights) {
  ShadingSetup s;
  s.mode = mode;
  s.scene = &scene;
  s.camera = &camera;
  for (const Light& l : lights) s.lights.push_back(PrepareLight(l));
  for (const SceneObject& o : scene.objects)
    s.normalFromObject.push_back(glm::transpose(glm::inverse(glm::dmat3(o.worldFromObject))));
  return s;
}

bool ShadingModeSupported(RenderMode mode, std::string* error) {
  switch (mode) {
    case RenderMode::Phong:
    case RenderMode::Flat:
    case RenderMode::Normals:
    case RenderMode::UV:
    case RenderMode::Depth:
    case RenderMode::Patch:
      return true;
    case RenderMode::PhongMesh:
    case RenderMode::Gouraud:
    case RenderMode::Facet:
    case RenderMode::Wireframe:
      break;
  }
  if (error) {
    const char* name = mode == RenderMode::PhongMesh ? "phong-mesh"
                       : mode == RenderMode::Gouraud ? "gouraud"
                       : mode == RenderMode::Facet   ? "facet"
                                                     : "wireframe";
    *error = std::string("render mode '") + name +
             "' is not implemented yet (available: phong, flat, normals, uv, depth, patch)";
  }
  return false;
}

int64_t ShadeSamples(const TileSamples& samples, std::span<const DicedPatch* const> patches,
                     const ShadingSetup& setup, ShadingScratch& sc, std::vector<glm::vec3>& colour,
                     int x0, int y0, int x1, int y1, float* minDepth, float* maxDepth) {
  const size_t n = samples.id.size();
  colour.assign(n, glm::vec3(0.0f));  // background stays 0 (the film relies on it)
  const size_t numPatches = patches.size();

  // Counting sort of the hit samples by patch: start[p] .. start[p+1] in `order`.
  sc.start.assign(numPatches + 1, 0);
  for (size_t k = 0; k < n; ++k)
    if (samples.id[k] != kNoHit) ++sc.start[samples.id[k] + 1];
  for (size_t p = 0; p < numPatches; ++p) sc.start[p + 1] += sc.start[p];
  const uint32_t hits = sc.start[numPatches];
  sc.order.resize(hits);
  // Scatter with a running cursor per patch.
  sc.cursor.assign(sc.start.begin(), sc.start.end() - 1);
  for (size_t k = 0; k < n; ++k)
    if (samples.id[k] != kNoHit) sc.order[sc.cursor[samples.id[k]]++] = uint32_t(k);

  const Scene& scene = *setup.scene;
  const Camera& camera = *setup.camera;
  const bool needsGeometry = setup.mode == RenderMode::Phong || setup.mode == RenderMode::Normals;

  for (size_t p = 0; p < numPatches; ++p) {
    const uint32_t b = sc.start[p], e = sc.start[p + 1];
    if (b == e) continue;
    const DicedPatch& dp = *patches[p];
    const SceneObject& obj = scene.objects[dp.object];
    const Material& mat = scene.materials[obj.material];
    const uint32_t count = e - b;

    if (!needsGeometry) {
      const glm::vec3 patchColour = PatchColour(dp.object, dp.patch);
      for (uint32_t i = b; i < e; ++i) {
        const uint32_t k = sc.order[i];
        switch (setup.mode) {
          case RenderMode::Flat:
            colour[k] = mat.color;
            break;
          case RenderMode::UV:
            colour[k] = glm::vec3(std::clamp(samples.u[k], 0.0f, 1.0f),
                                  std::clamp(samples.v[k], 0.0f, 1.0f), 0.0f);
            break;
          case RenderMode::Depth:
            colour[k] = glm::vec3(samples.depth[k]);
            break;
          default:
            colour[k] = patchColour;
            break;
        }
      }
      continue;
    }

    // One batched evaluation per patch.
    sc.uv.resize(count);
    sc.eval.resize(count);
    for (uint32_t i = 0; i < count; ++i) {
      const uint32_t k = sc.order[b + i];
      sc.uv[i] = glm::dvec2(samples.u[k], samples.v[k]);
    }
    obj.surface->Evaluate(dp.patch, sc.uv, sc.eval);
    const glm::dmat3& nm = setup.normalFromObject[dp.object];
    for (uint32_t i = 0; i < count; ++i) {
      const uint32_t k = sc.order[b + i];
      const SurfaceSample& s = sc.eval[i];
      const glm::dvec3 P = glm::dvec3(obj.worldFromObject * glm::dvec4(s.P, 1.0));
      const glm::dvec3 V = camera.ToEye(P);
      // Exact normal to world: N_world ∝ (M⁻¹)ᵀ·N.
      glm::dvec3 N = nm * s.N;
      const double len = glm::length(N);
      const bool defined = s.normalDefined && Finite(N) && len > 0.0;
      N = defined ? N / len : V;  // no normal (cone apex): face the viewer
      if (defined && obj.flipNormals) N = -N;
      if (setup.mode == RenderMode::Normals) {
        colour[k] = Sanitize(glm::vec3(0.5 + 0.5 * N));
        continue;
      }
      // Two-sided: a surface seen from its back is lit with N turned toward the viewer.
      if (glm::dot(N, V) < 0.0) N = -N;
      const ShadingPoint sp{glm::vec3(P), glm::vec3(N), glm::vec3(V)};
      colour[k] = Sanitize(Shade(sp, mat, setup.lights, scene.ambient));
    }
  }

  if (setup.mode == RenderMode::Depth) {
    const SampleRegion& r = samples.region;
    const int spp = r.SamplesPerPixel();
    for (int py = y0; py < y1; ++py) {
      size_t k = (size_t(py - r.y0) * r.width + size_t(x0 - r.x0)) * spp;
      for (int px = x0; px < x1; ++px) {
        for (int s = 0; s < spp; ++s, ++k) {
          if (samples.id[k] == kNoHit) continue;
          *minDepth = std::min(*minDepth, samples.depth[k]);
          *maxDepth = std::max(*maxDepth, samples.depth[k]);
        }
      }
    }
  }
  return hits;
}

}  // namespace patchlight
