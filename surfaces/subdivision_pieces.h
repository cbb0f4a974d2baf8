// patchlight — surfaces: the quad faces of a Catmull-Clark limit surface as the polynomial
// pieces OpenSubdiv itself evaluates them by. Internal to subdivision_surface.cpp (not
// installed; OpenSubdiv types appear here).
//
// Principles:
//  - Bfr evaluates an irregular face through a patch tree: Far's adaptive refinement of the
//    face's neighbourhood (sharp features to approxLevelSharp, smooth irregular ones to
//    approxLevelSmooth), a bicubic B-spline patch wherever the refined mesh is regular (with
//    phantom points, as boundary masks, on boundaries and infinitely sharp edges), and a
//    Gregory patch (20 points) for each corner square that stays irregular. Far's adaptive
//    PatchTable with Bfr's options (infinitely sharp patches, no single-crease patches, no
//    legacy sharp corners, Gregory-basis end caps, double precision) builds the same pieces
//    through public API.
//  - Every regular piece down to depth 3 is converted once to a bicubic Bézier patch (phantom
//    rows and columns extrapolated linearly, as Far's boundary weights do, then the uniform
//    B-spline → Bézier basis change) and evaluated by BezierPatch's vector kernels; deeper
//    ones (the thin strips along semi-sharp creases: many pieces, little area) are evaluated
//    point by point from their 16 B-spline points, to keep memory down; for the shading's
//    rows, a run of points in one of them gets its Bézier net made on the stack and goes
//    through the vector kernels too. Gregory pieces are
//    evaluated by Far's own basis (PatchTable::EvaluateBasis), the one Bfr uses.
//  - A point is found in its piece by Far's PatchMap (a quadtree per face); the points of one
//    Evaluate call that fall in Bézier pieces are grouped by piece, one kernel batch each.
//  - The faces are refined in batches (kFacesPerBatch), each by its own refiner, so the
//    transient refinement of a large cage stays small; each batch keeps its patch table and
//    its pieces (indices local to the part), independent of the other batches'.
//  - Agreement with Bfr is the caller's to check: SubdivisionSurface compares every covered
//    face with its Bfr surface when it is built (CheckPoints) and keeps Bfr for a face that
//    disagrees (Drop).
//  - Immutable after construction but for Drop; Evaluate is const and thread-safe.
#pragma once

#include "surfaces/bezier_patch.h"
#include "surfaces/subdivision_surface.h"
#include "surfaces/surface.h"

#include <opensubdiv/bfr/surface.h>
#include <opensubdiv/far/patchMap.h>
#include <opensubdiv/far/patchTable.h>
#include <opensubdiv/far/topologyRefiner.h>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

namespace patchlight {

/// A point in the form Far's PrimvarRefiner and stencil tables interpolate (Clear +
/// AddWithWeight); the pieces' refined points and SubdivisionSurface's limit points.
struct FarPoint {
  double xyz[3];
  void Clear(void* = nullptr) { xyz[0] = xyz[1] = xyz[2] = 0.0; }
  void AddWithWeight(const FarPoint& src, double weight) {
    for (int k = 0; k < 3; ++k) xyz[k] += weight * src.xyz[k];
  }
  glm::dvec3 Vec() const { return glm::dvec3(xyz[0], xyz[1], xyz[2]); }
};

class SubdivisionPieces {
 public:
  /// A new unrefined Catmull-Clark refiner of the cage.
  using RefinerFactory = std::function<std::unique_ptr<OpenSubdiv::Far::TopologyRefiner>()>;
  /// Builds the pieces of every quad face f of the cage with `positions` for which wanted(f):
  /// faces in batches, each batch refined adaptively (to the options' approximation levels) by
  /// its own refiner.
  SubdivisionPieces(const RefinerFactory& makeRefiner, const SubdivisionOptions& options,
                    std::span<const glm::dvec3> positions, const std::function<bool(int)>& wanted);
  ~SubdivisionPieces();

  /// True when base face `face` is evaluated here: a quad whose pieces are all regular or
  /// Gregory patches, and not dropped.
  bool Covers(int face) const;
  /// Gives face `face` back to Bfr.
  void Drop(int face);
  /// Pieces of the face: regular ones as bicubic Bézier patches (depth ≤ 3) or evaluated from
  /// their B-spline points (deeper), and Gregory ones.
  int NumBezierPieces(int face) const;
  int NumBSplinePieces(int face) const;
  int NumGregoryPieces(int face) const;

  /// Face coordinates (each at (0.3, 0.6) of its piece) where the caller compares the pieces
  /// of covered face `face` with Bfr: inside every piece if `everyPiece`, else inside every
  /// Gregory piece and one regular piece of each distinct construction (Bézier or B-spline,
  /// depth, boundary mask).
  std::vector<glm::dvec2> CheckPoints(int face, bool everyPiece) const;
  /// True when covered face `face` agrees with its Bfr surface (`points`: its patch points) at
  /// CheckPoints(face, everyPiece): P, dP/du and dP/dv to 1e-9 of `lengthScale`.
  bool AgreesWithBfr(int face, const OpenSubdiv::Bfr::Surface<double>& surface,
                     const double* points, double lengthScale, bool everyPiece) const;

  /// Evaluates covered face `face` at the face coordinates (u,v) = origin + scale·st of each
  /// st (clamped into [0,1]², NaN to 0), derivatives with respect to st. Gregory pieces take
  /// the normal rule at `st` with `lengthScale`, as Bfr's evaluation of the face does.
  void Evaluate(int face, std::span<const glm::dvec2> st, glm::dvec2 origin, double scale,
                double lengthScale, std::span<SurfaceSample> out,
                std::span<SecondDerivatives> second) const;

  /// P, N and normalDefined as float rows, the layout of PatchSet::EvaluateRows: the Bézier
  /// pieces straight from the float kernel (within the bounds of surfaces/bezier_kernels.h),
  /// and so the deep regular pieces, whose Bézier nets are made for each run of points (the
  /// points the kernels hand back through their own basis); Gregory pieces are Evaluate's
  /// values rounded.
  void EvaluateRows(int face, std::span<const glm::dvec2> st, glm::dvec2 origin, double scale,
                    double lengthScale, float* rows, std::size_t stride) const;

  /// Evaluate's P alone (what dicing needs): Bézier pieces through the positions kernel
  /// (surfaces/bezier_kernels.h: the same bits but perhaps the sign of a zero), the others
  /// through their single-point evaluation.
  void EvaluatePositions(int face, std::span<const glm::dvec2> st, glm::dvec2 origin, double scale,
                         double lengthScale, std::span<glm::dvec3> out) const;

  /// Bytes kept for evaluation (the patch table's parameters and the pieces' points).
  std::size_t MemoryBytes() const;

 private:
  struct Piece {
    int bezier = -1;            // index into its part's bezier, or −1
    int gregory = -1;           // its 20 points' index in its part's gregoryPoints (÷ 20), or −1
    bool bspline = false;       // a deep regular piece, evaluated from its part's points
    std::uint8_t boundary = 0;  // its boundary mask (Far::PatchParam::GetBoundary)
  };
  // One batch's patch table, its map, its pieces (by patch table index) and their points.
  struct Part {
    std::unique_ptr<OpenSubdiv::Far::PatchTable> table;
    std::unique_ptr<OpenSubdiv::Far::PatchMap> map;
    std::vector<Piece> pieces;
    std::vector<BezierPatch> bezier;
    std::vector<glm::dvec3> gregoryPoints;  // 20 per Gregory piece
    std::vector<glm::dvec3> deepPoints;     // the refined points of deep pieces, packed
    std::vector<int> deepIndex;             // refined point → its deepPoints index (or −1)
  };
  // Builds parts_[partIndex] from the faces, which no other part has.
  void BuildPart(OpenSubdiv::Far::TopologyRefiner& refiner, int partIndex,
                 std::span<const int> faces, const SubdivisionOptions& options,
                 std::span<const glm::dvec3> positions, std::vector<char>& unsupported);
  class PieceFinder;
  // Finds the piece of each point (clamped as Evaluate says): single(k, part, handle, piece,
  // uv, st) for a point k in a Gregory or deep piece, run(bezier, pieceUv, k0, d1) for points
  // [k0, k0 + pieceUv.size()) in one Bézier piece, at its own (s,t), with d/dst = d1·d/ds; and,
  // when deepRun is given, deepRun(part, handle, piece, faceUv, k0) for the points [k0, k0 +
  // faceUv.size()) of one deep piece at the face's (u,v), instead of single for each.
  template <class Single, class Run, class DeepRun = std::nullptr_t>
  void VisitPieces(int face, std::span<const glm::dvec2> st, glm::dvec2 origin, double scale,
                   const Single& single, const Run& run, const DeepRun& deepRun = nullptr) const;
  // The 16 B-spline points of a deep piece (its phantom points zero, ExtrapolatePhantomPoints
  // makes them).
  static std::array<glm::dvec3, 16> DeepPieceCvs(
      const Part& part, const OpenSubdiv::Far::PatchTable::PatchHandle& handle);
  void EvaluateBSpline(const Part& part, const OpenSubdiv::Far::PatchTable::PatchHandle& handle,
                       int boundary, glm::dvec2 uv, glm::dvec2 st, double scale, double lengthScale,
                       SurfaceSample& out, SecondDerivatives* second) const;
  void EvaluateGregory(const Part& part, const OpenSubdiv::Far::PatchTable::PatchHandle& handle,
                       int gregory, glm::dvec2 uv, glm::dvec2 st, double scale, double lengthScale,
                       SurfaceSample& out, SecondDerivatives* second) const;
  // One point of a Gregory or deep piece (VisitPieces' single), by the piece's own basis.
  void EvaluateSingle(const Part& part, const OpenSubdiv::Far::PatchTable::PatchHandle& handle,
                      const Piece& piece, glm::dvec2 uv, glm::dvec2 st, double scale,
                      double lengthScale, SurfaceSample& out, SecondDerivatives* second) const;

  std::vector<Part> parts_;
  std::vector<int> facePtex_;                 // base face → its ptex face, −1 if not covered
  std::vector<int> facePart_;                 // base face → its part, −1 if not covered
  std::vector<std::vector<int>> facePieces_;  // base face → its pieces (its part's indices)
};

}  // namespace patchlight
