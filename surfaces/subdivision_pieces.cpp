#include "surfaces/subdivision_pieces.h"

#include "surfaces/bezier_kernels.h"
#include "surfaces/normal.h"

#include <opensubdiv/far/patchDescriptor.h>
#include <opensubdiv/far/patchParam.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/ptexIndices.h>

#include <tbb/parallel_for.h>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

namespace patchlight {
namespace {

namespace Far = OpenSubdiv::Far;

// Points of a Gregory-basis patch (Far::PatchDescriptor::GREGORY_BASIS).
constexpr int kGregoryPoints = 20;

// Quads per refiner (SubdivisionPieces' constructor). Batches cost unequal time (faces along
// semi-sharp creases refine to depth 6), so on two cores 128 left one core idle for about a
// fifth of the car's pieces; 32 balance better and refine less around each batch: the car's
// render 3.3% and 3.5% less wall (2.4% and 1.1% less CPU; 21 and 15 interleaved runs), peak
// 95 -> 85 MB. 16 is slower again: each batch builds a refiner of the whole cage.
constexpr std::size_t kFacesPerBatch = 32;

// Regular pieces down to this depth become Bézier patches for the vector kernels; deeper ones
// (the strips along semi-sharp creases, ~97% of the car's pieces over ~3% of its area) are
// evaluated one point at a time from the shared refined points, which keeps ~1 KB of Bézier
// net per piece off the memory bill (123,000 pieces on the car).
constexpr int kMaxBezierDepth = 3;

// The uniform cubic B-spline basis at t and its first and second derivatives (Far's
// EvalBSplineCurve).
void BSplineBasis(double t, double w[4], double d[4], double dd[4]) {
  const double t2 = t * t, t3 = t2 * t, s = 1.0 - t;
  w[0] = s * s * s / 6.0;
  w[1] = (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0;
  w[2] = (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0;
  w[3] = t3 / 6.0;
  d[0] = -0.5 * s * s;
  d[1] = 1.5 * t2 - 2.0 * t;
  d[2] = -1.5 * t2 + t + 0.5;
  d[3] = 0.5 * t2;
  dd[0] = s;
  dd[1] = 3.0 * t - 2.0;
  dd[2] = 1.0 - 3.0 * t;
  dd[3] = t;
}

// A regular piece's 16 B-spline points (4×4 row-major, u along a row, the piece at [1..2]²)
// → its bicubic Bézier net. First the phantom rows and columns of a boundary mask: Far's
// regular basis folds the weight of each phantom point onto its two inner neighbours
// (w[inner] −= w, w[edge] += 2w), which is evaluating with the phantom point 2·edge − inner;
// bit 0 is the row v = 0, bit 1 the column u = 1, bit 2 the row v = 1, bit 3 the column u = 0.
// Linear extrapolation in u and in v commute, so corners come out the same in either order.
// Then bez = M·G·Mᵀ with M the uniform cubic B-spline → Bézier matrix.
void ExtrapolatePhantomPoints(std::array<glm::dvec3, 16>& g, int boundary) {
  auto at = [&](int i, int j) -> glm::dvec3& { return g[4 * i + j]; };
  if (boundary & 1)
    for (int j = 0; j < 4; ++j) at(0, j) = 2.0 * at(1, j) - at(2, j);
  if (boundary & 4)
    for (int j = 0; j < 4; ++j) at(3, j) = 2.0 * at(2, j) - at(1, j);
  if (boundary & 8)
    for (int i = 0; i < 4; ++i) at(i, 0) = 2.0 * at(i, 1) - at(i, 2);
  if (boundary & 2)
    for (int i = 0; i < 4; ++i) at(i, 3) = 2.0 * at(i, 2) - at(i, 1);
}

void BSplinePieceAsBezier(std::array<glm::dvec3, 16> g, int boundary, glm::dvec3* bez) {
  ExtrapolatePhantomPoints(g, boundary);
  auto at = [&](int i, int j) -> glm::dvec3& { return g[4 * i + j]; };
  static constexpr double m[4][4] = {{1 / 6.0, 4 / 6.0, 1 / 6.0, 0},
                                     {0, 4 / 6.0, 2 / 6.0, 0},
                                     {0, 2 / 6.0, 4 / 6.0, 0},
                                     {0, 1 / 6.0, 4 / 6.0, 1 / 6.0}};
  // Along u within each row (h = G·Mᵀ), then along v (bez = M·h): 128 products, not 256.
  glm::dvec3 h[16];
  for (int a = 0; a < 4; ++a)
    for (int j = 0; j < 4; ++j)
      h[4 * a + j] =
          m[j][0] * at(a, 0) + m[j][1] * at(a, 1) + m[j][2] * at(a, 2) + m[j][3] * at(a, 3);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      bez[4 * i + j] =
          m[i][0] * h[j] + m[i][1] * h[4 + j] + m[i][2] * h[8 + j] + m[i][3] * h[12 + j];
}

std::vector<glm::dvec3> BSplinePieceAsBezier(const std::array<glm::dvec3, 16>& g, int boundary) {
  std::vector<glm::dvec3> bez(16);
  BSplinePieceAsBezier(g, boundary, bez.data());
  return bez;
}

glm::dvec2 ClampUnit(glm::dvec2 st) {
  for (int k = 0; k < 2; ++k) st[k] = std::isnan(st[k]) ? 0.0 : std::clamp(st[k], 0.0, 1.0);
  return st;
}

}  // namespace

SubdivisionPieces::SubdivisionPieces(const RefinerFactory& makeRefiner,
                                     const SubdivisionOptions& options,
                                     std::span<const glm::dvec3> positions,
                                     const std::function<bool(int)>& wanted) {
  // Base faces by ptex face: a quad has one ptex face; an N-gon's sub-faces stay Bfr's.
  std::vector<int> quads;
  {
    const std::unique_ptr<Far::TopologyRefiner> refiner = makeRefiner();
    const Far::TopologyLevel& base = refiner->GetLevel(0);
    const int numFaces = base.GetNumFaces();
    const Far::PtexIndices ptex(*refiner);
    facePtex_.assign(numFaces, -1);
    facePart_.assign(numFaces, -1);
    facePieces_.assign(numFaces, {});
    for (int f = 0; f < numFaces; ++f) {
      if (base.GetFaceVertices(f).size() != 4 || base.IsFaceHole(f) || !wanted(f)) continue;
      facePtex_[f] = ptex.GetFaceId(f);
      quads.push_back(f);
    }
  }
  // The faces in batches, each refined by its own refiner: a refiner of the whole car at
  // level 6 would hold ~60 MB while the pieces are built; a batch's, a tenth of that. The
  // batches are independent (each writes its own part and its own faces' entries) and built in
  // parallel: on 2 cores the car's whole render takes ~14% less wall time, and its peak memory
  // grows by ~8 MB (105 → 113 MB; the worker threads' malloc arenas keep their batches'
  // transient refiners).
  const int numParts = static_cast<int>((quads.size() + kFacesPerBatch - 1) / kFacesPerBatch);
  parts_.resize(numParts);
  std::vector<char> unsupported(facePtex_.size(), 0);
  tbb::parallel_for(0, numParts, [&](int index) {
    const std::size_t first = std::size_t(index) * kFacesPerBatch;
    const std::size_t count = std::min<std::size_t>(kFacesPerBatch, quads.size() - first);
    const std::unique_ptr<Far::TopologyRefiner> refiner = makeRefiner();
    BuildPart(*refiner, index, std::span(quads).subspan(first, count), options, positions,
              unsupported);
  });
  for (int f = 0; f < static_cast<int>(facePtex_.size()); ++f)
    if (facePtex_[f] >= 0 && (unsupported[f] || facePieces_[f].empty())) Drop(f);
}

void SubdivisionPieces::BuildPart(Far::TopologyRefiner& refiner, int partIndex,
                                  std::span<const int> faces, const SubdivisionOptions& options,
                                  std::span<const glm::dvec3> positions,
                                  std::vector<char>& unsupported) {
  const Far::ConstIndexArray selected(faces.data(), static_cast<int>(faces.size()));
  // Bfr's PatchTreeBuilder: the sharp level is the isolation level, the smooth one (never
  // deeper) the secondary level; infinitely sharp patches, no single-crease patches.
  const int sharp = options.approxLevelSharp;
  const int smooth = std::min(options.approxLevelSmooth, sharp);
  Far::TopologyRefiner::AdaptiveOptions adaptive(sharp);
  adaptive.SetSecondaryLevel(smooth);
  adaptive.useInfSharpPatch = true;
  adaptive.useSingleCreasePatch = false;
  adaptive.considerFVarChannels = false;
  refiner.RefineAdaptive(adaptive, selected);

  // Bfr's Far::PatchBuilder options: regular B-spline patches, Gregory irregular ones, no
  // sharp patches approximating smooth corners; double precision.
  Far::PatchTableFactory::Options patchOptions(sharp);
  patchOptions.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
  patchOptions.SetPatchPrecision<double>();
  patchOptions.useInfSharpPatch = true;
  patchOptions.useSingleCreasePatch = false;
  patchOptions.generateLegacySharpCornerPatches = false;
  patchOptions.shareEndCapPatchPoints = false;
  patchOptions.generateVaryingTables = false;
  patchOptions.generateVaryingLocalPoints = false;
  Part& part = parts_[partIndex];
  part.table.reset(Far::PatchTableFactory::Create(refiner, patchOptions, selected));
  part.map = std::make_unique<Far::PatchMap>(*part.table);
  const Far::PatchTable& table = *part.table;

  // Every level's points, then the Gregory patches' local points (Far's tutorial layout).
  const int numRefined = refiner.GetNumVerticesTotal();
  std::vector<FarPoint> points(static_cast<std::size_t>(numRefined) + table.GetNumLocalPoints());
  for (std::size_t v = 0; v < positions.size(); ++v)
    points[v] = {{positions[v].x, positions[v].y, positions[v].z}};
  Far::PrimvarRefinerReal<double> primvar(refiner);
  FarPoint* src = points.data();
  for (int level = 1; level < refiner.GetNumLevels(); ++level) {
    FarPoint* dst = src + refiner.GetLevel(level - 1).GetNumVertices();
    primvar.Interpolate(level, src, dst);
    src = dst;
  }
  // Not PatchTable::ComputeLocalPointValues: in OpenSubdiv 3.5 it reads the stencil table as
  // float whatever its precision (here double), which gives garbage points.
  if (table.GetNumLocalPoints() > 0)
    table.GetLocalPointStencilTable<double>()->UpdateValues(points.data(),
                                                            points.data() + numRefined);

  std::vector<int> ptexFace(Far::PtexIndices(refiner).GetNumFaces(), -1);
  for (int f : faces) ptexFace[facePtex_[f]] = f;
  std::vector<double> area(facePtex_.size(), 0.0);  // of each face's pieces (4^−depth each)
  part.pieces.resize(table.GetNumPatchesTotal());
  std::vector<bool> deepPoint;  // refined points a deep regular piece reads
  for (int a = 0, index = 0; a < table.GetNumPatchArrays(); ++a) {
    const Far::PatchDescriptor::Type type = table.GetPatchArrayDescriptor(a).GetType();
    for (int p = 0; p < table.GetNumPatches(a); ++p, ++index) {
      const Far::PatchParam param = table.GetPatchParam(a, p);
      const int f = ptexFace[param.GetFaceId()];
      if (f < 0) continue;
      facePart_[f] = partIndex;
      facePieces_[f].push_back(index);
      area[f] += double(param.GetParamFraction()) * param.GetParamFraction();
      const Far::ConstIndexArray cvs = table.GetPatchVertices(a, p);
      Piece& piece = part.pieces[index];
      if (type == Far::PatchDescriptor::REGULAR && cvs.size() == 16 &&
          param.GetDepth() > kMaxBezierDepth) {
        piece.bspline = true;
        piece.boundary = static_cast<std::uint8_t>(param.GetBoundary());
        deepPoint.resize(numRefined, false);
        for (int k = 0; k < 16; ++k)
          if (cvs[k] >= 0) deepPoint[cvs[k]] = true;
      } else if (type == Far::PatchDescriptor::REGULAR && cvs.size() == 16) {
        std::array<glm::dvec3, 16> g;
        for (int k = 0; k < 16; ++k)
          g[k] = cvs[k] >= 0 ? points[cvs[k]].Vec() : glm::dvec3(0.0);  // phantom: replaced
        piece.bezier = static_cast<int>(part.bezier.size());
        part.bezier.emplace_back(3, 3, BSplinePieceAsBezier(g, param.GetBoundary()));
      } else if (type == Far::PatchDescriptor::GREGORY_BASIS && cvs.size() == kGregoryPoints) {
        piece.gregory = static_cast<int>(part.gregoryPoints.size() / kGregoryPoints);
        for (int k = 0; k < kGregoryPoints; ++k) part.gregoryPoints.push_back(points[cvs[k]].Vec());
      } else {
        unsupported[f] = 1;  // any other patch type: Bfr evaluates the face
      }
    }
  }
  // Evaluate finds every point of a covered face in one of its pieces: they must tile it
  // (areas are sums of powers of 4 below 2^53: exact).
  for (int f : faces)
    if (area[f] != 1.0) unsupported[f] = 1;
  // The deep regular pieces read refined points (not local points): only those are kept,
  // packed, with each refined point's index among them.
  if (!deepPoint.empty()) {
    part.deepIndex.assign(numRefined, -1);
    for (int v = 0; v < numRefined; ++v) {
      if (!deepPoint[v]) continue;
      part.deepIndex[v] = static_cast<int>(part.deepPoints.size());
      part.deepPoints.push_back(points[v].Vec());
    }
    part.deepPoints.shrink_to_fit();
  }
  // Grown piece by piece: the spare capacity would stay for the surface's lifetime.
  part.bezier.shrink_to_fit();
  part.gregoryPoints.shrink_to_fit();
  for (int f : faces) facePieces_[f].shrink_to_fit();
}

SubdivisionPieces::~SubdivisionPieces() = default;

bool SubdivisionPieces::Covers(int face) const {
  return face >= 0 && face < static_cast<int>(facePtex_.size()) && facePtex_[face] >= 0;
}

void SubdivisionPieces::Drop(int face) {
  facePtex_[face] = -1;
  facePart_[face] = -1;
  std::vector<int>().swap(facePieces_[face]);
}

int SubdivisionPieces::NumBezierPieces(int face) const {
  return static_cast<int>(
      std::count_if(facePieces_[face].begin(), facePieces_[face].end(),
                    [&](int p) { return parts_[facePart_[face]].pieces[p].bezier >= 0; }));
}

int SubdivisionPieces::NumBSplinePieces(int face) const {
  return static_cast<int>(
      std::count_if(facePieces_[face].begin(), facePieces_[face].end(),
                    [&](int p) { return parts_[facePart_[face]].pieces[p].bspline; }));
}

int SubdivisionPieces::NumGregoryPieces(int face) const {
  return static_cast<int>(
      std::count_if(facePieces_[face].begin(), facePieces_[face].end(),
                    [&](int p) { return parts_[facePart_[face]].pieces[p].gregory >= 0; }));
}

std::vector<glm::dvec2> SubdivisionPieces::CheckPoints(int face, bool everyPiece) const {
  std::vector<glm::dvec2> uv;
  const Part& part = parts_[facePart_[face]];
  // A regular piece's construction depends on its depth (the derivative scale) and boundary
  // mask (the phantom points) only: one piece of each (kind, depth, mask) in the face.
  std::array<bool, 2 * 16 * 16> seen{};
  for (int p : facePieces_[face]) {
    const Piece& piece = part.pieces[p];
    const Far::PatchParam param = part.table->GetPatchParamTable()[p];
    if (!everyPiece && piece.gregory < 0) {
      const std::size_t key =
          (piece.bspline ? 256u : 0u) + 16u * (param.GetDepth() & 15) + (param.GetBoundary() & 15);
      if (seen[key]) continue;
      seen[key] = true;
    }
    double u = 0.3, v = 0.6;  // off the piece's diagonals and midlines
    param.Unnormalize(u, v);
    uv.emplace_back(u, v);
  }
  return uv;
}

// Both sides evaluate the same polynomial and Gregory pieces from the same refined points, so
// a correct construction differs by rounding only (measured up to ~1e-13 of the size on the
// car, derivatives of pieces 2^6 times smaller than the face included); a piece built
// differently from Bfr's misses by far more than the bound.
bool SubdivisionPieces::AgreesWithBfr(int face, const OpenSubdiv::Bfr::Surface<double>& surface,
                                      const double* points, double lengthScale,
                                      bool everyPiece) const {
  const std::vector<glm::dvec2> uv = CheckPoints(face, everyPiece);
  std::vector<SurfaceSample> s(uv.size());
  Evaluate(face, uv, glm::dvec2(0.0), 1.0, lengthScale, s, {});
  const OpenSubdiv::Bfr::Surface<double>::PointDescriptor desc(3);
  const double tolerance = 1e-9 * lengthScale;
  for (std::size_t k = 0; k < uv.size(); ++k) {
    const double at[2] = {uv[k].x, uv[k].y};
    double P[3], Du[3], Dv[3];
    surface.Evaluate(at, points, desc, P, Du, Dv);
    if (!(glm::length(s[k].P - glm::dvec3(P[0], P[1], P[2])) <= tolerance &&
          glm::length(s[k].dPdu - glm::dvec3(Du[0], Du[1], Du[2])) <= tolerance &&
          glm::length(s[k].dPdv - glm::dvec3(Dv[0], Dv[1], Dv[2])) <= tolerance))
      return false;
  }
  return true;
}

void SubdivisionPieces::EvaluateGregory(const Part& part,
                                        const Far::PatchTable::PatchHandle& handle, int gregory,
                                        glm::dvec2 uv, glm::dvec2 st, double scale,
                                        double lengthScale, SurfaceSample& out,
                                        SecondDerivatives* second) const {
  // Far's basis normalizes (u,v) into the piece and scales derivatives to the face's (u,v).
  double w[kGregoryPoints], wu[kGregoryPoints], wv[kGregoryPoints];
  double wuu[kGregoryPoints], wuv[kGregoryPoints], wvv[kGregoryPoints];
  const glm::dvec3* cv = part.gregoryPoints.data() + std::size_t(gregory) * kGregoryPoints;
  part.table->EvaluateBasis(handle, uv.x, uv.y, w, wu, wv);
  out.P = out.dPdu = out.dPdv = glm::dvec3(0.0);
  for (int k = 0; k < kGregoryPoints; ++k) {
    out.P += w[k] * cv[k];
    out.dPdu += wu[k] * cv[k];
    out.dPdv += wv[k] * cv[k];
  }
  out.dPdu *= scale;
  out.dPdv *= scale;
  SecondDerivatives d2;
  if (second != nullptr || IsDegenerate(out.dPdu, out.dPdv, lengthScale)) {
    part.table->EvaluateBasis(handle, uv.x, uv.y, w, wu, wv, wuu, wuv, wvv);
    for (int k = 0; k < kGregoryPoints; ++k) {
      d2.d2Pduu += wuu[k] * cv[k];
      d2.d2Pduv += wuv[k] * cv[k];
      d2.d2Pdvv += wvv[k] * cv[k];
    }
    d2.Rescale(scale);
    if (second != nullptr) *second = d2;
  }
  ComputeNormal(st, PatchDomain::Quad, out, d2, lengthScale);
}

std::array<glm::dvec3, 16> SubdivisionPieces::DeepPieceCvs(
    const Part& part, const Far::PatchTable::PatchHandle& handle) {
  const Far::ConstIndexArray cvs = part.table->GetPatchVertices(handle);
  std::array<glm::dvec3, 16> g;
  for (int k = 0; k < 16; ++k)
    g[k] = cvs[k] >= 0 ? part.deepPoints[part.deepIndex[cvs[k]]] : glm::dvec3(0.0);
  return g;
}

void SubdivisionPieces::EvaluateBSpline(const Part& part,
                                        const Far::PatchTable::PatchHandle& handle, int boundary,
                                        glm::dvec2 uv, glm::dvec2 st, double scale,
                                        double lengthScale, SurfaceSample& out,
                                        SecondDerivatives* second) const {
  std::array<glm::dvec3, 16> g = DeepPieceCvs(part, handle);
  ExtrapolatePhantomPoints(g, boundary);
  const Far::PatchParam param = part.table->GetPatchParam(handle);
  double s = uv.x, t = uv.y;
  param.Normalize(s, t);
  const double d1 = scale / param.GetParamFraction();
  double wu[4], du[4], ddu[4], wv[4], dv[4], ddv[4];
  BSplineBasis(s, wu, du, ddu);
  BSplineBasis(t, wv, dv, ddv);
  // Rows first (u along a row), then across them.
  glm::dvec3 row[4], rowU[4];
  for (int i = 0; i < 4; ++i) {
    row[i] = wu[0] * g[4 * i] + wu[1] * g[4 * i + 1] + wu[2] * g[4 * i + 2] + wu[3] * g[4 * i + 3];
    rowU[i] = du[0] * g[4 * i] + du[1] * g[4 * i + 1] + du[2] * g[4 * i + 2] + du[3] * g[4 * i + 3];
  }
  out.P = wv[0] * row[0] + wv[1] * row[1] + wv[2] * row[2] + wv[3] * row[3];
  out.dPdu = d1 * (wv[0] * rowU[0] + wv[1] * rowU[1] + wv[2] * rowU[2] + wv[3] * rowU[3]);
  out.dPdv = d1 * (dv[0] * row[0] + dv[1] * row[1] + dv[2] * row[2] + dv[3] * row[3]);
  // Second derivatives only when asked for or when the normal rule needs them.
  SecondDerivatives d2;
  if (second != nullptr || IsDegenerate(out.dPdu, out.dPdv, lengthScale)) {
    for (int i = 0; i < 4; ++i) {
      const glm::dvec3 rowUU =
          ddu[0] * g[4 * i] + ddu[1] * g[4 * i + 1] + ddu[2] * g[4 * i + 2] + ddu[3] * g[4 * i + 3];
      d2.d2Pduu += wv[i] * rowUU;
      d2.d2Pduv += dv[i] * rowU[i];
      d2.d2Pdvv += ddv[i] * row[i];
    }
    d2.Rescale(d1);
    if (second != nullptr) *second = d2;
  }
  ComputeNormal(st, PatchDomain::Quad, out, d2, lengthScale);
}

void SubdivisionPieces::EvaluateSingle(const Part& part, const Far::PatchTable::PatchHandle& handle,
                                       const Piece& piece, glm::dvec2 uv, glm::dvec2 st,
                                       double scale, double lengthScale, SurfaceSample& out,
                                       SecondDerivatives* second) const {
  if (piece.gregory >= 0)
    EvaluateGregory(part, handle, piece.gregory, uv, st, scale, lengthScale, out, second);
  else
    EvaluateBSpline(part, handle, piece.boundary, uv, st, scale, lengthScale, out, second);
}

// The piece of each point, remembered from the point before: a batch of samples mostly lies
// in one piece. The test is FindPatch's own: its quadtree sends a coordinate equal to a median
// to the upper half, so a piece holds [lo, hi) in u and v, and hi = 1 holds 1 too. Every bound
// is a dyadic fraction and FindPatch's subtractions of medians are exact, so the answer is the
// quadtree's in every case.
class SubdivisionPieces::PieceFinder {
 public:
  PieceFinder(const Part& part, int ptexFace) : part_(part), ptexFace_(ptexFace) {}
  const Far::PatchTable::PatchHandle* Find(glm::dvec2 uv) {
    if (!Holds(uv)) {
      last_ = part_.map->FindPatch(ptexFace_, uv.x, uv.y);
      assert(last_ != nullptr);  // the pieces of a covered face tile it (checked when built)
      const Far::PatchParam param = part_.table->GetPatchParam(*last_);
      const double fraction = param.GetParamFraction();
      lo_ = glm::dvec2(param.GetU(), param.GetV()) * fraction;
      hi_ = lo_ + fraction;
    }
    return last_;
  }
  /// True when the piece Find returned last holds uv as well.
  bool Holds(glm::dvec2 uv) const {
    return last_ != nullptr && Inside(uv.x, lo_.x, hi_.x) && Inside(uv.y, lo_.y, hi_.y);
  }

 private:
  static bool Inside(double x, double lo, double hi) { return x >= lo && (x < hi || hi == 1.0); }
  const Part& part_;
  const int ptexFace_;
  const Far::PatchTable::PatchHandle* last_ = nullptr;
  glm::dvec2 lo_{0.0}, hi_{0.0};
};

template <class Single, class Run, class DeepRun>
void SubdivisionPieces::VisitPieces(int face, std::span<const glm::dvec2> st, glm::dvec2 origin,
                                    double scale, const Single& single, const Run& run,
                                    const DeepRun& deepRun) const {
  assert(Covers(face));
  const Part& part = parts_[facePart_[face]];
  PieceFinder finder(part, facePtex_[face]);
  const std::size_t n = st.size();
  if (n == 0) return;
  // The face's (u,v) of every point, and their bounding box.
  thread_local std::vector<glm::dvec2> faceUv;
  faceUv.resize(n);
  glm::dvec2 lo(1.0), hi(0.0);
  for (std::size_t k = 0; k < n; ++k) {
    faceUv[k] = ClampUnit(origin + scale * ClampUnit(st[k]));
    lo = glm::min(lo, faceUv[k]);
    hi = glm::max(hi, faceUv[k]);
  }
  // Points [k0, k1) of Bézier piece h at the piece's own (s,t): the face's (u,v) normalized
  // into it, exactly (powers of two), and d/dst = scale·2^depth·d/dpiece.
  const auto bezierRun = [&](const Far::PatchTable::PatchHandle& h, std::size_t k0,
                             std::size_t k1) {
    const Far::PatchParam param = part.table->GetPatchParam(h);
    for (std::size_t k = k0; k < k1; ++k) param.Normalize(faceUv[k].x, faceUv[k].y);
    run(part.bezier[part.pieces[h.patchIndex].bezier], std::span(faceUv).subspan(k0, k1 - k0), k0,
        scale / param.GetParamFraction());
  };
  // A piece holds the box (pieces are boxes), so every point: most batches, one Bézier piece.
  const Far::PatchTable::PatchHandle* first = finder.Find(lo);
  if (finder.Holds(hi) && part.pieces[first->patchIndex].bezier >= 0) {
    bezierRun(*first, 0, n);
    return;
  }
  // Else run by run: the points in order, a run ending where a point leaves the piece of the
  // run's first point (samples come pixel by pixel, so runs are a pixel's samples or more).
  for (std::size_t k0 = 0; k0 < n;) {
    const Far::PatchTable::PatchHandle* h = finder.Find(faceUv[k0]);
    std::size_t k1 = k0 + 1;
    while (k1 < n && finder.Holds(faceUv[k1])) ++k1;
    const Piece& piece = part.pieces[h->patchIndex];
    const auto singles = [&] {
      for (std::size_t k = k0; k < k1; ++k) single(k, part, *h, piece, faceUv[k], ClampUnit(st[k]));
    };
    if (piece.bezier >= 0) {
      bezierRun(*h, k0, k1);
    } else if constexpr (!std::is_same_v<DeepRun, std::nullptr_t>) {
      if (piece.bspline)
        deepRun(part, *h, piece, std::span(faceUv).subspan(k0, k1 - k0), k0);
      else
        singles();
    } else {
      singles();
    }
    k0 = k1;
  }
}

void SubdivisionPieces::Evaluate(int face, std::span<const glm::dvec2> st, glm::dvec2 origin,
                                 double scale, double lengthScale, std::span<SurfaceSample> out,
                                 std::span<SecondDerivatives> second) const {
  assert(out.size() == st.size() && (second.empty() || second.size() == st.size()));
  const auto single = [&](std::size_t k, const Part& part, const Far::PatchTable::PatchHandle& h,
                          const Piece& piece, glm::dvec2 uv, glm::dvec2 s) {
    EvaluateSingle(part, h, piece, uv, s, scale, lengthScale, out[k],
                   second.empty() ? nullptr : &second[k]);
  };
  const auto run = [&](const BezierPatch& bezier, std::span<const glm::dvec2> uv, std::size_t k0,
                       double d1) {
    const std::span<SurfaceSample> o = out.subspan(k0, uv.size());
    const std::span<SecondDerivatives> o2 = second.empty() ? second : second.subspan(k0, uv.size());
    bezier.Evaluate(uv, o, o2);
    for (SurfaceSample& x : o) x.dPdu *= d1, x.dPdv *= d1;
    for (SecondDerivatives& d2 : o2) d2.Rescale(d1);
  };
  VisitPieces(face, st, origin, scale, single, run);
}

void SubdivisionPieces::EvaluateRows(int face, std::span<const glm::dvec2> st, glm::dvec2 origin,
                                     double scale, double lengthScale, float* rows,
                                     std::size_t stride) const {
  const auto single = [&](std::size_t k, const Part& part, const Far::PatchTable::PatchHandle& h,
                          const Piece& piece, glm::dvec2 uv, glm::dvec2 s) {
    SurfaceSample o;
    EvaluateSingle(part, h, piece, uv, s, scale, lengthScale, o, nullptr);
    WriteSampleRows(o, rows + k, stride);
  };
  // P, N and normalDefined do not depend on the scale of the derivatives.
  const auto run = [&](const BezierPatch& bezier, std::span<const glm::dvec2> uv, std::size_t k0,
                       double) { bezier.EvaluateRows(uv, rows + k0, stride); };
  // A run of points in a deep piece: its Bézier net, made for the run on the stack, through the
  // shading rows' kernels (surfaces/bezier_kernels.h); the points they hand back, one by one
  // through the piece's own basis and its limit-normal rule. The degeneracy rule's length
  // scale is the face's, in the piece's parameters (d/dst = d1·d/ds).
  const auto deepRun = [&](const Part& part, const Far::PatchTable::PatchHandle& h,
                           const Piece& piece, std::span<const glm::dvec2> faceUv, std::size_t k0) {
    glm::dvec3 bez[16];
    BSplinePieceAsBezier(DeepPieceCvs(part, h), piece.boundary, bez);
    glm::dvec4 hom[16];
    for (int k = 0; k < 16; ++k) hom[k] = glm::dvec4(bez[k], 1.0);
    const Far::PatchParam param = part.table->GetPatchParam(h);
    const double d1 = scale / param.GetParamFraction();
    const detail::BezierNetView net{.hom = hom, .lengthScales = glm::dvec2(lengthScale / d1)};
    constexpr std::size_t kChunk = detail::kBezierKernelMaxBatch;
    glm::dvec2 pieceUv[kChunk];
    std::uint32_t redo[kChunk];
    for (std::size_t first = 0; first < faceUv.size(); first += kChunk) {
      const std::size_t n = std::min(kChunk, faceUv.size() - first);
      for (std::size_t k = 0; k < n; ++k) {
        pieceUv[k] = faceUv[first + k];
        param.Normalize(pieceUv[k].x, pieceUv[k].y);
      }
      const std::size_t left =
          detail::EvaluateBezierShadingRows(net, pieceUv, n, rows + k0 + first, stride, redo);
      for (std::size_t r = 0; r < left; ++r) {
        const std::size_t k = k0 + first + redo[r];
        single(k, part, h, piece, faceUv[first + redo[r]], ClampUnit(st[k]));
      }
    }
  };
  VisitPieces(face, st, origin, scale, single, run, deepRun);
}

void SubdivisionPieces::EvaluatePositions(int face, std::span<const glm::dvec2> st,
                                          glm::dvec2 origin, double scale, double lengthScale,
                                          std::span<glm::dvec3> out) const {
  const auto single = [&](std::size_t k, const Part& part, const Far::PatchTable::PatchHandle& h,
                          const Piece& piece, glm::dvec2 uv, glm::dvec2 s) {
    SurfaceSample o;
    EvaluateSingle(part, h, piece, uv, s, scale, lengthScale, o, nullptr);
    out[k] = o.P;
  };
  const auto run = [&](const BezierPatch& bezier, std::span<const glm::dvec2> uv, std::size_t k0,
                       double) { bezier.EvaluatePositions(uv, out.subspan(k0, uv.size())); };
  VisitPieces(face, st, origin, scale, single, run);
}

std::size_t SubdivisionPieces::MemoryBytes() const {
  std::size_t bytes = 0;
  for (const Part& part : parts_) {
    bytes += part.pieces.capacity() * sizeof(Piece) +
             part.gregoryPoints.capacity() * sizeof(glm::dvec3) +
             part.deepPoints.capacity() * sizeof(glm::dvec3) +
             part.deepIndex.capacity() * sizeof(int) +
             part.table->GetPatchControlVerticesTable().capacity() * sizeof(int) +
             part.table->GetPatchParamTable().capacity() * sizeof(Far::PatchParam);
    for (const BezierPatch& b : part.bezier)
      bytes +=
          sizeof(BezierPatch) + b.Points().capacity() * (sizeof(glm::dvec3) + sizeof(glm::dvec4));
  }
  for (const std::vector<int>& f : facePieces_) bytes += f.capacity() * sizeof(int);
  return bytes;
}

}  // namespace patchlight
