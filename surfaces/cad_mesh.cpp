// OpenCASCADE's mesh of a CAD file against the converted patches: (U,V) lookups both ways.
#include "surfaces/cad_mesh.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace patchlight {
namespace {

// Barycentric weights of `p` in the 2-D triangle (a, b, c); nullopt for a triangle of no area.
std::optional<glm::dvec3> Barycentric2(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, glm::dvec2 p) {
  const glm::dvec2 e1 = b - a, e2 = c - a, q = p - a;
  const double det = e1.x * e2.y - e1.y * e2.x;
  if (!(std::abs(det) > 0.0)) return std::nullopt;
  const double w1 = (q.x * e2.y - q.y * e2.x) / det;
  const double w2 = (e1.x * q.y - e1.y * q.x) / det;
  return glm::dvec3(1.0 - w1 - w2, w1, w2);
}

ParamBox ImageBox(const ParamMap& map) {
  const glm::dvec2 a = map.Apply(glm::dvec2(0.0)), b = map.Apply(glm::dvec2(1.0));
  return ParamBox{.min = glm::min(a, b), .max = glm::max(a, b)};
}

// Distance of `uv` from a box (0 inside), per axis relative to the box's extent.
double BoxDistance(const ParamBox& box, glm::dvec2 uv) {
  const glm::dvec2 extent = glm::max(box.max - box.min, glm::dvec2(1e-300));
  const glm::dvec2 out = glm::max(glm::max(box.min - uv, uv - box.max), glm::dvec2(0.0));
  return glm::length(out / extent);
}

}  // namespace

std::optional<std::vector<CadMeshData>> MeshCadFile(const std::string& path,
                                                    const CadMeshOptions& options,
                                                    std::string* error) {
  std::string why;
  const CadModule* module = LoadCadModule(&why);
  if (!module) {
    if (error) *error = path + ": cannot mesh CAD files: " + why;
    return std::nullopt;
  }
  std::vector<CadMeshData> meshes;
  if (!module->Mesh(path, options, &meshes, error)) return std::nullopt;
  return meshes;
}

CadFacePatches::CadFacePatches(const CadModel& model) : patches_(model.faces.size()) {
  for (size_t f = 0; f < model.faces.size(); ++f) {
    const CadFaceSummary& face = model.faces[f];
    if (face.index >= int(summaryOfFace_.size())) summaryOfFace_.resize(face.index + 1, -1);
    summaryOfFace_[face.index] = int(f);
    for (int p = face.firstPatch; p < face.firstPatch + face.numPatches; ++p) {
      const PatchTrim* trim = model.surface->Trim(p);
      const ParamMap map = trim ? trim->faceFromPatch : ParamMap::Identity();
      patches_[f].push_back({p, map, ImageBox(map)});
    }
  }
}

int CadFacePatches::Summary(int faceIndex) const {
  return faceIndex >= 0 && faceIndex < int(summaryOfFace_.size()) ? summaryOfFace_[faceIndex] : -1;
}

PatchPoint CadFacePatches::Locate(int summary, glm::dvec2 uv) const {
  const PatchBox* best = nullptr;
  double bestDistance = std::numeric_limits<double>::infinity();
  for (const PatchBox& p : patches_[summary]) {
    const double d = BoxDistance(p.box, uv);
    if (d < bestDistance) bestDistance = d, best = &p;
    if (d == 0.0) break;
  }
  if (!best) return {};
  const glm::dvec2 st(best->map.u.Invert(uv.x), best->map.v.Invert(uv.y));
  return {best->patch, glm::clamp(st, glm::dvec2(0.0), glm::dvec2(1.0))};
}

FaceMeshLocator::FaceMeshLocator(const CadFaceMesh& mesh) {
  if (mesh.triangles.empty()) return;
  glm::dvec2 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (const glm::dvec2& p : mesh.uv) lo = glm::min(lo, p), hi = glm::max(hi, p);
  // About two triangles per cell.
  const int n = std::clamp(int(std::ceil(std::sqrt(0.5 * double(mesh.triangles.size())))), 1, 256);
  nx_ = ny_ = n;
  min_ = lo;
  cellSize_ = glm::max((hi - lo) / double(n), glm::dvec2(1e-300));
  auto cell = [&](glm::dvec2 p) {
    const glm::dvec2 c = (p - min_) / cellSize_;
    return glm::ivec2(std::clamp(int(c.x), 0, nx_ - 1), std::clamp(int(c.y), 0, ny_ - 1));
  };
  // Counting sort of the triangles into the cells their (U,V) boxes touch.
  std::vector<std::uint32_t> count(size_t(nx_) * ny_ + 1, 0);
  auto forCells = [&](const std::array<std::uint32_t, 3>& t, auto&& f) {
    const glm::dvec2 a = mesh.uv[t[0]], b = mesh.uv[t[1]], c = mesh.uv[t[2]];
    const glm::ivec2 c0 = cell(glm::min(a, glm::min(b, c))), c1 = cell(glm::max(a, glm::max(b, c)));
    for (int y = c0.y; y <= c1.y; ++y)
      for (int x = c0.x; x <= c1.x; ++x) f(size_t(y) * nx_ + x);
  };
  for (const auto& t : mesh.triangles) forCells(t, [&](size_t k) { ++count[k + 1]; });
  for (size_t k = 1; k < count.size(); ++k) count[k] += count[k - 1];
  cellStart_ = count;
  cellTriangles_.resize(count.back());
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t)
    forCells(mesh.triangles[t], [&](size_t k) { cellTriangles_[count[k]++] = t; });
}

std::optional<FaceMeshHit> FaceMeshLocator::Locate(const CadFaceMesh& mesh, glm::dvec2 uv) const {
  if (nx_ == 0) return std::nullopt;
  const glm::dvec2 c = (uv - min_) / cellSize_;
  const int cx = std::clamp(int(std::floor(c.x)), 0, nx_ - 1);
  const int cy = std::clamp(int(std::floor(c.y)), 0, ny_ - 1);
  // Inside within 1e-9 of the weights (round-off on shared edges); otherwise the triangle whose
  // smallest weight is largest, searched over growing rings of cells.
  constexpr double kInside = -1e-9;
  std::optional<FaceMeshHit> best;
  double bestMin = -std::numeric_limits<double>::infinity();
  auto test = [&](std::uint32_t t) {
    const auto& tri = mesh.triangles[t];
    const auto b = Barycentric2(mesh.uv[tri[0]], mesh.uv[tri[1]], mesh.uv[tri[2]], uv);
    if (!b) return false;
    const double m = std::min({b->x, b->y, b->z});
    if (m > bestMin) bestMin = m, best = FaceMeshHit{t, *b};
    return m >= kInside;
  };
  for (int r = 0; r <= std::max(nx_, ny_); ++r) {
    for (int y = cy - r; y <= cy + r; ++y) {
      for (int x = cx - r; x <= cx + r; ++x) {
        if (x < 0 || y < 0 || x >= nx_ || y >= ny_) continue;
        if (std::max(std::abs(x - cx), std::abs(y - cy)) != r) continue;  // the ring only
        const size_t k = size_t(y) * nx_ + x;
        for (std::uint32_t i = cellStart_[k]; i < cellStart_[k + 1]; ++i)
          if (test(cellTriangles_[i])) return best;
      }
    }
    if (best && r >= 1) break;  // outside every triangle: the best of the near rings
  }
  if (best) {
    // Outside the mesh: the nearest triangle's weights, clamped onto it.
    glm::dvec3& b = best->barycentric;
    b = glm::max(b, glm::dvec3(0.0));
    b /= (b.x + b.y + b.z);
  }
  return best;
}

glm::dvec3 Blend(const std::vector<glm::dvec3>& values, const std::array<std::uint32_t, 3>& tri,
                 const glm::dvec3& b) {
  return b.x * values[tri[0]] + b.y * values[tri[1]] + b.z * values[tri[2]];
}

CadMeshNormals::CadMeshNormals(const CadModel& model, CadMeshData mesh)
    : mesh_(std::move(mesh)), patchMesh_(model.surface->NumPatches(), -1) {
  const CadFacePatches faces(model);
  patchMap_.resize(patchMesh_.size());
  for (int p = 0; p < int(patchMap_.size()); ++p)
    if (const PatchTrim* trim = model.surface->Trim(p)) patchMap_[p] = trim->faceFromPatch;
  locators_.reserve(mesh_.faces.size());
  for (size_t m = 0; m < mesh_.faces.size(); ++m) {
    locators_.emplace_back(mesh_.faces[m]);
    const int s = faces.Summary(mesh_.faces[m].face);
    if (s < 0) continue;
    const CadFaceSummary& f = model.faces[s];
    for (int p = f.firstPatch; p < f.firstPatch + f.numPatches; ++p) patchMesh_[p] = int(m);
  }
}

std::optional<std::pair<const CadFaceMesh*, FaceMeshHit>> CadMeshNormals::Find(
    int patch, glm::dvec2 st) const {
  if (patch < 0 || patch >= int(patchMesh_.size()) || patchMesh_[patch] < 0) return std::nullopt;
  const CadFaceMesh& m = mesh_.faces[patchMesh_[patch]];
  const std::optional<FaceMeshHit> hit =
      locators_[patchMesh_[patch]].Locate(m, patchMap_[patch].Apply(st));
  if (!hit) return std::nullopt;
  return std::make_pair(&m, *hit);
}

std::optional<glm::dvec3> CadMeshNormals::NormalAt(int patch, glm::dvec2 st) const {
  const auto found = Find(patch, st);
  if (!found) return std::nullopt;
  const auto& [m, hit] = *found;
  const glm::dvec3 n = Blend(m->normals, m->triangles[hit.triangle], hit.barycentric);
  const double len = glm::length(n);
  return len > 0.0 ? std::optional<glm::dvec3>(n / len) : std::nullopt;
}

std::optional<glm::dvec3> CadMeshNormals::FaceNormalAt(int patch, glm::dvec2 st) const {
  const auto found = Find(patch, st);
  if (!found) return std::nullopt;
  const auto& [m, hit] = *found;
  const auto& t = m->triangles[hit.triangle];
  const glm::dvec3 n =
      glm::cross(m->positions[t[1]] - m->positions[t[0]], m->positions[t[2]] - m->positions[t[0]]);
  const double len = glm::length(n);
  return len > 0.0 ? std::optional<glm::dvec3>(n / len) : std::nullopt;
}

std::string CadMeshNormals::Label() const {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "occt, deflection %.3g", mesh_.deflection);
  return buffer;
}

}  // namespace patchlight
