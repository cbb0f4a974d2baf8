// CAD files: the module's B-spline pieces and pcurves become Bézier patches, their maps onto the
// face's (U,V), and the face's TrimDomain.
#include "surfaces/cad_reader.h"

#include "surfaces/bezier_patch.h"
#include "surfaces/bspline.h"
#include "surfaces/trim_curve.h"
#include "surfaces/trim_domain.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <sstream>
#include <utility>

namespace patchlight {
namespace {

std::string Lowercase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string Num(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

// The patch mirrored in s: column j becomes column degreeU − j, so dPdu changes sign and with
// it the normal.
BezierPatch MirrorU(const BezierPatch& p) {
  const int nu = p.DegreeU() + 1, nv = p.DegreeV() + 1;
  std::vector<glm::dvec3> points(p.Points().size());
  std::vector<double> weights(p.Weights().size());
  for (int i = 0; i < nv; ++i) {
    for (int j = 0; j < nu; ++j) {
      points[i * nu + j] = p.Point(i, nu - 1 - j);
      if (p.IsRational()) weights[i * nu + j] = p.Weight(i, nu - 1 - j);
    }
  }
  return BezierPatch(p.DegreeU(), p.DegreeV(), std::move(points), std::move(weights));
}

const AxisMap* FindSpan(const std::vector<CadSpanMap>& spans, double k0, double k1) {
  for (const CadSpanMap& s : spans)
    if (s.knot0 == k0 && s.knot1 == k1) return &s.map;
  return nullptr;
}

// One loop's curves in order, joints closed exactly where they are within the joint tolerance:
// the larger of kCadJointTolerance of the face's (U,V) diagonal and the edge's own end
// tolerance (its vertex's tolerance in (U,V), from the module).
bool LoopCurves(const CadTrimLoop& loop, double scale, std::vector<TrimCurve>& curves,
                double& maxGap, std::string& why) {
  std::vector<double> jointTolerance;  // per curve, at its end
  for (size_t e = 0; e < loop.edges.size(); ++e) {
    const CadTrimEdge& edge = loop.edges[e];
    if (std::string c = CheckTrimBSpline(edge.curve); !c.empty()) {
      why = "edge " + std::to_string(e + 1) + "'s curve: " + c;
      return false;
    }
    // An edge of no extent in the face adds no curve, but its vertex still joins the others.
    if (edge.t0 != edge.t1) {
      for (TrimCurve& c : TrimBSplineToBezier(edge.curve, edge.t0, edge.t1)) {
        curves.push_back(std::move(c));
        jointTolerance.push_back(0.0);
      }
    }
    if (!jointTolerance.empty())
      jointTolerance.back() = std::max(jointTolerance.back(), edge.endTolerance);
  }
  if (curves.empty()) {
    why = "a loop of no extent";
    return false;
  }
  for (size_t k = 0; k < curves.size(); ++k) {
    TrimCurve& next = curves[(k + 1) % curves.size()];
    const glm::dvec2 end = curves[k].End();
    const double gap = glm::length(next.Start() - end);
    if (!(gap <= std::max(kCadJointTolerance * scale, jointTolerance[k]))) {
      why = "loop does not close: a curve ends at (" + Num(end.x) + ", " + Num(end.y) +
            ") but the next starts at (" + Num(next.Start().x) + ", " + Num(next.Start().y) +
            "), " + Num(gap) + " apart in (U,V)";
      return false;
    }
    maxGap = std::max(maxGap, gap / scale);
    next.SetStart(end);
  }
  return true;
}

std::shared_ptr<const TrimDomain> BuildDomain(const CadFace& face, CadFaceSummary& summary,
                                              double& maxGap, std::string& why) {
  const double scale = std::max(glm::length(face.domain.max - face.domain.min), 1e-300);
  std::vector<TrimLoop> loops;
  for (const CadTrimLoop& loop : face.loops) {
    std::vector<TrimCurve> curves;
    if (!LoopCurves(loop, scale, curves, maxGap, why)) return nullptr;
    for (const CadTrimEdge& e : loop.edges) {
      summary.numEdges += 1;
      summary.numSeamEdges += e.seam;
      summary.numDegeneratedEdges += e.degenerated;
    }
    // OpenCASCADE's orientation is trusted (CAD_NOTES §1.3): a loop against its role is a
    // broken face, not one to guess at.
    std::optional<TrimLoop> built =
        TrimLoop::Build(std::move(curves),
                        {.role = loop.outer ? LoopRole::Outer : LoopRole::Hole,
                         .orientation = OrientationPolicy::Refuse,
                         .scale = scale},
                        why);
    if (!built) {
      why = std::string(loop.outer ? "outer" : "inner") + " loop: " + why;
      return nullptr;
    }
    summary.numLoops += 1;
    summary.numHoles += !loop.outer;
    loops.push_back(std::move(*built));
  }
  if (loops.empty()) {
    // A face without wires is bounded by its surface's natural bounds.
    const glm::dvec2 a = face.domain.min, b = face.domain.max;
    std::vector<TrimCurve> sides = {TrimLine(a, {b.x, a.y}), TrimLine({b.x, a.y}, b),
                                    TrimLine(b, {a.x, b.y}), TrimLine({a.x, b.y}, a)};
    std::optional<TrimLoop> l = TrimLoop::Build(std::move(sides), {.scale = scale}, why);
    if (!l) return nullptr;
    loops.push_back(std::move(*l));
    summary.numLoops = 1;
  }
  return std::make_shared<const TrimDomain>(std::move(loops));
}

// The face's patches and their trims appended to `patches` / `trims`.
bool AddFace(const CadFace& face, const std::shared_ptr<const TrimDomain>& domain,
             std::vector<BezierPatch>& patches, std::vector<PatchTrim>& trims, std::string& why) {
  for (const CadSurfacePiece& piece : face.pieces) {
    if (std::string c = CheckBSplineSurface(piece.surface); !c.empty()) {
      why = "converted surface: " + c;
      return false;
    }
    const BSplineSurface& s = piece.surface;
    BezierConversion conv = BSplineToBezier(s, s.UMin(), s.UMax(), s.VMin(), s.VMax());
    for (size_t k = 0; k < conv.patches.size(); ++k) {
      const ParameterRect& r = conv.spans[k];
      const AxisMap* mu = FindSpan(piece.uSpans, r.u0, r.u1);
      const AxisMap* mv = FindSpan(piece.vSpans, r.v0, r.v1);
      if (!mu || !mv) {
        why = "a knot span without a parameter map";
        return false;
      }
      ParamMap map{.u = *mu, .v = *mv};
      if (face.reversed) {
        patches.push_back(MirrorU(conv.patches[k]));
        map.u = map.u.Reversed();
      } else {
        patches.push_back(std::move(conv.patches[k]));
      }
      trims.push_back(PatchTrim{.domain = domain, .faceFromPatch = map});
    }
  }
  return true;
}

// One patch set per distinct face colour, patches in model order within each (exact colour
// equality: a file's colour is one value, repeated).
std::vector<CadColorGroup> GroupByColor(const CadModel& model, const BezierPatchSet& patches,
                                        const std::vector<PatchTrim>& trims) {
  std::vector<CadColorGroup> groups;
  std::vector<std::vector<BezierPatch>> groupPatches;
  std::vector<std::vector<PatchTrim>> groupTrims;
  std::vector<int> faceGroup(model.faces.size(), -1);
  for (size_t f = 0; f < model.faces.size(); ++f) {
    const std::optional<glm::vec3>& c = model.faces[f].color;
    size_t g = 0;
    while (g < groups.size() && groups[g].color != c) ++g;
    if (g == groups.size()) {
      groups.push_back({.color = c, .surface = nullptr, .numFaces = 0});
      groupPatches.emplace_back();
      groupTrims.emplace_back();
    }
    faceGroup[f] = static_cast<int>(g);
    groups[g].numFaces += 1;
  }
  for (size_t p = 0; p < model.patchFace.size(); ++p) {
    const int g = faceGroup[model.patchFace[p]];
    groupPatches[g].push_back(patches.Patch(static_cast<int>(p)));
    groupTrims[g].push_back(trims[p]);
  }
  for (size_t g = 0; g < groups.size(); ++g)
    groups[g].surface = std::make_shared<const TrimmedPatchSet>(
        std::make_shared<const BezierPatchSet>(std::move(groupPatches[g])),
        std::move(groupTrims[g]));
  return groups;
}

}  // namespace

int CadModel::NumApproximated() const {
  return static_cast<int>(std::count_if(faces.begin(), faces.end(),
                                        [](const CadFaceSummary& f) { return f.approximated; }));
}

std::map<std::string, int> CadModel::FacesByType() const {
  std::map<std::string, int> byType;
  for (const CadFaceSummary& f : faces) byType[f.surfaceType] += 1;
  return byType;
}

bool IsCadFileName(const std::string& path) {
  const std::string ext = Lowercase(std::filesystem::path(path).extension().string());
  return ext == ".step" || ext == ".stp" || ext == ".iges" || ext == ".igs" || ext == ".brep";
}

std::optional<CadModel> ReadCadFile(const std::string& path, const CadReadOptions& options,
                                    std::string* error) {
  std::string why;
  const CadModule* module = LoadCadModule(&why);
  if (!module) {
    if (error) *error = path + ": cannot read CAD files: " + why;
    return std::nullopt;
  }
  CadModelData data;
  if (!module->Read(path, options, &data, error)) return std::nullopt;

  CadModel model;
  model.format = data.format;
  model.units = data.units;
  model.fileUnits = data.fileUnits;
  model.unitScale = data.unitScale;
  model.parts = data.parts;
  model.numFaces = data.numFaces;
  model.bounds = data.bounds;
  model.failures = data.failures;
  model.approximationTolerance =
      options.approximationTolerance * glm::length(data.bounds.Diagonal());
  std::vector<BezierPatch> patches;
  std::vector<PatchTrim> trims;
  for (const CadFace& face : data.faces) {
    CadFaceSummary summary{.index = face.index,
                           .part = face.part,
                           .color = face.color,
                           .surfaceType = face.surfaceType,
                           .reversed = face.reversed,
                           .approximated = face.approximated,
                           .firstPatch = static_cast<int>(patches.size()),
                           .domain = face.domain};
    double gap = 0.0;
    std::shared_ptr<const TrimDomain> domain = BuildDomain(face, summary, gap, why);
    const size_t before = patches.size();
    if (!domain || !AddFace(face, domain, patches, trims, why)) {
      patches.erase(patches.begin() + static_cast<std::ptrdiff_t>(before), patches.end());
      trims.resize(before);
      model.failures.push_back({face.index, face.surfaceType, why});
      continue;
    }
    summary.numPatches = static_cast<int>(patches.size() - before);
    model.maxJointGap = std::max(model.maxJointGap, gap);
    if (face.approximated)
      model.maxApproximationError = std::max(model.maxApproximationError, face.approximationError);
    model.patchFace.insert(model.patchFace.end(), summary.numPatches,
                           static_cast<int>(model.faces.size()));
    model.faces.push_back(std::move(summary));
  }
  if (patches.empty()) {
    if (error) {
      *error =
          path + ": none of its " + std::to_string(data.numFaces) + " faces could be converted";
      if (!model.failures.empty())
        *error += " (face " + std::to_string(model.failures.front().face) + ", " +
                  model.failures.front().surfaceType + ": " + model.failures.front().reason + ")";
    }
    return std::nullopt;
  }
  const auto all = std::make_shared<const BezierPatchSet>(std::move(patches));
  const bool anyColor = std::any_of(model.faces.begin(), model.faces.end(),
                                    [](const CadFaceSummary& f) { return f.color.has_value(); });
  if (anyColor) model.colorGroups = GroupByColor(model, *all, trims);
  model.surface = std::make_shared<const TrimmedPatchSet>(all, std::move(trims));
  return model;
}

std::string DescribeCadModel(const CadModel& model) {
  std::ostringstream s;
  s << model.format << ", " << model.numFaces << " face" << (model.numFaces == 1 ? "" : "s");
  std::vector<std::pair<int, std::string>> byType;
  for (const auto& [type, n] : model.FacesByType()) byType.emplace_back(-n, type);
  std::sort(byType.begin(), byType.end());
  s << " (";
  for (size_t k = 0; k < byType.size(); ++k)
    s << (k ? ", " : "") << -byType[k].first << " " << byType[k].second;
  s << ")";
  int reversed = 0, loops = 0, holes = 0;
  for (const CadFaceSummary& f : model.faces) {
    reversed += f.reversed;
    loops += f.numLoops;
    holes += f.numHoles;
  }
  s << ", " << reversed << " reversed, " << loops << " loops (" << holes << " holes), "
    << model.NumApproximated() << " approximated";
  if (model.NumApproximated() > 0)
    s << " (max error " << Num(model.maxApproximationError) << " " << model.units << ")";
  if (!model.failures.empty()) s << ", " << model.failures.size() << " not converted";
  s << ", " << model.units;
  if (!model.fileUnits.empty() && model.fileUnits != model.units)
    s << " (file: " << model.fileUnits << ")";
  return s.str();
}

}  // namespace patchlight
