#include "surfaces/model_info.h"

#include "surfaces/normal.h"
#include "surfaces/trim_patch_set.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <sstream>
#include <vector>

namespace patchlight {
namespace {

// Gauss-Legendre nodes and weights on [0,1]: roots of P_n by Newton's method from Chebyshev
// guesses, w_i = 2 / ((1 − x²)·P_n'(x)²) on [−1,1], halved for [0,1].
void GaussLegendre01(int n, std::vector<double>& x, std::vector<double>& w) {
  x.assign(n, 0.0);
  w.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double dp = 1.0;
    for (int iter = 0; iter < 100; ++iter) {
      // Bonnet's recurrence: (k+1)·P_{k+1} = (2k+1)·z·P_k − k·P_{k−1}.
      double p0 = 1.0, p1 = z;
      for (int k = 1; k < n; ++k) {
        const double p2 = ((2.0 * k + 1.0) * z * p1 - k * p0) / (k + 1.0);
        p0 = p1;
        p1 = p2;
      }
      // After the loop p1 = P_n, p0 = P_{n−1}; P_n' = n·(z·P_n − P_{n−1}) / (z² − 1).
      dp = n * (z * p1 - p0) / (z * z - 1.0);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-15) break;
    }
    x[i] = 0.5 * (1.0 - z);
    w[i] = 1.0 / ((1.0 - z * z) * dp * dp);
  }
}

struct EdgeDesc {
  const char* name;
  glm::dvec2 a, b;  // from a to b in (u,v)
};

const std::vector<EdgeDesc>& Edges(PatchDomain d) {
  static const std::vector<EdgeDesc> quad{{"v=0", {0, 0}, {1, 0}},
                                          {"u=1", {1, 0}, {1, 1}},
                                          {"v=1", {1, 1}, {0, 1}},
                                          {"u=0", {0, 1}, {0, 0}}};
  static const std::vector<EdgeDesc> tri{
      {"v=0", {0, 0}, {1, 0}}, {"u+v=1", {1, 0}, {0, 1}}, {"u=0", {0, 1}, {0, 0}}};
  return d == PatchDomain::Quad ? quad : tri;
}

std::string CornerName(glm::dvec2 c) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "(%g,%g)", c.x, c.y);
  return buf;
}

// The trimmed faces: patches grouped by their shared domain, each patch sampled at the
// centres of a kTrimSamples² grid and weighted by the area of its (U,V) box.
void AnalyzeTrims(const PatchSet& surface, ModelInfo& info) {
  struct Face {
    TrimFaceInfo face;
    double keptArea = 0.0, area = 0.0;
  };
  std::map<const TrimDomain*, Face> faces;
  for (int patch = 0; patch < surface.NumPatches(); ++patch) {
    const PatchTrim* trim = surface.Trim(patch);
    if (!trim) continue;
    ++info.trimmedPatches;
    auto [it, added] = faces.try_emplace(trim->domain.get());
    Face& f = it->second;
    if (added) {
      f.face.firstPatch = patch;
      for (const TrimLoop& loop : trim->domain->Loops()) {
        ++(loop.Role() == LoopRole::Outer ? f.face.outerLoops : f.face.holes);
        f.face.curves += static_cast<int>(loop.Curves().size());
      }
      f.face.pieces = trim->domain->NumPieces();
    }
    ++f.face.patches;
    if (trim->ClassifyBox(ParamBox{.min = glm::dvec2(0.0), .max = glm::dvec2(1.0)}) ==
        TrimRegion::Out)
      ++f.face.culledPatches;
    const ParamBox box =
        trim->faceFromPatch.Apply(ParamBox{.min = glm::dvec2(0.0), .max = glm::dvec2(1.0)});
    const double area = (box.max.x - box.min.x) * (box.max.y - box.min.y);
    int kept = 0;
    for (int j = 0; j < kTrimSamples; ++j)
      for (int i = 0; i < kTrimSamples; ++i)
        kept += trim->Contains(glm::dvec2(i + 0.5, j + 0.5) / double(kTrimSamples));
    f.area += area;
    f.keptArea += area * kept / double(kTrimSamples * kTrimSamples);
  }
  for (auto& [domain, f] : faces) {
    f.face.keptFraction = f.area > 0.0 ? f.keptArea / f.area : 0.0;
    info.trims.push_back(f.face);
  }
  std::sort(info.trims.begin(), info.trims.end(), [](const TrimFaceInfo& a, const TrimFaceInfo& b) {
    return a.firstPatch < b.firstPatch;
  });
}

}  // namespace

const char* ToString(Orientation o) {
  switch (o) {
    case Orientation::Outward:
      return "outward";
    case Orientation::Inward:
      return "inward";
    case Orientation::Unclear:
      return "unclear";
  }
  return "unclear";
}

const char* ToString(DegenerateKind k) {
  switch (k) {
    case DegenerateKind::CollapsedEdge:
      return "collapsed edge";
    case DegenerateKind::DegenerateEdge:
      return "degenerate edge";
    case DegenerateKind::DegenerateCorner:
      return "degenerate corner";
  }
  return "";
}

ModelInfo AnalyzeModel(const PatchSet& surface, const ModelInfoOptions& options) {
  ModelInfo info;
  info.numPatches = surface.NumPatches();
  info.bounds = surface.Bounds();
  const glm::dvec3 centre = info.bounds.Center();

  std::vector<double> gx, gw;
  GaussLegendre01(options.gaussPoints, gx, gw);
  const int cells = std::max(1, options.cells);
  const int perSide = cells * options.gaussPoints;
  std::vector<double> nodes(perSide), weights(perSide);
  for (int c = 0; c < cells; ++c) {
    for (int k = 0; k < options.gaussPoints; ++k) {
      nodes[c * options.gaussPoints + k] = (c + gx[k]) / cells;
      weights[c * options.gaussPoints + k] = gw[k] / cells;
    }
  }

  double absVolume = 0.0;
  std::vector<glm::dvec2> uv(perSide * perSide);
  std::vector<double> jac(perSide * perSide);
  std::vector<SurfaceSample> out(uv.size());
  for (int patch = 0; patch < info.numPatches; ++patch) {
    const PatchDomain domain = surface.Domain(patch);
    if (domain == PatchDomain::Triangle) ++info.numTrianglePatches;
    const Bounds3 pb = surface.PatchBounds(patch);
    double scale = glm::length(pb.Diagonal());
    if (!(scale > 0.0)) scale = 1.0;

    // --- quadrature: the square directly; the triangle through the collapsed square
    //     (s,t) ↦ (s, (1−s)·t), Jacobian (1 − s).
    for (int i = 0; i < perSide; ++i) {
      for (int j = 0; j < perSide; ++j) {
        const double s = nodes[j], t = nodes[i];
        const int k = i * perSide + j;
        if (domain == PatchDomain::Quad) {
          uv[k] = {s, t};
          jac[k] = weights[i] * weights[j];
        } else {
          uv[k] = {s, (1.0 - s) * t};
          jac[k] = weights[i] * weights[j] * (1.0 - s);
        }
      }
    }
    surface.Evaluate(patch, uv, out);
    // The patch's geometric extents along u and v, what the degeneracy tests measure dPdu and
    // dPdv against: the fastest speed of its u and v isolines over the quadrature points (a
    // length per unit of parameter, whatever the patch's parametric width), and never below
    // the rounding of its coordinates.
    glm::dvec2 extents(0.0);
    for (const SurfaceSample& o : out) {
      const double lu = glm::length(o.dPdu), lv = glm::length(o.dPdv);
      if (std::isfinite(lu)) extents.x = std::max(extents.x, lu);
      if (std::isfinite(lv)) extents.y = std::max(extents.y, lv);
    }
    if (!(extents.x > 0.0)) extents.x = scale;
    if (!(extents.y > 0.0)) extents.y = scale;
    const glm::dvec3 reach = glm::max(glm::abs(pb.min), glm::abs(pb.max));
    const double largest = std::max({reach.x, reach.y, reach.z});
    if (std::isfinite(largest))
      extents = glm::max(extents, glm::dvec2(RoundingLengthScale(largest)));
    const PatchTrim* trim = surface.Trim(patch);
    for (size_t k = 0; k < uv.size(); ++k) {
      if (trim && !trim->Contains(uv[k])) continue;
      // N dA = (dPdu × dPdv) du dv, unnormalized: the area element is its length.
      const glm::dvec3 n = glm::cross(out[k].dPdu, out[k].dPdv);
      const double f = glm::dot(out[k].P - centre, n) / 3.0;
      if (!std::isfinite(f)) continue;
      info.signedVolume += jac[k] * f;
      absVolume += jac[k] * std::abs(f);
      info.area += jac[k] * glm::length(n);
    }

    // --- degenerate edges: sample each boundary edge.
    const auto& edges = Edges(domain);
    std::vector<bool> edgeFlagged(edges.size(), false);
    for (size_t e = 0; e < edges.size(); ++e) {
      const int n = std::max(2, options.edgeSamples);
      std::vector<glm::dvec2> es(n);
      for (int k = 0; k < n; ++k) {
        const double t = double(k) / (n - 1);
        es[k] = edges[e].a + t * (edges[e].b - edges[e].a);
      }
      std::vector<SurfaceSample> eo(n);
      surface.Evaluate(patch, es, eo);
      const glm::dvec2 dir = edges[e].b - edges[e].a;
      bool collapsed = true, degenerate = true, defined = true;
      for (int k = 0; k < n; ++k) {
        // Tangent along the edge: dP/dt = dPdu·du/dt + dPdv·dv/dt.
        const glm::dvec3 tangent = dir.x * eo[k].dPdu + dir.y * eo[k].dPdv;
        const double along = std::abs(dir.x) * extents.x + std::abs(dir.y) * extents.y;
        if (glm::length(tangent) > kDegenerateTolerance * along) collapsed = false;
        if (!IsDegenerate(eo[k].dPdu, eo[k].dPdv, extents)) degenerate = false;
        if (!eo[k].normalDefined) defined = false;
      }
      if (!collapsed && !degenerate) continue;
      edgeFlagged[e] = true;
      const SurfaceSample& mid = eo[n / 2];
      info.degenerate.push_back(
          {patch, collapsed ? DegenerateKind::CollapsedEdge : DegenerateKind::DegenerateEdge,
           edges[e].name, mid.P, defined, mid.N});
    }

    // --- degenerate corners not on a flagged edge (edge e runs from corner e to e+1).
    for (size_t c = 0; c < edges.size(); ++c) {
      const size_t prev = (c + edges.size() - 1) % edges.size();
      if (edgeFlagged[c] || edgeFlagged[prev]) continue;
      const glm::dvec2 corner = edges[c].a;
      const SurfaceSample s = surface.EvaluateOne(patch, corner);
      if (!IsDegenerate(s.dPdu, s.dPdv, extents)) continue;
      info.degenerate.push_back(
          {patch, DegenerateKind::DegenerateCorner, CornerName(corner), s.P, s.normalDefined, s.N});
    }
  }

  AnalyzeTrims(surface, info);
  info.orientationScore = absVolume > 0.0 ? info.signedVolume / absVolume : 0.0;
  if (info.orientationScore >= options.unclearBelow)
    info.orientation = Orientation::Outward;
  else if (info.orientationScore <= -options.unclearBelow)
    info.orientation = Orientation::Inward;
  else
    info.orientation = Orientation::Unclear;
  return info;
}

std::string FormatModelInfo(const ModelInfo& info) {
  std::ostringstream s;
  char buf[256];
  s << info.numPatches << " patches";
  if (info.numTrianglePatches) s << " (" << info.numTrianglePatches << " triangular)";
  s << "\n";
  std::snprintf(buf, sizeof buf, "bounds (%g, %g, %g) .. (%g, %g, %g)\n", info.bounds.min.x,
                info.bounds.min.y, info.bounds.min.z, info.bounds.max.x, info.bounds.max.y,
                info.bounds.max.z);
  s << buf;
  std::snprintf(buf, sizeof buf,
                "area %.6g, signed volume %.6g (1/3 ∫ (P−c)·N dA), orientation %s "
                "(score %+.3f of ±1)",
                info.area, info.signedVolume, ToString(info.orientation), info.orientationScore);
  s << buf;
  if (info.degenerate.empty()) {
    s << "\nno degenerate edges or corners";
  } else {
    s << "\n" << info.degenerate.size() << " degenerate features:";
    for (const DegenerateFeature& f : info.degenerate) {
      std::snprintf(buf, sizeof buf, "\n  patch %d: %s %s at (%g, %g, %g), ", f.patch,
                    ToString(f.kind), f.where.c_str(), f.point.x, f.point.y, f.point.z);
      s << buf;
      if (f.normalDefined) {
        std::snprintf(buf, sizeof buf, "normal (%.4g, %.4g, %.4g)", f.normal.x, f.normal.y,
                      f.normal.z);
        s << buf;
      } else {
        s << "no normal (cone apex or higher-order singularity)";
      }
    }
  }
  if (info.trimmedPatches > 0) {
    s << "\n"
      << info.trimmedPatches << " trimmed patches in " << info.trims.size()
      << (info.trims.size() == 1 ? " face" : " faces")
      << " (area and volume of the kept part; kept fraction from " << kTrimSamples << "x"
      << kTrimSamples << " samples per patch):";
    for (const TrimFaceInfo& f : info.trims) {
      std::snprintf(buf, sizeof buf,
                    "\n  face at patch %d: %d patches (%d trimmed away), %d outer loops, %d "
                    "holes, %d curves in %d monotone pieces, %.1f%% of its domain kept",
                    f.firstPatch, f.patches, f.culledPatches, f.outerLoops, f.holes, f.curves,
                    f.pieces, 100.0 * f.keptFraction);
      s << buf;
    }
  }
  return s.str();
}

}  // namespace patchlight
