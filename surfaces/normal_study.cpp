// Normal-accuracy studies: angles between mesh-derived and exact normals, by site, and their
// convergence orders.
#include "surfaces/normal_study.h"

#include "surfaces/trim_patch_set.h"

#include <Eigen/Dense>
#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

namespace patchlight {
namespace {

constexpr std::array<StudySite, 5> kAllSites = {StudySite::Vertex, StudySite::InteriorSample,
                                                StudySite::Boundary, StudySite::NearDegenerate,
                                                StudySite::Extraordinary};
constexpr std::array<std::string_view, 5> kSiteNames = {"vertex", "interior-sample", "boundary",
                                                        "near-degenerate", "extraordinary"};
constexpr std::array<StudySource, 2> kAllSources = {StudySource::LimitTessellation,
                                                    StudySource::RefinedCage};

// One interior sample point: its triangle, barycentric weights and exact normal.
struct InteriorSample {
  std::uint32_t triangle;
  glm::dvec3 barycentric;
  glm::dvec3 exact;
};

// Seeded sample points inside every triangle whose corners are all of the `vertex` class,
// uniform over the triangle in (u,v) (b = (1 − √r1, √r1(1 − r2), √r1·r2)), with the exact normal
// at each point's own (u,v). Seeded per patch so the set does not depend on evaluation order.
std::vector<InteriorSample> MakeInteriorSamples(const PatchSet& surface, const NormalMesh& mesh,
                                                const std::vector<std::optional<StudySite>>& site,
                                                int perTriangle, std::uint64_t seed) {
  std::vector<InteriorSample> samples;
  if (perTriangle <= 0) return samples;
  std::vector<glm::dvec2> uv;
  std::vector<SurfaceSample> exact;
  for (int p = 0; p < mesh.numPatches; ++p) {
    std::seed_seq seq{std::uint32_t(seed), std::uint32_t(seed >> 32), std::uint32_t(p),
                      std::uint32_t(mesh.level), 0x5eedu};
    std::mt19937_64 rng(seq);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const size_t first = samples.size();
    uv.clear();
    for (std::uint32_t t = mesh.patchTriangleStart[p]; t < mesh.patchTriangleStart[p + 1]; ++t) {
      const auto& tri = mesh.triangles[t];
      bool regular = true;
      for (std::uint32_t v : tri) regular = regular && site[v] == StudySite::Vertex;
      if (!regular) continue;
      for (int k = 0; k < perTriangle; ++k) {
        const double s = std::sqrt(unit(rng)), r2 = unit(rng);
        const glm::dvec3 b(1.0 - s, s * (1.0 - r2), s * r2);
        const auto& c = mesh.triangleUV[t];
        uv.push_back(b[0] * c[0] + b[1] * c[1] + b[2] * c[2]);
        samples.push_back({t, b, glm::dvec3(0.0)});
      }
    }
    exact.resize(uv.size());
    surface.Evaluate(p, uv, exact);
    const PatchTrim* trim = surface.Trim(p);
    size_t kept = first;
    for (size_t k = 0; k < uv.size(); ++k) {
      if (!exact[k].normalDefined) continue;         // no exact normal: nothing to compare with
      if (trim && !trim->Contains(uv[k])) continue;  // cut away: not part of the surface
      samples[kept] = samples[first + k];
      samples[kept++].exact = exact[k].N;
    }
    samples.resize(kept);
  }
  return samples;
}

}  // namespace

// Writes a finite double with 17 significant digits (never NaN: non-finite becomes "null",
// which no computed statistic produces).
std::string StudyNumber(double x) {
  if (!std::isfinite(x)) return "null";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

std::string StudyJsonString(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
      out += buffer;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string StudyCsvField(std::string_view s) {
  if (s.find_first_of(",\"\n") == std::string_view::npos) return std::string(s);
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::span<const StudySite> AllStudySites() {
  return kAllSites;
}
std::string_view StudySiteName(StudySite site) {
  return kSiteNames[static_cast<int>(site)];
}

std::string StudyMethodLabel(StudySource source, NormalMethod method) {
  const std::string name(NormalMethodName(method));
  return source == StudySource::RefinedCage ? "refined:" + name : name;
}

double AngleDegrees(const glm::dvec3& a, const glm::dvec3& b) {
  if (a == glm::dvec3(0.0) || b == glm::dvec3(0.0)) return 180.0;
  const double angle = std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
  return std::isfinite(angle) ? angle * (180.0 / std::numbers::pi) : 180.0;
}

ErrorStats SummarizeErrors(std::vector<double>& e) {
  ErrorStats s;
  s.count = static_cast<std::int64_t>(e.size());
  if (e.empty()) return s;
  double sum = 0.0, sumSq = 0.0;
  for (double x : e) {
    s.maxDeg = std::max(s.maxDeg, x);
    sum += x;
    sumSq += x * x;
  }
  s.meanDeg = sum / double(e.size());
  s.rmsDeg = std::sqrt(sumSq / double(e.size()));
  // Nearest rank: the smallest value with at least 99% of the list at or below it.
  const size_t rank = static_cast<size_t>(std::ceil(0.99 * double(e.size())));
  const size_t k = std::clamp<size_t>(rank, 1, e.size()) - 1;
  std::nth_element(e.begin(), e.begin() + std::ptrdiff_t(k), e.end());
  s.p99Deg = e[k];
  return s;
}

std::vector<std::optional<StudySite>> ClassifyVertices(const NormalMesh& mesh) {
  const int nv = mesh.NumVertices();
  // Near-degenerate: a degenerate vertex or any vertex sharing a triangle with one.
  std::vector<bool> nearDegenerate(nv, false);
  for (int v = 0; v < nv; ++v) nearDegenerate[v] = mesh.vertexFlags[v] & kVertexDegenerate;
  for (const auto& tri : mesh.triangles) {
    bool any = false;
    for (std::uint32_t v : tri) any = any || (mesh.vertexFlags[v] & kVertexDegenerate);
    if (any)
      for (std::uint32_t v : tri) nearDegenerate[v] = true;
  }
  std::vector<std::optional<StudySite>> site(nv);
  for (int v = 0; v < nv; ++v) {
    const std::uint8_t f = mesh.vertexFlags[v];
    if (f & kVertexNoNormal) continue;
    site[v] = (f & kVertexBoundary) ? StudySite::Boundary
              : nearDegenerate[v]   ? StudySite::NearDegenerate
                                    : StudySite::Vertex;
  }
  return site;
}

std::vector<StudyRow> StudyMesh(const PatchSet& surface, NormalMesh& mesh,
                                std::span<const NormalMethod> methods, int samplesPerTriangle,
                                std::uint64_t seed) {
  auto site = ClassifyVertices(mesh);
  // Vertices a trim cuts away are no site of the surface (a welded vertex by its first
  // (patch, u, v): patches of one face agree there, being one domain).
  for (int v = 0; v < mesh.NumVertices(); ++v) {
    const MeshVertexRef& ref = mesh.vertexRefs[v];
    const PatchTrim* trim = surface.Trim(ref.patch);
    if (trim && !trim->Contains(ref.uv)) site[v] = std::nullopt;
  }
  const std::vector<InteriorSample> interior =
      MakeInteriorSamples(surface, mesh, site, samplesPerTriangle, seed);
  std::vector<StudyRow> rows;
  std::array<std::vector<double>, kAllSites.size()> errors;
  for (NormalMethod method : methods) {
    ComputeMeshNormals(mesh, method);
    for (auto& e : errors) e.clear();
    if (method == NormalMethod::Face) {
      // Flat shading at a vertex: every corner's face normal against the vertex's exact one.
      for (int t = 0; t < mesh.NumTriangles(); ++t)
        for (std::uint32_t v : mesh.triangles[t])
          if (site[v])
            errors[static_cast<int>(*site[v])].push_back(
                AngleDegrees(mesh.triangleNormals[t], mesh.exactNormals[v]));
    } else {
      for (int v = 0; v < mesh.NumVertices(); ++v)
        if (site[v])
          errors[static_cast<int>(*site[v])].push_back(
              AngleDegrees(mesh.vertexNormals[v], mesh.exactNormals[v]));
    }
    auto& inner = errors[static_cast<int>(StudySite::InteriorSample)];
    for (const InteriorSample& s : interior)
      inner.push_back(AngleDegrees(mesh.ShadingNormal(s.triangle, s.barycentric), s.exact));
    for (StudySite st : kAllSites) {
      auto& e = errors[static_cast<int>(st)];
      if (e.empty()) continue;
      rows.push_back({mesh.level, method, st, SummarizeErrors(e)});
    }
  }
  return rows;
}

std::optional<double> LogLogSlope(std::span<const double> levels, std::span<const double> errors) {
  const size_t m = std::min(levels.size(), errors.size());
  if (m < 2) return std::nullopt;
  Eigen::MatrixXd a(m, 2);
  Eigen::VectorXd b(m);
  for (size_t k = 0; k < m; ++k) {
    if (!(levels[k] > 0.0) || !(errors[k] > 0.0)) return std::nullopt;
    a(Eigen::Index(k), 0) = 1.0;
    a(Eigen::Index(k), 1) = std::log(levels[k]);
    b(Eigen::Index(k)) = std::log(errors[k]);
  }
  // Least squares: min |a·[c, slope] − b|², through a rank-revealing QR (all levels equal
  // leaves the slope undetermined: no answer).
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  if (qr.rank() < 2) return std::nullopt;
  const Eigen::Vector2d x = qr.solve(b);
  return std::isfinite(x(1)) ? std::optional<double>(x(1)) : std::nullopt;
}

std::vector<ConvergenceOrder> ConvergenceOrders(std::span<const StudyRow> rows) {
  std::vector<ConvergenceOrder> orders;
  for (StudySource source : kAllSources) {
    for (NormalMethod method : AllNormalMethods()) {
      for (StudySite st : kAllSites) {
        std::vector<double> levels, rms, max;
        bool exact = true;
        for (const StudyRow& r : rows) {
          if (r.source != source || r.method != method || r.site != st) continue;
          levels.push_back(r.level);
          rms.push_back(r.stats.rmsDeg);
          max.push_back(r.stats.maxDeg);
          exact = exact && r.stats.maxDeg <= kExactDegrees;
        }
        if (levels.empty()) continue;
        ConvergenceOrder o;
        o.method = method;
        o.site = st;
        o.source = source;
        o.numLevels = int(levels.size());
        o.exact = exact;
        if (!exact) {
          if (auto s = LogLogSlope(levels, rms)) o.rmsOrder = -*s;
          if (auto s = LogLogSlope(levels, max)) o.maxOrder = -*s;
        }
        orders.push_back(o);
      }
    }
  }
  return orders;
}

bool RunNormalStudy(const PatchSet& surface, const StudyOptions& options, StudyResult* result,
                    std::string* error) {
  if (options.levels.empty()) {
    *error = "no levels given: expected at least one N, e.g. --levels 8,16,32";
    return false;
  }
  StudyResult out;
  for (int level : options.levels) {
    NormalMesh mesh;
    MeshOptions meshOptions{.level = level, .jitter = options.jitter, .seed = options.seed};
    if (!BuildMesh(surface, meshOptions, &mesh, error)) return false;
    std::vector<StudyRow> rows =
        StudyMesh(surface, mesh, options.methods, options.samplesPerTriangle, options.seed);
    out.rows.insert(out.rows.end(), rows.begin(), rows.end());
  }
  out.orders = ConvergenceOrders(out.rows);
  *result = std::move(out);
  return true;
}

std::vector<StudyRow> StudyRefinedCage(const RefinedCage& cage,
                                       std::span<const NormalMethod> methods) {
  // Site of each vertex; nullopt where the limit has no normal.
  std::vector<std::optional<StudySite>> site(cage.NumVertices());
  for (int v = 0; v < cage.NumVertices(); ++v) {
    switch (cage.vertexClasses[v]) {
      case CageVertexClass::Regular:
        site[v] = StudySite::Vertex;
        break;
      case CageVertexClass::Extraordinary:
        site[v] = StudySite::Extraordinary;
        break;
      case CageVertexClass::Boundary:
      case CageVertexClass::Sharp:
        site[v] = StudySite::Boundary;
        break;
      case CageVertexClass::NoLimit:
        break;
    }
  }
  // A vertex in no triangle (only in hole faces) has no estimate either.
  std::vector<bool> used(cage.NumVertices(), false);
  for (const auto& tri : cage.triangles)
    for (std::uint32_t v : tri) used[v] = true;
  for (int v = 0; v < cage.NumVertices(); ++v)
    if (!used[v]) site[v].reset();

  const int level = RefinedCageStudyLevel(cage.refineLevel);
  std::vector<StudyRow> rows;
  std::array<std::vector<double>, kAllSites.size()> errors;
  for (NormalMethod method : methods) {
    for (auto& e : errors) e.clear();
    if (method == NormalMethod::Face) {
      // Flat shading at a vertex: every corner's face normal against the vertex's limit one.
      for (const auto& tri : cage.triangles) {
        const glm::dvec3 n =
            TriangleNormal(cage.positions[tri[0]], cage.positions[tri[1]], cage.positions[tri[2]]);
        if (n == glm::dvec3(0.0)) continue;  // zero area: no face normal (as NormalMesh drops it)
        for (std::uint32_t v : tri)
          if (site[v])
            errors[static_cast<int>(*site[v])].push_back(AngleDegrees(n, cage.limitNormals[v]));
      }
    } else {
      const std::vector<glm::dvec3> normals =
          ComputeVertexNormals(cage.positions, cage.triangles, method);
      for (int v = 0; v < cage.NumVertices(); ++v)
        if (site[v])
          errors[static_cast<int>(*site[v])].push_back(
              AngleDegrees(normals[v], cage.limitNormals[v]));
    }
    for (StudySite st : kAllSites) {
      auto& e = errors[static_cast<int>(st)];
      if (e.empty()) continue;
      rows.push_back({level, method, st, SummarizeErrors(e), StudySource::RefinedCage});
    }
  }
  return rows;
}

bool RunRefinedCageStudy(const SubdivisionSurface& surface, std::span<const int> refineLevels,
                         std::span<const NormalMethod> methods, StudyResult* result,
                         std::string* error) {
  if (refineLevels.empty()) {
    *error = "no refinement levels given: expected at least one k, e.g. --refine 1,2,3";
    return false;
  }
  std::vector<StudyRow> rows;
  for (int k : refineLevels) {
    RefinedCage cage;
    if (!RefineCage(surface, k, &cage, error)) return false;
    std::vector<StudyRow> more = StudyRefinedCage(cage, methods);
    rows.insert(rows.end(), more.begin(), more.end());
  }
  result->rows.insert(result->rows.end(), rows.begin(), rows.end());
  result->orders = ConvergenceOrders(result->rows);
  return true;
}

std::string StudyCsv(const StudyResult& result, std::string_view model) {
  std::string csv = "model,level,method,site,count,max_deg,rms_deg,mean_deg,p99_deg\n";
  const std::string name = StudyCsvField(model);
  for (const StudyRow& r : result.rows) {
    csv += name + "," + std::to_string(r.level) + "," + StudyMethodLabel(r.source, r.method) + "," +
           std::string(StudySiteName(r.site)) + "," + std::to_string(r.stats.count) + "," +
           StudyNumber(r.stats.maxDeg) + "," + StudyNumber(r.stats.rmsDeg) + "," +
           StudyNumber(r.stats.meanDeg) + "," + StudyNumber(r.stats.p99Deg) + "\n";
  }
  return csv;
}

std::string StudyJson(const StudyResult& result, std::string_view model,
                      const StudyOptions& options) {
  auto optional = [](const std::optional<double>& x) { return x ? StudyNumber(*x) : "null"; };
  std::string json =
      "{\n  \"model\": " + StudyJsonString(model) +
      ",\n  \"jitter\": " + StudyNumber(options.jitter) +
      ",\n  \"seed\": " + std::to_string(options.seed) +
      ",\n  \"samples_per_triangle\": " + std::to_string(options.samplesPerTriangle) +
      ",\n  \"rows\": [";
  for (size_t k = 0; k < result.rows.size(); ++k) {
    const StudyRow& r = result.rows[k];
    json += std::string(k ? "," : "") + "\n    {\"level\": " + std::to_string(r.level) +
            ", \"method\": " + StudyJsonString(StudyMethodLabel(r.source, r.method)) +
            ", \"site\": " + StudyJsonString(StudySiteName(r.site)) +
            ", \"count\": " + std::to_string(r.stats.count) +
            ", \"max_deg\": " + StudyNumber(r.stats.maxDeg) +
            ", \"rms_deg\": " + StudyNumber(r.stats.rmsDeg) +
            ", \"mean_deg\": " + StudyNumber(r.stats.meanDeg) +
            ", \"p99_deg\": " + StudyNumber(r.stats.p99Deg) + "}";
  }
  json += "\n  ],\n  \"orders\": [";
  for (size_t k = 0; k < result.orders.size(); ++k) {
    const ConvergenceOrder& o = result.orders[k];
    json += std::string(k ? "," : "") +
            "\n    {\"method\": " + StudyJsonString(StudyMethodLabel(o.source, o.method)) +
            ", \"site\": " + StudyJsonString(StudySiteName(o.site)) +
            ", \"levels\": " + std::to_string(o.numLevels) +
            ", \"exact\": " + (o.exact ? "true" : "false") +
            ", \"rms_order\": " + optional(o.rmsOrder) +
            ", \"max_order\": " + optional(o.maxOrder) + "}";
  }
  json += "\n  ]\n}\n";
  return json;
}

}  // namespace patchlight
