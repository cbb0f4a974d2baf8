// The shading pass: group by patch, batch-evaluate, exact normals to world, Phong or a view.
#include "render/sample_shading.h"

#include "render/exact_hits.h"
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

// Each mesh vertex of object `o` lit for Gouraud: world position, the method's vertex normal
// to world by the inverse transpose (the exact normal where the method gives none, V where
// the surface has none either), flipped for flipNormals, turned toward the eye.
std::vector<glm::vec3> LightMeshVertices(const ShadingSetup& s, const NormalMesh& m, int o) {
  const SceneObject& obj = s.scene->objects[o];
  const Material& mat = s.scene->materials[obj.material];
  const glm::dmat3& nm = s.normalFromObject[o];
  std::vector<glm::vec3> out(m.positions.size());
  for (size_t v = 0; v < m.positions.size(); ++v) {
    const glm::dvec3 P = glm::dvec3(obj.worldFromObject * glm::dvec4(m.positions[v], 1.0));
    const glm::dvec3 V = s.camera->ToEye(P);
    glm::dvec3 N = NormalizeOr(nm * m.vertexNormals[v], NormalizeOr(nm * m.exactNormals[v], V));
    if (obj.flipNormals) N = -N;
    if (glm::dot(N, V) < 0.0) N = -N;
    out[v] = Sanitize(Shade(ShadingPoint{glm::vec3(P), glm::vec3(N), glm::vec3(V)}, mat, s.lights,
                            s.scene->ambient));
  }
  return out;
}

// gridVertex (see ShadingMesh): every kept triangle's corners at their grid points (the render
// mesh has no jitter, so corner (u,v) are exactly (j/N, i/N) up to rounding).
std::vector<std::int32_t> GridVertices(const NormalMesh& m) {
  const int n1 = m.level + 1;
  std::vector<std::int32_t> grid(size_t(m.numPatches) * n1 * n1, -1);
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const int p = m.trianglePatch[t];
    if (m.patchDomains[p] != PatchDomain::Quad) continue;
    for (int c = 0; c < 3; ++c) {
      const int j = int(std::lround(m.triangleUV[t][c].x * m.level));
      const int i = int(std::lround(m.triangleUV[t][c].y * m.level));
      if (i < 0 || j < 0 || i >= n1 || j >= n1) continue;
      grid[(size_t(p) * n1 + i) * n1 + j] = std::int32_t(m.triangles[t][c]);
    }
  }
  return grid;
}

// The pass, step by step: group the hit samples by patch, then shade each patch's group with
// the rule of the render mode (chosen once per tile, not per sample), then widen the range
// the caller normalizes by.

// Counting sort of the hit samples by patch: patch p's samples are sc.order[sc.start[p] ..
// sc.start[p+1]), in increasing sample index. Returns the number of hit samples.
uint32_t GroupByPatch(std::span<const uint32_t> id, size_t numPatches, ShadingScratch& sc) {
  const size_t n = id.size();
  sc.start.assign(numPatches + 1, 0);
  for (size_t k = 0; k < n; ++k)
    if (id[k] != kNoHit) ++sc.start[id[k] + 1];
  for (size_t p = 0; p < numPatches; ++p) sc.start[p + 1] += sc.start[p];
  const uint32_t hits = sc.start[numPatches];
  sc.order.resize(hits);
  // Scatter with a running cursor per patch.
  sc.cursor.assign(sc.start.begin(), sc.start.end() - 1);
  for (size_t k = 0; k < n; ++k)
    if (id[k] != kNoHit) sc.order[sc.cursor[id[k]]++] = uint32_t(k);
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

glm::vec3 PhongColour(const ShadingSetup& s, const PatchGroup& g, const WorldPoint& w) {
  return Lit(s, g, w, w.N);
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
        ShadeSurfaceGroup<PhongColour>(samples, g, setup, perPixel, exact, sc, colour);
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

// The mesh-derived normal at a looked-up point, object space: the face normal for `face`,
// else the barycentric blend of the vertex normals, renormalized (phong-mesh); the face normal
// where that blend vanishes, (0,0,0) if both do.
glm::dvec3 MeshNormalAt(const ShadingMesh& sm, const MeshPoint& mp) {
  const NormalMesh& m = sm.mesh;
  if (m.method == NormalMethod::Face || m.vertexNormals.empty()) return mp.faceNormal;
  const glm::dvec3 n = mp.barycentric[0] * m.vertexNormals[mp.vertex[0]] +
                       mp.barycentric[1] * m.vertexNormals[mp.vertex[1]] +
                       mp.barycentric[2] * m.vertexNormals[mp.vertex[2]];
  return NormalizeOr(n, mp.faceNormal);
}

// Angle between two directions, degrees: atan2(|a×b|, a·b) resolves small angles (acos does
// not). 0 if either is zero.
double ErrorAngleDegrees(const glm::dvec3& a, const glm::dvec3& b) {
  if (a == glm::dvec3(0.0) || b == glm::dvec3(0.0)) return 0.0;
  return glm::degrees(std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)));
}

bool LookupMesh(const ShadingMesh& sm, int patch, glm::dvec2 uv, MeshPoint* out) {
  const NormalMesh& m = sm.mesh;
  if (patch < 0 || patch >= m.numPatches) return false;
  if (m.patchDomains[patch] == PatchDomain::Quad && !sm.gridVertex.empty()) {
    const int n = m.level, n1 = n + 1;
    uv = glm::clamp(uv, glm::dvec2(0.0), glm::dvec2(1.0));
    const double su = uv.x * n, sv = uv.y * n;
    const int j = std::min(int(su), n - 1), i = std::min(int(sv), n - 1);
    const double x = su - j, y = sv - i;
    auto at = [&](int jj, int ii) { return sm.gridVertex[(size_t(patch) * n1 + ii) * n1 + jj]; };
    const std::int32_t a = at(j, i), c = at(j + 1, i + 1), below = at(j + 1, i),
                       above = at(j, i + 1);
    // The cell's two triangles, counter-clockwise in (u,v): (j,i),(j+1,i),(j+1,i+1) below the
    // diagonal, (j,i),(j+1,i+1),(j,i+1) above; weights are the cell-local barycentrics.
    const bool lower = x >= y;
    const std::int32_t b = lower ? below : above;
    if (a >= 0 && b >= 0 && c >= 0) {
      const auto& P = m.positions;
      if (lower) {
        out->vertex = {uint32_t(a), uint32_t(b), uint32_t(c)};
        out->barycentric = {1.0 - x, x - y, y};
        out->faceNormal = TriangleNormal(P[a], P[b], P[c]);
        if (out->faceNormal == glm::dvec3(0.0) && above >= 0)
          out->faceNormal = TriangleNormal(P[a], P[c], P[above]);
      } else {
        out->vertex = {uint32_t(a), uint32_t(c), uint32_t(b)};
        out->barycentric = {1.0 - y, x, y - x};
        out->faceNormal = TriangleNormal(P[a], P[c], P[b]);
        if (out->faceNormal == glm::dvec3(0.0) && below >= 0)
          out->faceNormal = TriangleNormal(P[a], P[below], P[c]);
      }
      return true;
    }
  }
  const std::optional<MeshHit> hit = m.Locate(patch, uv);
  if (!hit) return false;
  out->vertex = m.triangles[hit->triangle];
  out->barycentric = hit->barycentric;
  out->faceNormal = m.triangleNormals[hit->triangle];
  return true;
}

bool MakeShadingSetup(const Scene& scene, const Camera& camera, const RenderOptions& options,
                      std::span<const Light> lights, ShadingSetup* out, std::string* error) {
  ShadingSetup& s = *out;
  s = ShadingSetup{};
  s.mode = options.mode;
  s.shade = options.shade;
  s.exactHits = options.exactHits;
  s.scene = &scene;
  s.camera = &camera;
  for (const Light& l : lights) s.lights.push_back(PrepareLight(l));
  for (const SceneObject& o : scene.objects)
    s.normalFromObject.push_back(glm::transpose(glm::inverse(glm::dmat3(o.worldFromObject))));
  if (!ModeShadesMesh(options.mode)) return true;

  if (options.meshLevel < 1 || options.meshLevel > kMaxRenderMeshLevel) {
    if (error)
      *error = "mesh level " + std::to_string(options.meshLevel) + ": expected 1.." +
               std::to_string(kMaxRenderMeshLevel) + " cells per patch edge";
    return false;
  }
  if (options.mode == RenderMode::Gouraud && options.meshNormals == NormalMethod::Face) {
    if (error)
      *error =
          "gouraud lights the mesh vertices, so it needs vertex normals: choose a --normals "
          "method other than face (facet shows the face normals)";
    return false;
  }
  MeshOptions meshOptions;
  meshOptions.level = options.meshLevel;
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    if (o < options.externalMeshes.size() && options.externalMeshes[o]) {
      if (options.mode == RenderMode::Gouraud) {
        if (error)
          *error = "gouraud lights patchlight's own mesh vertices; " +
                   options.externalMeshes[o]->Label() +
                   " can be shown by phong-mesh, facet or error";
        return false;
      }
      ShadingMesh sm;
      sm.external = options.externalMeshes[o];
      s.meshes.push_back(std::move(sm));
      continue;
    }
    std::optional<NormalMesh> mesh =
        MakeNormalMesh(*scene.objects[o].surface, meshOptions, options.meshNormals, error);
    if (!mesh) return false;
    ShadingMesh sm;
    sm.mesh = std::move(*mesh);
    sm.gridVertex = GridVertices(sm.mesh);
    if (options.mode == RenderMode::Gouraud)
      sm.vertexColour = LightMeshVertices(s, sm.mesh, int(o));
    s.meshes.push_back(std::move(sm));
  }
  return true;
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
    case RenderMode::Error:
      return true;
  }
  if (error) *error = "unknown render mode " + std::to_string(int(mode));
  return false;
}

bool ModeShadesMesh(RenderMode mode) {
  return mode == RenderMode::PhongMesh || mode == RenderMode::Gouraud ||
         mode == RenderMode::Facet || mode == RenderMode::Error;
}

bool ShadesPerPixel(RenderMode mode, ShadeFrequency shade) {
  return shade == ShadeFrequency::PerPixel &&
         (mode == RenderMode::Phong || mode == RenderMode::Normals);
}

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
