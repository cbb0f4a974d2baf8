// The shading pass's setup (MakeShadingSetup: lights, normal matrices, the mesh modes' meshes)
// and the mesh look-ups the mesh modes shade from (render/sample_shading.h).
#include "render/sample_shading.h"

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>
#include <optional>

namespace patchlight {
namespace {

glm::vec3 Sanitize(glm::vec3 c) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(c[i])) c[i] = 0.0f;
  return c;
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
}  // namespace patchlight
