// The shading pass: group by patch, batch-evaluate, exact normals to world, Phong or a view.
#include "render/sample_shading.h"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <array>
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

// Interpolates per-vertex values of micropolygon t at barycentrics (b1, b2) of vertices 1, 2.
template <typename T>
T Interpolate(const std::vector<T>& values, const std::array<uint32_t, 3>& t, float b1, float b2) {
  const T& a = values[t[0]];
  return a + b1 * (values[t[1]] - a) + b2 * (values[t[2]] - a);
}

// Wireframe: the fraction of a pixel from the nearest isoline k/kIsolines of a parameter whose
// screen gradient is `grad`, and whether that isoline is a patch boundary (k = 0 or kIsolines).
constexpr int kIsolines = 4;
constexpr float kLineHalfWidth = 0.6f;  // pixels
float IsolineDistance(float t, glm::vec2 grad, bool* boundary) {
  const float scaled = t * kIsolines;
  const float nearest = std::round(scaled);
  *boundary = nearest <= 0.0f || nearest >= float(kIsolines);
  const float g = glm::length(grad);
  return g > 0.0f ? std::abs(scaled - nearest) / kIsolines / g : 1e30f;
}

// The mesh modes: the micropolygon, not the surface, decides the shading.
void ShadeMeshGroup(const TileSamples& samples, const DicedPatch& dp, const SceneObject& obj,
                    const Material& mat, const ShadingSetup& setup, std::span<const uint32_t> order,
                    std::vector<glm::vec3>& colour) {
  const Camera& camera = *setup.camera;
  for (const uint32_t k : order) {
    const auto& t = dp.triangles[samples.tri[k]];
    const float b1 = samples.b1[k], b2 = samples.b2[k];
    switch (setup.mode) {
      case RenderMode::Gouraud:
        colour[k] = Interpolate(dp.vertexData, t, b1, b2);
        break;
      case RenderMode::Facet:
      case RenderMode::PhongMesh: {
        const glm::vec3 P = Interpolate(dp.worldP, t, b1, b2);
        const glm::vec3 V = glm::vec3(camera.ToEye(glm::dvec3(P)));
        // Facet: the micropolygon's own normal (its vertices are counter-clockwise in (u,v),
        // so the cross product has the patch's orientation). Mesh Phong: interpolated vertex
        // normals, renormalized.
        glm::vec3 N =
            setup.mode == RenderMode::Facet
                ? glm::cross(dp.worldP[t[1]] - dp.worldP[t[0]], dp.worldP[t[2]] - dp.worldP[t[0]])
                : Interpolate(dp.vertexData, t, b1, b2);
        const float len = glm::length(N);
        N = len > 0.0f && std::isfinite(len) ? N / len : V;
        if (obj.flipNormals) N = -N;
        if (glm::dot(N, V) < 0.0f) N = -N;
        colour[k] = Sanitize(Shade(ShadingPoint{P, N, V}, mat, setup.lights, setup.scene->ambient));
        break;
      }
      default: {
        // Wireframe (hidden-line): bright patch boundaries, grey isolines at k/4 in u and v,
        // a dark fill; line width in pixels from the micropolygon's screen-space (u,v)
        // gradient: distance = |t − k/4| / |∇t|.
        const DicedVertex& A = dp.vertices[t[0]];
        const DicedVertex& B = dp.vertices[t[1]];
        const DicedVertex& C = dp.vertices[t[2]];
        const float bx = B.x - A.x, by = B.y - A.y, cx = C.x - A.x, cy = C.y - A.y;
        const float area2 = bx * cy - cx * by;
        glm::vec3 c = 0.1f * mat.color;
        if (std::abs(area2) > 1e-12f) {
          const glm::vec2 gB(cy / area2, -cx / area2), gC(-by / area2, bx / area2);
          const glm::vec2 gu = (B.u - A.u) * gB + (C.u - A.u) * gC;
          const glm::vec2 gv = (B.v - A.v) * gB + (C.v - A.v) * gC;
          bool boundU = false, boundV = false;
          const float du = IsolineDistance(samples.u[k], gu, &boundU);
          const float dv = IsolineDistance(samples.v[k], gv, &boundV);
          if ((du < kLineHalfWidth && boundU) || (dv < kLineHalfWidth && boundV)) {
            c = glm::vec3(1.0f);
          } else if (du < kLineHalfWidth || dv < kLineHalfWidth) {
            c = glm::vec3(0.45f);
          }
        }
        colour[k] = c;
        break;
      }
    }
  }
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
    case RenderMode::PhongMesh:
    case RenderMode::Gouraud:
    case RenderMode::Facet:
    case RenderMode::Wireframe:
      return true;
  }
  if (error) *error = "unknown render mode " + std::to_string(int(mode));
  return false;
}

bool ModeShadesMesh(RenderMode mode) {
  return mode == RenderMode::PhongMesh || mode == RenderMode::Gouraud || mode == RenderMode::Facet;
}

void PrepareMeshData(DicedPatch& dp, const ShadingSetup& setup) {
  const RenderMode mode = setup.mode;
  if (mode != RenderMode::PhongMesh && mode != RenderMode::Gouraud) return;
  const SceneObject& obj = setup.scene->objects[dp.object];
  const size_t n = dp.worldP.size();
  dp.vertexData.assign(n, glm::vec3(0.0f));
  if (mode == RenderMode::PhongMesh) {
    // Mesh-derived vertex normals: the area-weighted mean of the incident micropolygons'
    // face normals, Σ (P1 − P0) × (P2 − P0), within this patch's grid.
    for (const auto& t : dp.triangles) {
      const glm::vec3 fn =
          glm::cross(dp.worldP[t[1]] - dp.worldP[t[0]], dp.worldP[t[2]] - dp.worldP[t[0]]);
      for (uint32_t i : t) dp.vertexData[i] += fn;
    }
    for (size_t k = 0; k < n; ++k) {
      const float len = glm::length(dp.vertexData[k]);
      dp.vertexData[k] = len > 0.0f && std::isfinite(len) ? dp.vertexData[k] / len : dp.worldN[k];
    }
    return;
  }
  // Gouraud: light each grid vertex with its exact normal, two-sided toward the eye.
  const Material& mat = setup.scene->materials[obj.material];
  for (size_t k = 0; k < n; ++k) {
    const glm::vec3 P = dp.worldP[k];
    const glm::vec3 V = glm::vec3(setup.camera->ToEye(glm::dvec3(P)));
    glm::vec3 N = dp.worldN[k];
    if (N == glm::vec3(0.0f)) N = V;
    if (obj.flipNormals) N = -N;
    if (glm::dot(N, V) < 0.0f) N = -N;
    dp.vertexData[k] =
        Sanitize(Shade(ShadingPoint{P, N, V}, mat, setup.lights, setup.scene->ambient));
  }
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
  const bool meshMode = ModeShadesMesh(setup.mode) || setup.mode == RenderMode::Wireframe;

  for (size_t p = 0; p < numPatches; ++p) {
    const uint32_t b = sc.start[p], e = sc.start[p + 1];
    if (b == e) continue;
    const DicedPatch& dp = *patches[p];
    const SceneObject& obj = scene.objects[dp.object];
    const Material& mat = scene.materials[obj.material];
    const uint32_t count = e - b;

    if (meshMode) {
      ShadeMeshGroup(samples, dp, obj, mat, setup, std::span(sc.order).subspan(b, count), colour);
      continue;
    }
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
