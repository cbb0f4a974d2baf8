// The normal study of OpenCASCADE's meshes of a CAD file against the exact surface.
#include "surfaces/cad_mesh_study.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <set>

namespace patchlight {
namespace {

constexpr std::array<std::string_view, 4> kSites = {"vertex", "boundary", "interior-sample",
                                                    "interior-closest"};
enum SiteIndex { kVertex, kBoundary, kInterior, kClosest };

// Gauss-Newton steps toward the surface point closest to x, from (s,t) on one patch: each step
// solves the 2×2 normal equations JᵀJ δ = −Jᵀ(S − x), J = [dPdu dPdv], and clamps to [0,1]².
// Starting at the blended (U,V), which is within the mesh's deflection, a few steps converge.
constexpr int kClosestSteps = 6;

SurfaceSample Evaluate1(const PatchSet& surface, int patch, glm::dvec2 st) {
  SurfaceSample s;
  surface.Evaluate(patch, std::span<const glm::dvec2>(&st, 1), std::span<SurfaceSample>(&s, 1));
  return s;
}

SurfaceSample ClosestPoint(const PatchSet& surface, int patch, glm::dvec2 st, const glm::dvec3& x) {
  SurfaceSample s = Evaluate1(surface, patch, st);
  for (int k = 0; k < kClosestSteps; ++k) {
    const glm::dvec3 r = s.P - x;
    const double a = glm::dot(s.dPdu, s.dPdu), b = glm::dot(s.dPdu, s.dPdv),
                 c = glm::dot(s.dPdv, s.dPdv);
    const double g0 = glm::dot(s.dPdu, r), g1 = glm::dot(s.dPdv, r);
    const double det = a * c - b * b;
    if (!(det > 0.0)) break;
    const glm::dvec2 next = glm::clamp(st - glm::dvec2(c * g0 - b * g1, a * g1 - b * g0) / det,
                                       glm::dvec2(0.0), glm::dvec2(1.0));
    if (next == st) break;
    st = next;
    s = Evaluate1(surface, patch, st);
  }
  return s;
}

// Nodes on the boundary of a triangulation: endpoints of edges used by one triangle only.
std::vector<bool> BoundaryNodes(const CadFaceMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      uses[{std::min(a, b), std::max(a, b)}] += 1;
    }
  std::vector<bool> boundary(m.positions.size(), false);
  for (const auto& [edge, n] : uses)
    if (n == 1) boundary[edge.first] = boundary[edge.second] = true;
  return boundary;
}

struct Accumulator {
  std::vector<double> errors;
  double maxDistance = 0.0;
};

}  // namespace

std::span<const std::string_view> CadStudySites() {
  return kSites;
}

std::vector<CadStudyRow> StudyCadMesh(const CadModel& model, const CadMeshData& mesh,
                                      int samplesPerTriangle, std::uint64_t seed,
                                      int* facesNotConverted) {
  const CadFacePatches faces(model);
  const PatchSet& surface = *model.surface;
  const double size = std::max(glm::length(model.bounds.Diagonal()), 1e-300);
  // By face type, then site; "all" is added at the end.
  std::map<std::string, std::array<Accumulator, kSites.size()>> acc;
  std::map<std::string, std::int64_t> triangles;
  for (const CadFaceMesh& m : mesh.faces) {
    const int summary = faces.Summary(m.face);
    if (summary < 0) {
      ++*facesNotConverted;
      continue;
    }
    const std::string& type = model.faces[summary].surfaceType;
    auto& a = acc[type];
    triangles[type] += std::int64_t(m.triangles.size());
    const std::vector<bool> boundary = BoundaryNodes(m);
    for (size_t i = 0; i < m.positions.size(); ++i) {
      const PatchPoint pp = faces.Locate(summary, m.uv[i]);
      const SurfaceSample s = Evaluate1(surface, pp.patch, pp.st);
      if (!s.normalDefined) continue;  // no exact normal (a cone apex): nothing to compare
      Accumulator& site = a[boundary[i] ? kBoundary : kVertex];
      site.errors.push_back(AngleDegrees(m.normals[i], s.N));
      site.maxDistance = std::max(site.maxDistance, glm::length(m.positions[i] - s.P) / size);
    }
    if (samplesPerTriangle <= 0) continue;
    // Seeded per (face, deflection), so the points do not depend on the order of evaluation;
    // b = (1 − √r1, √r1(1 − r2), √r1·r2) is uniform over the triangle.
    const std::uint64_t bits = std::uint64_t(std::llround(-std::log2(mesh.deflection) * 1e6));
    std::seed_seq seq{std::uint32_t(seed), std::uint32_t(seed >> 32), std::uint32_t(m.face),
                      std::uint32_t(bits), 0xcad5u};
    std::mt19937_64 rng(seq);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (const auto& t : m.triangles) {
      for (int k = 0; k < samplesPerTriangle; ++k) {
        const double r1 = std::sqrt(unit(rng)), r2 = unit(rng);
        const glm::dvec3 b(1.0 - r1, r1 * (1.0 - r2), r1 * r2);
        const glm::dvec2 uv = b.x * m.uv[t[0]] + b.y * m.uv[t[1]] + b.z * m.uv[t[2]];
        const glm::dvec3 x = Blend(m.positions, t, b);
        const glm::dvec3 n = Blend(m.normals, t, b);
        const PatchPoint pp = faces.Locate(summary, uv);
        const SurfaceSample s = Evaluate1(surface, pp.patch, pp.st);
        if (s.normalDefined) {
          a[kInterior].errors.push_back(AngleDegrees(n, s.N));
          a[kInterior].maxDistance =
              std::max(a[kInterior].maxDistance, glm::length(x - s.P) / size);
        }
        const SurfaceSample c = ClosestPoint(surface, pp.patch, pp.st, x);
        if (c.normalDefined) {
          a[kClosest].errors.push_back(AngleDegrees(n, c.N));
          a[kClosest].maxDistance = std::max(a[kClosest].maxDistance, glm::length(x - c.P) / size);
        }
      }
    }
  }
  std::vector<CadStudyRow> rows;
  std::array<Accumulator, kSites.size()> all;
  std::int64_t allTriangles = 0;
  auto emit = [&](const std::string& type, std::array<Accumulator, kSites.size()>& a,
                  std::int64_t tris) {
    for (size_t k = 0; k < kSites.size(); ++k) {
      if (a[k].errors.empty()) continue;
      rows.push_back({mesh.deflection, type, std::string(kSites[k]), SummarizeErrors(a[k].errors),
                      tris, a[k].maxDistance});
    }
  };
  for (auto& [type, a] : acc) {
    for (size_t k = 0; k < kSites.size(); ++k) {
      all[k].errors.insert(all[k].errors.end(), a[k].errors.begin(), a[k].errors.end());
      all[k].maxDistance = std::max(all[k].maxDistance, a[k].maxDistance);
    }
    allTriangles += triangles[type];
    emit(type, a, triangles[type]);
  }
  emit("all", all, allTriangles);
  return rows;
}

bool RunCadMeshStudy(const std::string& path, const CadModel& model, const CadStudyOptions& options,
                     CadStudyResult* result, std::string* error) {
  if (options.mesh.deflections.empty()) {
    *error = "no deflections given: expected at least one, e.g. --deflections 1e-2,1e-3";
    return false;
  }
  std::optional<std::vector<CadMeshData>> meshes = MeshCadFile(path, options.mesh, error);
  if (!meshes) return false;
  CadStudyResult out;
  for (const CadMeshData& mesh : *meshes) {
    std::vector<CadStudyRow> rows =
        StudyCadMesh(model, mesh, options.samplesPerTriangle, options.seed, &out.facesNotConverted);
    out.rows.insert(out.rows.end(), rows.begin(), rows.end());
    out.facesWithoutMesh += mesh.facesWithoutMesh;
  }
  // Orders per (type, site) in the order the rows first name them.
  std::vector<std::pair<std::string, std::string>> keys;
  std::set<std::pair<std::string, std::string>> seen;
  for (const CadStudyRow& r : out.rows)
    if (seen.insert({r.faceType, r.site}).second) keys.emplace_back(r.faceType, r.site);
  std::stable_sort(keys.begin(), keys.end(), [](const auto& a, const auto& b) {
    return (a.first == "all") < (b.first == "all") ||
           ((a.first == "all") == (b.first == "all") && a.first < b.first);
  });
  for (const auto& [type, site] : keys) {
    std::vector<double> d, rms, max;
    for (const CadStudyRow& r : out.rows) {
      if (r.faceType != type || r.site != site) continue;
      d.push_back(r.deflection);
      rms.push_back(r.stats.rmsDeg);
      max.push_back(r.stats.maxDeg);
    }
    out.orders.push_back({type, site, int(d.size()), LogLogSlope(d, rms), LogLogSlope(d, max)});
  }
  *result = std::move(out);
  return true;
}

std::string CadStudyCsv(const CadStudyResult& result, std::string_view model) {
  std::string csv =
      "model,deflection,method,face_type,site,count,max_deg,rms_deg,mean_deg,p99_deg,triangles,"
      "max_dist_rel\n";
  const std::string name = StudyCsvField(model);
  for (const CadStudyRow& r : result.rows)
    csv += name + "," + StudyNumber(r.deflection) + ",occt," + StudyCsvField(r.faceType) + "," +
           r.site + "," + std::to_string(r.stats.count) + "," + StudyNumber(r.stats.maxDeg) + "," +
           StudyNumber(r.stats.rmsDeg) + "," + StudyNumber(r.stats.meanDeg) + "," +
           StudyNumber(r.stats.p99Deg) + "," + std::to_string(r.triangles) + "," +
           StudyNumber(r.maxDistance) + "\n";
  return csv;
}

std::string CadStudyJson(const CadStudyResult& result, std::string_view model,
                         const CadStudyOptions& options) {
  auto optional = [](const std::optional<double>& x) { return x ? StudyNumber(*x) : "null"; };
  std::string json =
      "{\n  \"model\": " + StudyJsonString(model) +
      ",\n  \"angular_deflection_rad\": " + StudyNumber(options.mesh.angularDeflection) +
      ",\n  \"seed\": " + std::to_string(options.seed) +
      ",\n  \"samples_per_triangle\": " + std::to_string(options.samplesPerTriangle) +
      ",\n  \"rows\": [";
  for (size_t k = 0; k < result.rows.size(); ++k) {
    const CadStudyRow& r = result.rows[k];
    json += std::string(k ? "," : "") + "\n    {\"deflection\": " + StudyNumber(r.deflection) +
            ", \"method\": \"occt\", \"face_type\": " + StudyJsonString(r.faceType) +
            ", \"site\": " + StudyJsonString(r.site) +
            ", \"count\": " + std::to_string(r.stats.count) +
            ", \"max_deg\": " + StudyNumber(r.stats.maxDeg) +
            ", \"rms_deg\": " + StudyNumber(r.stats.rmsDeg) +
            ", \"mean_deg\": " + StudyNumber(r.stats.meanDeg) +
            ", \"p99_deg\": " + StudyNumber(r.stats.p99Deg) +
            ", \"triangles\": " + std::to_string(r.triangles) +
            ", \"max_dist_rel\": " + StudyNumber(r.maxDistance) + "}";
  }
  json += "\n  ],\n  \"orders\": [";
  for (size_t k = 0; k < result.orders.size(); ++k) {
    const CadStudyOrder& o = result.orders[k];
    json += std::string(k ? "," : "") + "\n    {\"face_type\": " + StudyJsonString(o.faceType) +
            ", \"site\": " + StudyJsonString(o.site) +
            ", \"deflections\": " + std::to_string(o.numDeflections) +
            ", \"rms_order\": " + optional(o.rmsOrder) +
            ", \"max_order\": " + optional(o.maxOrder) + "}";
  }
  json += "\n  ]\n}\n";
  return json;
}

}  // namespace patchlight
