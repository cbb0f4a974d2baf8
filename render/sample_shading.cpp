// The shading pass: group by patch, batch-evaluate, exact normals to world, Phong or a view.
#include "render/sample_shading.h"

#include "render/exact_hits.h"
#include "render/shading_points.h"
#include "surfaces/trim_patch_set.h"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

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

// Wireframe: whether a trim curve passes within kLineHalfWidth pixels of the sample at patch
// point `st`, whose (s,t) screen gradients are `gs`, `gt`. The pixel half-width becomes a face
// (U,V) radius through the largest stretch of pixel → (U,V), the (s,t) gradients times the
// map's local derivative (non-affine maps stretch unevenly), so the line is at least as wide
// as the boundaries' on screen whichever way the curve runs.
bool NearTrimCurve(const PatchTrim& trim, glm::dvec2 st, glm::vec2 gs, glm::vec2 gt) {
  const glm::dvec2 d = trim.faceFromPatch.Derivative(st);
  const glm::dvec2 rowU = d.x * glm::dvec2(gs), rowV = d.y * glm::dvec2(gt);
  const double a = glm::dot(rowU, rowU), b = glm::dot(rowU, rowV), c = glm::dot(rowV, rowV);
  const double half = 0.5 * (a - c);
  const double stretch = std::sqrt(0.5 * (a + c) + std::sqrt(half * half + b * b));
  if (!(stretch > 0.0) || !std::isfinite(stretch)) return false;
  return trim.domain->NearCurve(trim.faceFromPatch.Apply(st), kLineHalfWidth * stretch);
}

// Wireframe (hidden-line): bright patch boundaries and trim curves, grey isolines at k/4 in u
// and v, a dark fill; line width in pixels from the micropolygon's screen-space (u,v)
// gradient: distance = |t − k/4| / |∇t|. The diced micropolygon, not the surface, decides it.
// Only patches with a straddling micropolygon carry a trim (DicedPatch::trim), so untrimmed
// ones shade exactly as without trims.
void ShadeWireframeGroup(const TileSamples& samples, const DicedPatch& dp, const Material& mat,
                         std::span<const uint32_t> order, std::vector<glm::vec3>& colour) {
  for (const uint32_t k : order) {
    const auto& t = dp.triangles[samples.tri[k]];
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
      if ((du < kLineHalfWidth && boundU) || (dv < kLineHalfWidth && boundV) ||
          (dp.trim && NearTrimCurve(*dp.trim, glm::dvec2(samples.u[k], samples.v[k]), gu, gv))) {
        c = glm::vec3(1.0f);
      } else if (du < kLineHalfWidth || dv < kLineHalfWidth) {
        c = glm::vec3(0.45f);
      }
    }
    colour[k] = c;
  }
}

glm::dvec3 NormalizeOr(const glm::dvec3& v, const glm::dvec3& fallback) {
  const double len = glm::length(v);
  return len > 0.0 && std::isfinite(len) ? v / len : fallback;
}

// The pass, step by step: group the hit samples by patch, then shade each patch's group with
// the rule of the render mode (chosen once per tile, not per sample), then widen the range
// the caller normalizes by.

// Counting sort of the hit samples by patch: patch p's samples are sc.order[sc.start[p] ..
// sc.start[p+1]), in increasing sample index. Returns the number of hit samples.
uint32_t GroupByPatch(std::span<const uint32_t> id, size_t numPatches, ShadingScratch& sc) {
  const size_t n = id.size();
  // Runs of equal ids (a pixel's samples mostly show one patch, the background comes in long
  // stretches): one count and one block of indices per run, instead of a counter incremented
  // (and a cursor advanced) per sample, each waiting for the one before when ids repeat.
  sc.runs.clear();
  sc.start.assign(numPatches + 1, 0);
  for (size_t k = 0; k < n;) {
    const uint32_t p = id[k];
    size_t e = k + 1;
    while (e < n && id[e] == p) ++e;
    sc.runs.push_back(uint32_t(k));
    if (p != kNoHit) sc.start[p + 1] += uint32_t(e - k);
    k = e;
  }
  sc.runs.push_back(uint32_t(n));
  for (size_t p = 0; p < numPatches; ++p) sc.start[p + 1] += sc.start[p];
  const uint32_t hits = sc.start[numPatches];
  sc.order.resize(hits);
  // Each run's indices at its patch's cursor: every group in increasing sample order.
  sc.cursor.assign(sc.start.begin(), sc.start.end() - 1);
  for (size_t r = 0; r + 1 < sc.runs.size(); ++r) {
    const uint32_t k0 = sc.runs[r], k1 = sc.runs[r + 1], p = id[k0];
    if (p == kNoHit) continue;
    uint32_t* const out = sc.order.data() + sc.cursor[p];
    for (uint32_t k = k0; k < k1; ++k) out[k - k0] = k;
    sc.cursor[p] += k1 - k0;
  }
  return hits;
}

// One patch's visible samples (indices into the tile's samples, increasing) and what they
// show.
struct PatchGroup {
  const DicedPatch& diced;
  const SceneObject& object;
  const Material& material;
  std::span<const uint32_t> samples;
};

// Calls shadeGroup(group) for each patch that has visible samples, in patch order.
template <typename ShadeGroup>
void ForEachPatchGroup(std::span<const DicedPatch* const> patches, const Scene& scene,
                       std::span<const uint32_t> start, std::span<const uint32_t> order,
                       ShadeGroup&& shadeGroup) {
  for (size_t p = 0; p < patches.size(); ++p) {
    const uint32_t b = start[p], e = start[p + 1];
    if (b == e) continue;
    const DicedPatch& dp = *patches[p];
    const SceneObject& obj = scene.objects[dp.object];
    shadeGroup(PatchGroup{dp, obj, scene.materials[obj.material], order.subspan(b, e - b)});
  }
}

// Gouraud: the colours lit at the mesh vertices, blended barycentrically.
void ShadeGouraudGroup(const TileSamples& samples, const PatchGroup& g, const ShadingMesh& mesh,
                       std::vector<glm::vec3>& colour) {
  for (const uint32_t k : g.samples) {
    MeshPoint mp;
    if (!LookupMesh(mesh, g.diced.patch, glm::dvec2(samples.u[k], samples.v[k]), &mp)) continue;
    glm::vec3 c(0.0f);
    for (int v = 0; v < 3; ++v) c += float(mp.barycentric[v]) * mesh.vertexColour[mp.vertex[v]];
    colour[k] = Sanitize(c);
  }
}

// The shading points of the modes that evaluate the surface: one per sample, or with
// `perPixel` one per pixel (the mean (u,v) of the group's samples there; the group is sorted
// by sample index, so a pixel's samples are consecutive). Shading point i colours the samples
// group[runStart[i] .. runStart[i+1]). With `exact` hits, also the mean raster position of
// those samples, the target.
void GatherShadingPoints(const TileSamples& samples, std::span<const uint32_t> group, bool perPixel,
                         bool exact, ShadingScratch& sc) {
  const SampleRegion& region = samples.region;
  const uint32_t spp = uint32_t(region.SamplesPerPixel());
  const uint32_t count = uint32_t(group.size());
  sc.uv.clear();
  sc.targets.clear();
  sc.runStart.clear();
  for (uint32_t i = 0; i < count;) {
    const uint32_t pixel = group[i] / spp;
    uint32_t j = i;
    glm::dvec2 sum(0.0);
    glm::dvec3 where(0.0);
    do {
      const uint32_t k = group[j];
      sum += glm::dvec2(samples.u[k], samples.v[k]);
      if (exact) where += glm::dvec3(samples.x[k], samples.y[k], samples.depth[k]);
      ++j;
    } while (perPixel && j < count && group[j] / spp == pixel);
    sc.runStart.push_back(i);
    sc.uv.push_back(sum / double(j - i));
    if (exact) {
      const glm::dvec3 origin(region.x0 + int(pixel % uint32_t(region.width)),
                              region.y0 + int(pixel / uint32_t(region.width)), 0.0);
      sc.targets.push_back(origin + where / double(j - i));
    }
    i = j;
  }
  sc.runStart.push_back(count);
}

// One batched evaluation per patch (after the Newton steps of exact hits).
void EvaluateShadingPoints(const PatchGroup& g, const Camera& camera, bool exact,
                           ShadingScratch& sc) {
  sc.eval.resize(sc.uv.size());
  if (exact)
    RefineToRaster(*g.object.surface, g.diced.patch, g.object.worldFromObject, camera, sc.targets,
                   sc.uv, sc.eval, kExactHitSteps);
  else
    g.object.surface->Evaluate(g.diced.patch, sc.uv, sc.eval);
}

// A shading point in world space.
struct WorldPoint {
  glm::dvec3 P, V;   // position; direction to the eye
  glm::dvec3 exact;  // the exact normal (M⁻¹)ᵀ·N, not normalized
  bool defined;      // the exact normal exists (and is finite and nonzero)
  glm::dvec3 N;      // normalize(exact), or V where none is defined (cone apex: face the viewer)
  glm::dvec2 uv;     // where the patch was evaluated
};

WorldPoint ToWorld(const SurfaceSample& s, glm::dvec2 uv, const SceneObject& obj,
                   const glm::dmat3& normalFromObject, const Camera& camera) {
  WorldPoint w;
  w.P = glm::dvec3(obj.worldFromObject * glm::dvec4(s.P, 1.0));
  w.V = camera.ToEye(w.P);
  // Exact normal to world: N_world ∝ (M⁻¹)ᵀ·N.
  w.exact = normalFromObject * s.N;
  w.defined = s.normalDefined && Finite(w.exact) && glm::length(w.exact) > 0.0;
  w.N = w.defined ? glm::normalize(w.exact) : w.V;
  w.uv = uv;
  return w;
}

// The per-point rules of the modes that evaluate the surface: a WorldPoint to its colour.

// Phong at normal N: flipped for flipNormals (where the surface has a normal), two-sided (a
// surface seen from its back is lit with N turned toward the viewer).
glm::vec3 Lit(const ShadingSetup& s, const PatchGroup& g, const WorldPoint& w, glm::dvec3 N) {
  if (w.defined && g.object.flipNormals) N = -N;
  if (glm::dot(N, w.V) < 0.0) N = -N;
  const ShadingPoint sp{glm::vec3(w.P), glm::vec3(N), glm::vec3(w.V)};
  return Sanitize(Shade(sp, g.material, s.lights, s.scene->ambient));
}

// The mesh modes read the mesh's normal at the same (patch, u, v), to world space, not
// normalized: the triangle's own (`face`) or the method's blend; (0,0,0) where the lookup
// fails (no triangle near).
glm::dvec3 MeshNormalToWorld(const ShadingSetup& s, const PatchGroup& g, const WorldPoint& w,
                             bool face) {
  const ShadingMesh& mesh = s.meshes[g.diced.object];
  if (mesh.external) {
    const std::optional<glm::dvec3> n = face ? mesh.external->FaceNormalAt(g.diced.patch, w.uv)
                                             : mesh.external->NormalAt(g.diced.patch, w.uv);
    return n ? s.normalFromObject[g.diced.object] * *n : glm::dvec3(0.0);
  }
  MeshPoint mp;
  if (!LookupMesh(mesh, g.diced.patch, w.uv, &mp)) return glm::dvec3(0.0);
  return s.normalFromObject[g.diced.object] * (face ? mp.faceNormal : MeshNormalAt(mesh, mp));
}

glm::vec3 NormalsColour(const ShadingSetup&, const PatchGroup& g, const WorldPoint& w) {
  const glm::dvec3 N = w.defined && g.object.flipNormals ? -w.N : w.N;
  return Sanitize(glm::vec3(0.5 + 0.5 * N));
}

// Mesh Phong and facet: the mesh's normal replaces the exact one; where the lookup fails the
// exact one stays.
glm::vec3 MeshPhongColour(const ShadingSetup& s, const PatchGroup& g, const WorldPoint& w) {
  return Lit(s, g, w, NormalizeOr(MeshNormalToWorld(s, g, w, /*face=*/false), w.N));
}

glm::vec3 FacetColour(const ShadingSetup& s, const PatchGroup& g, const WorldPoint& w) {
  return Lit(s, g, w, NormalizeOr(MeshNormalToWorld(s, g, w, /*face=*/true), w.N));
}

// Error: the angle in degrees. It needs both normals; where either is missing the error is
// not defined (measure zero) and reported as 0.
glm::vec3 ErrorColour(const ShadingSetup& s, const PatchGroup& g, const WorldPoint& w) {
  const glm::dvec3 meshN = MeshNormalToWorld(s, g, w, /*face=*/false);
  const float angle = w.defined ? float(ErrorAngleDegrees(meshN, w.exact)) : 0.0f;
  return glm::vec3(std::isfinite(angle) ? angle : 0.0f);
}

// Every sample of a run takes its shading point's colour.
void SpreadRuns(std::span<const uint32_t> group, std::span<const uint32_t> runStart,
                std::vector<glm::vec3>& colour) {
  for (size_t i = 0; i + 1 < runStart.size(); ++i) {
    const glm::vec3 c = colour[group[runStart[i]]];
    for (uint32_t r = runStart[i] + 1; r < runStart[i + 1]; ++r) colour[group[r]] = c;
  }
}

// The modes that evaluate the surface: shading points, one batched evaluation, Rule at each
// point, its colour spread over the point's samples.
template <auto Rule>
void ShadeSurfaceGroup(const TileSamples& samples, const PatchGroup& g, const ShadingSetup& setup,
                       bool perPixel, bool exact, ShadingScratch& sc,
                       std::vector<glm::vec3>& colour) {
  GatherShadingPoints(samples, g.samples, perPixel, exact, sc);
  EvaluateShadingPoints(g, *setup.camera, exact, sc);
  const glm::dmat3& normalFromObject = setup.normalFromObject[g.diced.object];
  for (size_t i = 0; i < sc.uv.size(); ++i) {
    const WorldPoint w = ToWorld(sc.eval[i], sc.uv[i], g.object, normalFromObject, *setup.camera);
    colour[g.samples[sc.runStart[i]]] = Rule(setup, g, w);
  }
  SpreadRuns(g.samples, sc.runStart, colour);
}

// Phong: the same steps as ShadeSurfaceGroup with Lit at the exact normal, batched
// (render/shading_points.h: the world-space step bit for bit, the lighting within ShadeBatch's
// bound). Shading every sample at its own (u,v), the points are the samples themselves.
void ShadePhongGroup(const TileSamples& samples, const PatchGroup& g, const ShadingSetup& setup,
                     bool perPixel, bool exact, ShadingScratch& sc,
                     std::vector<glm::vec3>& colour) {
  const bool everySample = !perPixel && !exact;
  if (everySample) {
    sc.uv.resize(g.samples.size());
    for (size_t i = 0; i < g.samples.size(); ++i)
      sc.uv[i] = glm::dvec2(samples.u[g.samples[i]], samples.v[g.samples[i]]);
  } else {
    GatherShadingPoints(samples, g.samples, perPixel, exact, sc);
    EvaluateShadingPoints(g, *setup.camera, exact, sc);
  }
  const WorldFrame frame{.worldFromObject = g.object.worldFromObject,
                         .normalFromObject = setup.normalFromObject[g.diced.object],
                         .eye = setup.camera->Eye(),
                         .backward = -setup.camera->Forward(),
                         .orthographic = setup.camera->Orthographic(),
                         .flipNormals = g.object.flipNormals};
  if (everySample) {  // evaluated as rows, straight to the samples
    LightPatchSamples(*g.object.surface, g.diced.patch, sc.uv, frame, g.material, setup.lights,
                      setup.scene->ambient, g.samples.data(), colour.data());
    return;
  }
  sc.lit.resize(sc.eval.size());
  LightSamples(sc.eval, frame, g.material, setup.lights, setup.scene->ambient, nullptr,
               sc.lit.data());
  for (size_t i = 0; i < sc.lit.size(); ++i) colour[g.samples[sc.runStart[i]]] = sc.lit[i];
  SpreadRuns(g.samples, sc.runStart, colour);
}

// Shades every patch group with the rule of setup.mode.
void ShadePatchGroups(const TileSamples& samples, std::span<const DicedPatch* const> patches,
                      const ShadingSetup& setup, ShadingScratch& sc,
                      std::vector<glm::vec3>& colour) {
  auto forEach = [&](auto&& shadeGroup) {
    ForEachPatchGroup(patches, *setup.scene, sc.start, sc.order, shadeGroup);
  };
  // Only the exact-normal modes shade per pixel or move to exact hits; the mesh modes shade
  // every sample where the fine dicing put it.
  const bool perPixel = ShadesPerPixel(setup.mode, setup.shade);
  const bool exact = setup.exactHits;
  switch (setup.mode) {
    case RenderMode::Phong:
      forEach([&](const PatchGroup& g) {
        ShadePhongGroup(samples, g, setup, perPixel, exact, sc, colour);
      });
      break;
    case RenderMode::Normals:
      forEach([&](const PatchGroup& g) {
        ShadeSurfaceGroup<NormalsColour>(samples, g, setup, perPixel, exact, sc, colour);
      });
      break;
    case RenderMode::PhongMesh:
      forEach([&](const PatchGroup& g) {
        ShadeSurfaceGroup<MeshPhongColour>(samples, g, setup, false, false, sc, colour);
      });
      break;
    case RenderMode::Facet:
      forEach([&](const PatchGroup& g) {
        ShadeSurfaceGroup<FacetColour>(samples, g, setup, false, false, sc, colour);
      });
      break;
    case RenderMode::Error:
      forEach([&](const PatchGroup& g) {
        ShadeSurfaceGroup<ErrorColour>(samples, g, setup, false, false, sc, colour);
      });
      break;
    case RenderMode::Gouraud:
      forEach([&](const PatchGroup& g) {
        ShadeGouraudGroup(samples, g, setup.meshes[g.diced.object], colour);
      });
      break;
    case RenderMode::Wireframe:
      forEach([&](const PatchGroup& g) {
        ShadeWireframeGroup(samples, g.diced, g.material, g.samples, colour);
      });
      break;
    case RenderMode::Flat:
      forEach([&](const PatchGroup& g) {
        for (const uint32_t k : g.samples) colour[k] = g.material.color;
      });
      break;
    case RenderMode::UV:
      forEach([&](const PatchGroup& g) {
        for (const uint32_t k : g.samples)
          colour[k] = glm::vec3(std::clamp(samples.u[k], 0.0f, 1.0f),
                                std::clamp(samples.v[k], 0.0f, 1.0f), 0.0f);
      });
      break;
    case RenderMode::Depth:
      forEach([&](const PatchGroup& g) {
        for (const uint32_t k : g.samples) colour[k] = glm::vec3(samples.depth[k]);
      });
      break;
    case RenderMode::Patch:
      forEach([&](const PatchGroup& g) {
        const glm::vec3 c = PatchColour(g.diced.object, g.diced.patch);
        for (const uint32_t k : g.samples) colour[k] = c;
      });
      break;
  }
}

// Widens [*lo, *hi] to value(k) of every hit sample k inside pixels [x0,x1)×[y0,y1) (the
// tile's own pixels, not the filter margin it shares with its neighbours).
template <typename Value>
void WidenRange(const TileSamples& samples, int x0, int y0, int x1, int y1, Value value, float* lo,
                float* hi) {
  const SampleRegion& r = samples.region;
  const int spp = r.SamplesPerPixel();
  for (int py = y0; py < y1; ++py) {
    size_t k = (size_t(py - r.y0) * r.width + size_t(x0 - r.x0)) * spp;
    for (int px = x0; px < x1; ++px) {
      for (int s = 0; s < spp; ++s, ++k) {
        if (samples.id[k] == kNoHit) continue;
        const float v = value(k);
        *lo = std::min(*lo, v);
        *hi = std::max(*hi, v);
      }
    }
  }
}

}  // namespace

int64_t ShadeSamples(const TileSamples& samples, std::span<const DicedPatch* const> patches,
                     const ShadingSetup& setup, ShadingScratch& sc, std::vector<glm::vec3>& colour,
                     int x0, int y0, int x1, int y1, float* minDepth, float* maxDepth) {
  colour.assign(samples.id.size(), glm::vec3(0.0f));  // background stays 0 (the film relies on it)
  const uint32_t hits = GroupByPatch(samples.id, patches.size(), sc);
  ShadePatchGroups(samples, patches, setup, sc, colour);
  // The caller normalizes depth and maps the error over the whole image: widen its range.
  if (setup.mode == RenderMode::Depth)
    WidenRange(
        samples, x0, y0, x1, y1, [&](size_t k) { return samples.depth[k]; }, minDepth, maxDepth);
  else if (setup.mode == RenderMode::Error)
    WidenRange(
        samples, x0, y0, x1, y1, [&](size_t k) { return colour[k].r; }, minDepth, maxDepth);
  return hits;
}

}  // namespace patchlight
