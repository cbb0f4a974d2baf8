#include "surfaces/subdivision_surface.h"

#include "surfaces/bezier_patch.h"
#include "surfaces/normal.h"
#include "surfaces/subdivision_cage.h"
#include "surfaces/subdivision_pieces.h"

#include <tbb/parallel_for.h>

#include <opensubdiv/bfr/refinerSurfaceFactory.h>
#include <opensubdiv/bfr/surface.h>
#include <opensubdiv/far/primvarRefiner.h>

#include <algorithm>
#include <cassert>
#include <cmath>

#include <glm/geometric.hpp>

namespace patchlight {
namespace {

namespace Bfr = OpenSubdiv::Bfr;
namespace Far = OpenSubdiv::Far;

using BfrSurface = Bfr::Surface<double>;

// EvaluatePoint's sub-face argument for "the face's own (u,v)".
constexpr int kWholeFace = -1;

// Quadrant k of a split quad starts at this corner of the face's (u,v) and is half as wide.
constexpr double kQuadrantOrigin[4][2] = {{0, 0}, {0.5, 0}, {0.5, 0.5}, {0, 0.5}};

// Clamps (u,v) into a patch domain. NaN goes to 0 so nothing undefined reaches Bfr.
glm::dvec2 ClampToDomain(glm::dvec2 uv, PatchDomain domain) {
  for (int k = 0; k < 2; ++k) uv[k] = std::isnan(uv[k]) ? 0.0 : std::clamp(uv[k], 0.0, 1.0);
  if (domain == PatchDomain::Triangle && uv.x + uv.y > 1.0) {
    // Closest point on the hypotenuse u + v = 1, kept inside [0,1]².
    const double excess = 0.5 * (uv.x + uv.y - 1.0);
    uv.x = std::clamp(uv.x - excess, 0.0, 1.0);
    uv.y = 1.0 - uv.x;
  }
  return uv;
}

}  // namespace

// One base face: its Bfr surface (invalid for a hole), where its patch points live, and its
// patches.
struct FaceRecord {
  BfrSurface surface;
  std::size_t pointOffset = 0;  // index of the first patch point's x in Impl::patchPoints
  int firstPatch = 0;
  int numPatches = 0;      // 0 hole, 1 single patch, N sub-faces, 4 quadrants
  bool quadrants = false;  // a quad split at u = ½, v = ½ (mixed meshes, see NumberPatches)
  Bounds3 bounds;          // of all patch points
  double lengthScale = 1.0;
  // A regular interior face as bicubic Bézier patches (RegularInteriorFace): [0] the whole
  // face in Bfr's (u,v), [1..4] its quadrants when `quadrants`. Empty: Bfr evaluates.
  std::vector<BezierPatch> bezier;
  // Any other quad evaluated through its Far pieces (SubdivisionPieces), checked against Bfr.
  bool pieces = false;
};

namespace {

// Where a patch of a pieces face lies in the face's (u,v): (u,v) = origin + scale·(s,t), its
// quadrant's corner and ½, or the whole face.
struct PatchPlace {
  glm::dvec2 origin{0.0};
  double scale = 1.0;
};
PatchPlace PlaceInFace(const FaceRecord& rec, SubdivisionPatchFace pf) {
  if (!rec.quadrants) return {};
  return {glm::dvec2(kQuadrantOrigin[pf.subFace][0], kQuadrantOrigin[pf.subFace][1]), 0.5};
}

// True when quad `f` is a uniform bicubic B-spline patch of its 16-point 1-ring, untouched by
// any rule but the smooth interior one: its four vertices interior and manifold, of valence 4,
// with no sharpness of their own and none on any incident edge, and every face around them a
// quad and not a hole. The limit surface over a face depends on its vertices' rules and those
// of the edges incident to them only (recursively the same set under refinement), so tags
// further out cannot reach it.
bool RegularInteriorFace(const Far::TopologyLevel& level, int f) {
  if (level.IsFaceHole(f)) return false;
  const Far::ConstIndexArray fv = level.GetFaceVertices(f);
  if (fv.size() != 4) return false;
  for (int k = 0; k < 4; ++k) {
    const Far::Index v = fv[k];
    if (level.IsVertexBoundary(v) || level.IsVertexNonManifold(v) ||
        level.GetVertexSharpness(v) > 0.0f)
      return false;
    const Far::ConstIndexArray ve = level.GetVertexEdges(v);
    const Far::ConstIndexArray vf = level.GetVertexFaces(v);
    if (ve.size() != 4 || vf.size() != 4) return false;
    for (int e = 0; e < 4; ++e)
      if (level.IsEdgeBoundary(ve[e]) || level.GetEdgeSharpness(ve[e]) > 0.0f) return false;
    for (int g = 0; g < 4; ++g)
      if (level.IsFaceHole(vf[g]) || level.GetFaceVertices(vf[g]).size() != 4) return false;
  }
  return true;
}

// The bicubic Bézier net of a regular face from Bfr's 16 control points (4×4, row-major, u
// along a row, the face at [1..2]²): the uniform cubic B-spline → Bézier basis change per
// direction, bez = M·G·Mᵀ with M = (1/6)·[[1,4,1,0],[0,4,2,0],[0,2,4,0],[0,1,4,1]]. Checked
// against Bfr on a 4×4 grid of the face (two bicubics equal there are equal everywhere), to
// 1e-11 of the face's size for P and both derivatives (conversion and evaluation differ by
// rounding only, ~1e-15); nullopt if Bfr's point order were ever other than assumed.
std::optional<BezierPatch> RegularFaceAsBezier(const BfrSurface& surface, const double* points,
                                               double lengthScale) {
  if (surface.GetNumControlPoints() != 16) return std::nullopt;
  static constexpr double m[4][4] = {{1 / 6.0, 4 / 6.0, 1 / 6.0, 0},
                                     {0, 4 / 6.0, 2 / 6.0, 0},
                                     {0, 2 / 6.0, 4 / 6.0, 0},
                                     {0, 1 / 6.0, 4 / 6.0, 1 / 6.0}};
  auto g = [&](int a, int b) {
    const double* p = points + 3 * (4 * a + b);
    return glm::dvec3(p[0], p[1], p[2]);
  };
  std::vector<glm::dvec3> bez(16, glm::dvec3(0.0));
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) bez[4 * i + j] += m[i][a] * m[j][b] * g(a, b);
  BezierPatch patch(3, 3, std::move(bez));
  const BfrSurface::PointDescriptor desc(3);
  for (int i = 0; i <= 3; ++i) {
    for (int j = 0; j <= 3; ++j) {
      const double uv[2] = {j / 3.0, i / 3.0};
      double P[3], Du[3], Dv[3];
      surface.Evaluate(uv, points, desc, P, Du, Dv);
      const SurfaceSample s = patch.EvaluateOne({uv[0], uv[1]});
      const double tolerance = 1e-11 * lengthScale;
      if (glm::length(s.P - glm::dvec3(P[0], P[1], P[2])) > tolerance ||
          glm::length(s.dPdu - glm::dvec3(Du[0], Du[1], Du[2])) > tolerance ||
          glm::length(s.dPdv - glm::dvec3(Dv[0], Dv[1], Dv[2])) > tolerance)
        return std::nullopt;
    }
  }
  return patch;
}

// Bfr surfaces, built once per face so evaluation never touches the factory or its cache
// (the default cache is not thread-safe); each face's patch points are appended to
// `patchPoints`. A Bfr::Surface keeps what it needs of its factory (irregular patch trees are
// shared by reference count). Counts the irregular faces. A face that `pieces` cover is checked
// against its Bfr surface (at every piece if `everyPiece`) and, if they agree, keeps neither
// the surface nor its points. The faces go in blocks, in parallel, each block with its own
// factory, so a factory's cache of patch trees stays small next to the pieces (one cache for
// the car's covered faces kept 9 MB more at the peak; without a cache the trees of similar
// faces are rebuilt, +35 ms); the blocks' points are joined in face order, as one pass would
// append them.
void BuildFaceSurfaces(const Far::TopologyRefiner& refiner, const ObjCage& cage,
                       const SubdivisionOptions& options, SubdivisionPieces* pieces,
                       bool everyPiece, std::vector<FaceRecord>& faces,
                       std::vector<double>& patchPoints, SubdivisionInfo& info) {
  constexpr int kFacesPerBlock = 256;
  Bfr::RefinerSurfaceFactory<>::Options factoryOptions;
  factoryOptions.SetApproxLevelSmooth(options.approxLevelSmooth);
  factoryOptions.SetApproxLevelSharp(options.approxLevelSharp);

  std::vector<double> meshPoints;
  meshPoints.reserve(3 * cage.positions.size());
  for (const glm::dvec3& p : cage.positions) meshPoints.insert(meshPoints.end(), {p.x, p.y, p.z});

  faces.resize(cage.NumFaces());
  struct Block {
    std::vector<double> points;  // the patch points its faces keep, in face order
    SubdivisionInfo counts;      // irregular faces and pieces
  };
  std::vector<Block> blocks((cage.NumFaces() + kFacesPerBlock - 1) / kFacesPerBlock);
  tbb::parallel_for(0, static_cast<int>(blocks.size()), [&](int index) {
    Block& block = blocks[index];
    Bfr::RefinerSurfaceFactory<> factory(refiner, factoryOptions);
    const int end = std::min(cage.NumFaces(), (index + 1) * kFacesPerBlock);
    for (int f = index * kFacesPerBlock; f < end; ++f) {
      FaceRecord& rec = faces[f];
      if (!factory.InitVertexSurface(f, &rec.surface)) continue;  // a hole, or no limit surface
      const int numPoints = rec.surface.GetNumPatchPoints();
      rec.pointOffset = block.points.size();
      block.points.resize(rec.pointOffset + 3 * static_cast<std::size_t>(numPoints));
      double* points = block.points.data() + rec.pointOffset;
      rec.surface.PreparePatchPoints(meshPoints.data(), BfrSurface::PointDescriptor(3), points,
                                     BfrSurface::PointDescriptor(3));
      for (int k = 0; k < numPoints; ++k)
        rec.bounds.Extend(glm::dvec3(points[3 * k], points[3 * k + 1], points[3 * k + 2]));
      const double diagonal = glm::length(rec.bounds.Diagonal());
      rec.lengthScale = diagonal > 0.0 && std::isfinite(diagonal) ? diagonal : 1.0;
      const Bfr::Parameterization param = rec.surface.GetParameterization();
      rec.numPatches = param.HasSubFaces() ? param.GetFaceSize() : 1;
      if (!rec.surface.IsRegular()) ++block.counts.irregularFaces;
      // Regular interior Catmull-Clark faces evaluate as bicubic Bézier patches, through the
      // vector kernels; for a regular face Bfr's patch points are its control points.
      if (options.regularFacesAsBezier && options.scheme == SubdivisionScheme::Catmark &&
          rec.surface.IsRegular() && RegularInteriorFace(refiner.GetLevel(0), f)) {
        if (std::optional<BezierPatch> b =
                RegularFaceAsBezier(rec.surface, points, rec.lengthScale))
          rec.bezier.push_back(std::move(*b));
      }
      if (pieces == nullptr || !pieces->Covers(f)) continue;
      if (!pieces->AgreesWithBfr(f, rec.surface, points, rec.lengthScale, everyPiece)) {
        pieces->Drop(f);
        ++block.counts.piecesRejected;
        continue;
      }
      rec.pieces = true;
      ++block.counts.pieceFaces;
      block.counts.bezierPieces += pieces->NumBezierPieces(f);
      block.counts.bsplinePieces += pieces->NumBSplinePieces(f);
      block.counts.gregoryPieces += pieces->NumGregoryPieces(f);
      rec.surface.Clear();
      block.points.resize(rec.pointOffset);  // its points were the last ones appended
      rec.pointOffset = 0;
    }
  });
  for (std::size_t index = 0; index < blocks.size(); ++index) {
    const Block& block = blocks[index];
    const std::size_t base = patchPoints.size();
    const int end = std::min(cage.NumFaces(), static_cast<int>(index + 1) * kFacesPerBlock);
    for (int f = static_cast<int>(index) * kFacesPerBlock; f < end; ++f)
      if (faces[f].surface.IsValid()) faces[f].pointOffset += base;
    patchPoints.insert(patchPoints.end(), block.points.begin(), block.points.end());
    info.irregularFaces += block.counts.irregularFaces;
    info.piecesRejected += block.counts.piecesRejected;
    info.pieceFaces += block.counts.pieceFaces;
    info.bezierPieces += block.counts.bezierPieces;
    info.bsplinePieces += block.counts.bsplinePieces;
    info.gregoryPieces += block.counts.gregoryPieces;
  }
}

// Patches, numbered face by face. A sub-face's edges on the face boundary are half cage edges,
// so a quad next to an N-gon would meet two patch edges with one of its own: a T-junction that
// the renderer's per-edge rates (each edge rated from its own geometry) cannot stitch. So in a
// mesh with any sub-faced face, every quad is split into four quadrants too, and every patch
// edge is again shared by exactly two patches. All-quad and Loop meshes keep one patch per
// face.
void NumberPatches(std::vector<FaceRecord>& faces, std::vector<SubdivisionPatchFace>& patchFaces) {
  const bool anySubFaces =
      std::any_of(faces.begin(), faces.end(), [](const FaceRecord& r) { return r.numPatches > 1; });
  for (int f = 0; f < static_cast<int>(faces.size()); ++f) {
    FaceRecord& rec = faces[f];
    rec.firstPatch = static_cast<int>(patchFaces.size());
    if (anySubFaces && rec.numPatches == 1) {
      rec.quadrants = true;
      rec.numPatches = 4;
    }
    for (int s = 0; s < rec.numPatches; ++s) patchFaces.push_back({f, s});
    // Quadrant k of a Bézier face: split at u = ½ and v = ½ (de Casteljau, exact up to
    // rounding), in EvaluatePoint's corner order (0,0), (½,0), (½,½), (0,½).
    if (rec.quadrants && !rec.bezier.empty()) {
      const auto [left, right] = rec.bezier[0].SplitU(0.5);
      const auto [leftLow, leftHigh] = left.SplitV(0.5);
      const auto [rightLow, rightHigh] = right.SplitV(0.5);
      rec.bezier.insert(rec.bezier.end(), {leftLow, rightLow, rightHigh, leftHigh});
    }
  }
}

// Faces evaluated as Bézier patches or through their pieces no longer need their Bfr surface
// (its patch tree) or its patch points once checked: both are released (on the car ~25 MB, as
// much as the pieces themselves take), the other faces' points are packed together.
void ReleaseBfrOfFastFaces(std::vector<FaceRecord>& faces, std::vector<double>& patchPoints) {
  std::vector<double> kept;
  for (FaceRecord& rec : faces) {
    if (rec.numPatches == 0) continue;
    if (!rec.bezier.empty() || rec.pieces) {
      rec.surface.Clear();
      rec.pointOffset = 0;
      continue;
    }
    const std::size_t n = 3 * static_cast<std::size_t>(rec.surface.GetNumPatchPoints());
    kept.insert(kept.end(), patchPoints.begin() + rec.pointOffset,
                patchPoints.begin() + rec.pointOffset + n);
    rec.pointOffset = kept.size() - n;
  }
  patchPoints = std::move(kept);
}

// Counts for `patchlight info`, from the base level of the refiner.
void CountTopology(const Far::TopologyLevel& level, const ObjCage& cage, int patches,
                   SubdivisionInfo& info) {
  info.faces = level.GetNumFaces();
  info.patches = patches;
  for (int f = 0; f < level.GetNumFaces(); ++f) info.holes += level.IsFaceHole(f) ? 1 : 0;
  for (int e = 0; e < level.GetNumEdges(); ++e) info.boundaryEdges += level.IsEdgeBoundary(e);
  for (int v = 0; v < level.GetNumVertices(); ++v) {
    if (!level.GetVertexFaces(v).empty() && !level.IsVertexValenceRegular(v))
      ++info.extraordinaryVertices;
  }
  // Creases and corners as tagged in the cage (Far also marks boundary edges and, with
  // edge-and-corner interpolation, boundary corners sharp; those are not counted).
  for (const CageCrease& c : cage.creases) {
    const Far::Index e = level.FindEdge(c.v0, c.v1);
    if (c.sharpness > 0.0 && e != Far::INDEX_INVALID && !level.IsEdgeBoundary(e)) ++info.creases;
  }
  for (const CageCorner& c : cage.corners) info.corners += c.sharpness > 0.0 ? 1 : 0;
}

}  // namespace

struct SubdivisionSurface::Impl {
  SubdivisionOptions options;
  ObjCage cage;  // kept for RefineCage (Far's refiner is rebuilt from it on demand)
  std::vector<FaceRecord> faces;
  std::vector<double> patchPoints;  // xyz of every face's patch points, concatenated
  std::vector<SubdivisionPatchFace> patchFaces;
  std::unique_ptr<SubdivisionPieces> pieces;  // Far pieces of the faces with FaceRecord::pieces
  PatchDomain domain = PatchDomain::Quad;     // Triangle for Loop, Quad otherwise
  SubdivisionInfo info;

  // Evaluates patch `subFace` of face `f` at patch coordinates `st` (already in [0,1]² or the
  // unit triangle), derivatives with respect to `st`. subFace = kWholeFace evaluates a face
  // without Bfr sub-faces at its own (u,v) = st.
  void EvaluatePoint(const FaceRecord& f, int subFace, glm::dvec2 st, SurfaceSample& s,
                     SecondDerivatives* second) const {
    const Bfr::Parameterization param = f.surface.GetParameterization();
    double uv[2] = {st.x, st.y};
    double scale = 1.0;
    if (param.HasSubFaces()) {
      // Normalized sub-face (s,t) ↦ tiled (u,v) = tile + ½(s,t), so d/ds = ½ d/du.
      const double sub[2] = {st.x, st.y};
      param.ConvertNormalizedSubFaceToCoord(subFace, sub, uv);
      scale = 0.5;
    } else if (f.quadrants && subFace != kWholeFace) {
      // Quadrant k at face corner k: (u,v) = corner origin + ½(s,t), so d/ds = ½ d/du.
      uv[0] = kQuadrantOrigin[subFace][0] + 0.5 * st.x;
      uv[1] = kQuadrantOrigin[subFace][1] + 0.5 * st.y;
      scale = 0.5;
    }
    const BfrSurface::PointDescriptor desc(3);
    const double* points = patchPoints.data() + f.pointOffset;
    double P[3], Du[3], Dv[3], Duu[3], Duv[3], Dvv[3];
    SecondDerivatives d2;
    f.surface.Evaluate(uv, points, desc, P, Du, Dv);
    s.P = glm::dvec3(P[0], P[1], P[2]);
    s.dPdu = scale * glm::dvec3(Du[0], Du[1], Du[2]);
    s.dPdv = scale * glm::dvec3(Dv[0], Dv[1], Dv[2]);
    const bool tri = param.GetType() == Bfr::Parameterization::TRI;
    // Second derivatives only when asked for or when the normal rule needs them.
    if (second != nullptr || IsDegenerate(s.dPdu, s.dPdv, f.lengthScale)) {
      f.surface.Evaluate(uv, points, desc, P, Du, Dv, Duu, Duv, Dvv);
      const double scale2 = scale * scale;
      d2.d2Pduu = scale2 * glm::dvec3(Duu[0], Duu[1], Duu[2]);
      d2.d2Pduv = scale2 * glm::dvec3(Duv[0], Duv[1], Duv[2]);
      d2.d2Pdvv = scale2 * glm::dvec3(Dvv[0], Dvv[1], Dvv[2]);
      if (tri && !f.surface.IsRegular()) FixRotatedTriangleSign(f, uv, s, d2);
      if (second != nullptr) *second = d2;
    }
    ComputeNormal(st, tri ? PatchDomain::Triangle : PatchDomain::Quad, s, d2, f.lengthScale);
  }

  // OpenSubdiv 3.5 negates second derivatives inside the "rotated" (middle) sub-triangles of a
  // Loop patch tree: Far's EvaluatePatchBasis scales them by derivSign·(derivSign·2^depth)²
  // where the sign belongs only to first derivatives. Which sub-triangle a point falls in is
  // private to Bfr, so the sign is recovered here from a one-sided difference of the (correct)
  // first derivatives along a step h into the triangle: Duu·ΔDu/h + Duv·ΔDv/h < 0 means
  // negated. Only the sign is taken from the difference; the values stay Bfr's exact ones.
  void FixRotatedTriangleSign(const FaceRecord& f, const double uv[2], const SurfaceSample& s,
                              SecondDerivatives& d2) const {
    // Triangles are never split, so patch and Bfr coordinates (and derivatives) coincide.
    constexpr double h = 1e-4;
    // Step +u where there is room, else −u, else −v (only the corner (0,1) needs that).
    const bool alongU = uv[0] + uv[1] + h <= 1.0 || uv[0] >= h;
    double step[2] = {uv[0], uv[1]};
    double sign = 1.0;
    if (alongU) {
      sign = uv[0] + uv[1] + h <= 1.0 ? 1.0 : -1.0;
      step[0] += sign * h;
    } else {
      sign = -1.0;
      step[1] -= h;
    }
    const BfrSurface::PointDescriptor desc(3);
    double P[3], Du[3], Dv[3];
    f.surface.Evaluate(step, patchPoints.data() + f.pointOffset, desc, P, Du, Dv);
    const glm::dvec3 dDu = sign * (glm::dvec3(Du[0], Du[1], Du[2]) - s.dPdu);
    const glm::dvec3 dDv = sign * (glm::dvec3(Dv[0], Dv[1], Dv[2]) - s.dPdv);
    const double agreement = alongU ? glm::dot(d2.d2Pduu, dDu) + glm::dot(d2.d2Pduv, dDv)
                                    : glm::dot(d2.d2Pduv, dDu) + glm::dot(d2.d2Pdvv, dDv);
    if (agreement < 0.0) {
      d2.d2Pduu = -d2.d2Pduu;
      d2.d2Pduv = -d2.d2Pduv;
      d2.d2Pdvv = -d2.d2Pdvv;
    }
  }
};

SubdivisionSurface::SubdivisionSurface(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SubdivisionSurface::~SubdivisionSurface() = default;

std::unique_ptr<SubdivisionSurface> SubdivisionSurface::Create(const ObjCage& cage,
                                                               const SubdivisionOptions& options,
                                                               std::string& error) {
  const std::string& name = cage.name.empty() ? std::string("<cage>") : cage.name;
  if (!detail::CheckCage(cage, options, name, error)) return nullptr;
  std::unique_ptr<Far::TopologyRefiner> refiner = detail::CreateRefiner(cage, options.scheme);
  if (!refiner) {
    error = name + ": OpenSubdiv rejected the mesh topology";
    return nullptr;
  }

  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->cage = cage;
  impl->domain =
      options.scheme == SubdivisionScheme::Loop ? PatchDomain::Triangle : PatchDomain::Quad;
  // The other Catmull-Clark quads (not regular interior faces) through Far's pieces of Bfr's
  // patch trees, wherever they agree with Bfr: at one piece of each construction
  // (subdivision_pieces.h), or at every piece under Chaikin's rule, where Bfr's refinement
  // can differ from Far's (the pinned KnownBfrChaikinMismatchIsPinned).
  if (options.otherQuadsAsPieces && options.scheme == SubdivisionScheme::Catmark) {
    const Far::TopologyLevel& base = refiner->GetLevel(0);
    impl->pieces = std::make_unique<SubdivisionPieces>(
        [&] { return detail::CreateRefiner(cage, options.scheme); }, options, cage.positions,
        [&](int f) { return !(options.regularFacesAsBezier && RegularInteriorFace(base, f)); });
  }
  // The refiner serves only these steps: the Bfr surfaces keep what they need of it.
  BuildFaceSurfaces(*refiner, cage, options, impl->pieces.get(),
                    cage.creaseMethod == CreaseMethod::Chaikin, impl->faces, impl->patchPoints,
                    impl->info);
  if (impl->info.pieceFaces == 0) impl->pieces.reset();
  NumberPatches(impl->faces, impl->patchFaces);
  CountTopology(refiner->GetLevel(0), cage, static_cast<int>(impl->patchFaces.size()), impl->info);
  ReleaseBfrOfFastFaces(impl->faces, impl->patchPoints);
  for (const FaceRecord& rec : impl->faces) {
    impl->info.bezierFaces += rec.bezier.empty() ? 0 : 1;
    for (const BezierPatch& b : rec.bezier)
      impl->info.memoryBytes += b.Points().capacity() * (sizeof(glm::dvec3) + sizeof(glm::dvec4));
  }
  impl->info.memoryBytes += impl->faces.capacity() * sizeof(FaceRecord) +
                            impl->patchPoints.capacity() * sizeof(double) +
                            impl->patchFaces.capacity() * sizeof(SubdivisionPatchFace) +
                            (impl->pieces ? impl->pieces->MemoryBytes() : 0);
  return std::unique_ptr<SubdivisionSurface>(new SubdivisionSurface(std::move(impl)));
}

int SubdivisionSurface::NumPatches() const {
  return static_cast<int>(impl_->patchFaces.size());
}

PatchDomain SubdivisionSurface::Domain(int patch) const {
  assert(patch >= 0 && patch < NumPatches());
  (void)patch;
  return impl_->domain;
}

// Where a patch is evaluated: its face's Bézier patch (a regular face: [0] whole, [1 + k]
// quadrant k), Far's pieces of its face (quadrant k is (u,v) = its corner + ½(s,t)), or Bfr.
template <class Bezier, class Pieces, class Bfr>
void SubdivisionSurface::Route(int patch, const Bezier& bezier, const Pieces& pieces,
                               const Bfr& bfr) const {
  assert(patch >= 0 && patch < NumPatches());
  const SubdivisionPatchFace pf = impl_->patchFaces[patch];
  const FaceRecord& rec = impl_->faces[pf.face];
  if (!rec.bezier.empty()) {
    bezier(rec.bezier[rec.quadrants ? 1 + pf.subFace : 0]);
  } else if (rec.pieces) {
    const PatchPlace place = PlaceInFace(rec, pf);
    pieces(*impl_->pieces, pf.face, place.origin, place.scale, rec.lengthScale);
  } else {
    bfr(rec, pf.subFace);
  }
}

void SubdivisionSurface::Evaluate(int patch, std::span<const glm::dvec2> uv,
                                  std::span<SurfaceSample> out,
                                  std::span<SecondDerivatives> second) const {
  assert(out.size() == uv.size() && (second.empty() || second.size() == uv.size()));
  Route(
      patch, [&](const BezierPatch& b) { b.Evaluate(uv, out, second); },
      [&](const SubdivisionPieces& p, int face, glm::dvec2 origin, double scale, double length) {
        p.Evaluate(face, uv, origin, scale, length, out, second);
      },
      [&](const FaceRecord& rec, int subFace) {
        for (std::size_t k = 0; k < uv.size(); ++k)
          impl_->EvaluatePoint(rec, subFace, ClampToDomain(uv[k], impl_->domain), out[k],
                               second.empty() ? nullptr : &second[k]);
      });
}

void SubdivisionSurface::EvaluateRows(int patch, std::span<const glm::dvec2> uv, float* rows,
                                      std::size_t stride) const {
  Route(
      patch, [&](const BezierPatch& b) { b.EvaluateRows(uv, rows, stride); },
      [&](const SubdivisionPieces& p, int face, glm::dvec2 origin, double scale, double length) {
        p.EvaluateRows(face, uv, origin, scale, length, rows, stride);
      },
      [&](const FaceRecord&, int) { PatchSet::EvaluateRows(patch, uv, rows, stride); });
}

void SubdivisionSurface::EvaluatePositions(int patch, std::span<const glm::dvec2> uv,
                                           std::span<glm::dvec3> out) const {
  Route(
      patch, [&](const BezierPatch& b) { b.EvaluatePositions(uv, out); },
      [&](const SubdivisionPieces& p, int face, glm::dvec2 origin, double scale, double length) {
        p.EvaluatePositions(face, uv, origin, scale, length, out);
      },
      [&](const FaceRecord&, int) { PatchSet::EvaluatePositions(patch, uv, out); });
}

Bounds3 SubdivisionSurface::PatchBounds(int patch) const {
  assert(patch >= 0 && patch < NumPatches());
  return impl_->faces[impl_->patchFaces[patch].face].bounds;
}

SubdivisionPatchFace SubdivisionSurface::PatchFace(int patch) const {
  assert(patch >= 0 && patch < NumPatches());
  return impl_->patchFaces[patch];
}

int SubdivisionSurface::FacePatch(int face, int subFace) const {
  if (face < 0 || face >= NumFaces()) return -1;
  const FaceRecord& rec = impl_->faces[face];
  if (subFace < 0 || subFace >= rec.numPatches) return -1;
  return rec.firstPatch + subFace;
}

int SubdivisionSurface::NumFaces() const {
  return static_cast<int>(impl_->faces.size());
}

int SubdivisionSurface::NumFacePatches(int face) const {
  assert(face >= 0 && face < NumFaces());
  return impl_->faces[face].numPatches;
}

bool SubdivisionSurface::FaceHasSubFaces(int face) const {
  assert(face >= 0 && face < NumFaces());
  const FaceRecord& rec = impl_->faces[face];
  // Bézier and pieces faces are quads (their Bfr surface is released once they are built).
  return rec.numPatches > 0 && rec.bezier.empty() && !rec.pieces &&
         rec.surface.GetParameterization().HasSubFaces();
}

void SubdivisionSurface::EvaluateFace(int face, std::span<const glm::dvec2> uv,
                                      std::span<SurfaceSample> out,
                                      std::span<SecondDerivatives> second) const {
  assert(face >= 0 && face < NumFaces());
  assert(out.size() == uv.size() && (second.empty() || second.size() == uv.size()));
  const FaceRecord& rec = impl_->faces[face];
  if (!rec.bezier.empty()) {  // a regular quad: its (u,v) is the whole Bézier patch's
    rec.bezier[0].Evaluate(uv, out, second);
    return;
  }
  if (rec.pieces) {
    impl_->pieces->Evaluate(face, uv, glm::dvec2(0.0), 1.0, rec.lengthScale, out, second);
    return;
  }
  for (std::size_t k = 0; k < uv.size(); ++k) {
    SecondDerivatives* d2 = second.empty() ? nullptr : &second[k];
    if (rec.numPatches == 0) {  // a hole: no surface here
      out[k] = SurfaceSample{};
      if (d2 != nullptr) *d2 = SecondDerivatives{};
      continue;
    }
    const Bfr::Parameterization param = rec.surface.GetParameterization();
    if (!param.HasSubFaces()) {
      impl_->EvaluatePoint(rec, kWholeFace, ClampToDomain(uv[k], impl_->domain), out[k], d2);
      continue;
    }
    // Tiled (u,v): pick the sub-face (Bfr clamps the tile), then clamp within it. The tiling
    // width d is where vertex 1.. first wraps to the next row (vertex k sits at (k mod d,
    // k div d)); the coordinate is bounded by it first so Bfr sees nothing far out of domain.
    int width = 1;
    for (double c[2]; width < param.GetFaceSize(); ++width) {
      param.GetVertexCoord(width, c);
      if (c[1] > 0.0) break;
    }
    double tiled[2];
    for (int j = 0; j < 2; ++j)
      tiled[j] = std::isnan(uv[k][j]) ? 0.0 : std::clamp(uv[k][j], 0.0, double(width));
    double sub[2];
    // A coordinate inside the tiling's bounds can still name a tile past the last sub-face
    // (a pentagon tiles 3×2 with 5 sub-faces): Bfr 3.5 then reads past its patch tree and
    // crashes, so such a point goes to the last sub-face, clamped into it like any other.
    const int subFace =
        std::clamp(param.ConvertCoordToNormalizedSubFace(tiled, sub), 0, param.GetFaceSize() - 1);
    const glm::dvec2 st = ClampToDomain(glm::dvec2(sub[0], sub[1]), PatchDomain::Quad);
    impl_->EvaluatePoint(rec, subFace, st, out[k], d2);
    // Back from normalized sub-face to tiled coordinates: d/du = 2 d/ds.
    out[k].dPdu *= 2.0;
    out[k].dPdv *= 2.0;
    if (d2 != nullptr) d2->Rescale(2.0);
  }
}

const SubdivisionInfo& SubdivisionSurface::Info() const {
  return impl_->info;
}
const SubdivisionOptions& SubdivisionSurface::Options() const {
  return impl_->options;
}
const ObjCage& SubdivisionSurface::Cage() const {
  return impl_->cage;
}

bool RefineCage(const SubdivisionSurface& surface, int levels, RefinedCage* out,
                std::string* error) {
  const ObjCage& cage = surface.Cage();
  const SubdivisionScheme scheme = surface.Options().scheme;
  const std::string name = cage.name.empty() ? std::string("<cage>") : cage.name;
  auto fail = [&](const std::string& what) {
    *error = name + ": " + what;
    return false;
  };
  if (levels < 0 || levels > kMaxRefineLevel)
    return fail("refinement level " + std::to_string(levels) + " is out of range, expected 0.." +
                std::to_string(kMaxRefineLevel));
  if (scheme == SubdivisionScheme::Bilinear)
    return fail(
        "the refined-cage study needs a smooth scheme (catmark or loop): the bilinear limit "
        "surface is the cage's own facets, with no normal at a vertex");
  const bool allQuads =
      std::all_of(cage.faceSizes.begin(), cage.faceSizes.end(), [](int n) { return n == 4; });
  if (scheme == SubdivisionScheme::Catmark && levels == 0 && !allQuads)
    return fail(
        "refinement level 0 of a Catmull-Clark cage with non-quad faces has no exact limit "
        "(Far's limit masks assume quads); refine at least once");

  // Face count of level k, before refining: Catmull-Clark turns an N-gon into N quads, then
  // every level multiplies by 4; Loop multiplies by 4 from the start.
  const auto baseFaces = static_cast<std::int64_t>(cage.NumFaces());
  std::int64_t faces = scheme == SubdivisionScheme::Catmark && levels > 0
                           ? static_cast<std::int64_t>(cage.faceIndices.size())
                           : baseFaces;
  for (int k = scheme == SubdivisionScheme::Catmark ? 1 : 0; k < levels; ++k) faces *= 4;
  if (faces > kMaxRefinedFaces)
    return fail("refinement level " + std::to_string(levels) + " would make " +
                std::to_string(faces) + " faces, above the limit of " +
                std::to_string(kMaxRefinedFaces) + " (faces x4 per level)");

  std::unique_ptr<Far::TopologyRefiner> refiner = detail::CreateRefiner(cage, scheme);
  if (!refiner) return fail("OpenSubdiv rejected the mesh topology");
  if (levels > 0) {
    // Full topology in the last level: Limit needs every vertex's edges and faces.
    Far::TopologyRefiner::UniformOptions uniform(levels);
    uniform.fullTopologyInLastLevel = true;
    refiner->RefineUniform(uniform);
  }

  // Positions level by level (Far's tutorial 1 layout: all levels in one buffer).
  std::vector<FarPoint> points(static_cast<std::size_t>(refiner->GetNumVerticesTotal()));
  for (int v = 0; v < cage.NumVertices(); ++v)
    points[v] = {{cage.positions[v].x, cage.positions[v].y, cage.positions[v].z}};
  Far::PrimvarRefinerReal<double> primvar(*refiner);
  FarPoint* src = points.data();
  for (int level = 1; level <= levels; ++level) {
    FarPoint* dst = src + refiner->GetLevel(level - 1).GetNumVertices();
    primvar.Interpolate(level, src, dst);
    src = dst;
  }

  const Far::TopologyLevel& last = refiner->GetLevel(levels);
  const int numVertices = last.GetNumVertices();
  RefinedCage cageOut;
  cageOut.refineLevel = levels;
  cageOut.positions.resize(numVertices);
  for (int v = 0; v < numVertices; ++v) cageOut.positions[v] = src[v].Vec();

  // Exact limit point and tangents of every vertex: Far's closed-form limit masks.
  std::vector<FarPoint> limit(numVertices), tan1(numVertices), tan2(numVertices);
  primvar.Limit(src, limit, tan1, tan2);
  cageOut.limitPositions.resize(numVertices);
  cageOut.limitNormals.assign(numVertices, glm::dvec3(0.0));
  cageOut.vertexClasses.assign(numVertices, CageVertexClass::Regular);

  // Faces and their triangles (holes have none).
  for (int f = 0; f < last.GetNumFaces(); ++f) {
    const Far::ConstIndexArray fv = last.GetFaceVertices(f);
    const bool hole = last.IsFaceHole(f);
    cageOut.faceSizes.push_back(fv.size());
    cageOut.faceHoles.push_back(hole);
    for (int k = 0; k < fv.size(); ++k) cageOut.faceIndices.push_back(fv[k]);
    if (hole) continue;
    for (int k = 1; k + 1 < fv.size(); ++k)
      cageOut.triangles.push_back({static_cast<std::uint32_t>(fv[0]),
                                   static_cast<std::uint32_t>(fv[k]),
                                   static_cast<std::uint32_t>(fv[k + 1])});
  }

  // Vertex classes. The limit at a vertex depends on the sharpness of the vertex and of its
  // incident edges only, so those decide Sharp.
  const bool noBoundaryLimit = cage.boundary == BoundaryInterpolation::None;
  for (int v = 0; v < numVertices; ++v) {
    const Far::ConstIndexArray vf = last.GetVertexFaces(v);
    int holes = 0;
    for (int k = 0; k < vf.size(); ++k) holes += last.IsFaceHole(vf[k]) ? 1 : 0;
    bool sharp = last.GetVertexSharpness(v) > 0.0f;
    const Far::ConstIndexArray ve = last.GetVertexEdges(v);
    for (int k = 0; k < ve.size(); ++k)
      sharp = sharp || (last.GetEdgeSharpness(ve[k]) > 0.0f && !last.IsEdgeBoundary(ve[k]));
    CageVertexClass& c = cageOut.vertexClasses[v];
    const bool boundary = last.IsVertexBoundary(v) || holes > 0;
    if (vf.empty() || holes == vf.size() || (boundary && noBoundaryLimit))
      c = CageVertexClass::NoLimit;
    else if (boundary)
      c = CageVertexClass::Boundary;
    else if (sharp)
      c = CageVertexClass::Sharp;
    else if (!last.IsVertexValenceRegular(v))
      c = CageVertexClass::Extraordinary;
    else
      c = CageVertexClass::Regular;

    // Limit normal = normalize(Tan1 × Tan2); Far orders the tangents so that this agrees with
    // the faces' counter-clockwise orientation (checked against Bfr's dPdu × dPdv in
    // tests/refined_cage_study_test.cpp).
    cageOut.limitPositions[v] = limit[v].Vec();
    const glm::dvec3 n = glm::cross(tan1[v].Vec(), tan2[v].Vec());
    const double length = glm::length(n);
    if (c != CageVertexClass::NoLimit && length > 0.0 && std::isfinite(length))
      cageOut.limitNormals[v] = n / length;
    else
      c = CageVertexClass::NoLimit;
  }
  *out = std::move(cageOut);
  return true;
}

}  // namespace patchlight
