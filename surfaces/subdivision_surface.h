// patchlight — surfaces: subdivision limit surfaces (Catmull-Clark, Loop, bilinear) through
// OpenSubdiv's Bfr API.
//
// Principles:
//  - The base mesh is an ObjCage (surfaces/obj_cage_reader.h); creases, corners, holes, boundary
//    interpolation and the crease method are honoured as OpenSubdiv defines them.
//  - Patches: a quad face (Catmull-Clark, bilinear) is one Quad-domain patch over Bfr's own
//    (u,v) of the face: u along the edge from its first to its second vertex, v from the first
//    to its last. A Loop triangle is one Triangle-domain patch (vertex 0 at (0,0), 1 at (1,0),
//    2 at (0,1)). Any other face (an N-gon under Catmull-Clark or bilinear, triangles included)
//    is split by Bfr into N quad sub-faces (Parameterization::QUAD_SUBFACES); each sub-face is
//    its own Quad-domain patch over Bfr's *normalized* sub-face coordinates: sub-face k has
//    corners (0,0) = face vertex k, (1,0) = midpoint of edge k (vertex k → k+1), (1,1) = the
//    face centre, (0,1) = midpoint of edge k−1. Holes produce no patches.
//  - Conforming patch edges: in a mesh that has any such N-gon, every quad face is split into
//    four quadrant patches as well (quadrant k at face corner k, over the face's (u,v) halved:
//    0 = [0,½]², 1 = [½,1]×[0,½], 2 = [½,1]², 3 = [0,½]×[½,1], same orientation as the face).
//    Then every patch edge is shared by exactly two patches (or lies on the boundary), which
//    is what a dicer that rates each edge from its own geometry needs to be crack-free.
//    All-quad meshes and Loop meshes keep one patch per face.
//  - Orientation: N = normalize(dPdu × dPdv), which for OpenSubdiv's counter-clockwise faces
//    points out of a closed shape. Degenerate points get the shared rule of surfaces/normal.h
//    from Bfr's second derivatives.
//  - Watertight: the limit surface is continuous across faces, so a point of a shared edge
//    evaluates to the same position (to rounding, ~1e-15 × size) from both patches.
//  - Regular interior Catmull-Clark faces (four interior valence-4 vertices, no crease, corner
//    or hole touching them) are uniform bicubic B-splines: they are converted once to bicubic
//    Bézier patches and evaluated by BezierPatch's vector kernels; they agree with Bfr to
//    rounding (checked at construction, 1e-11 of the face's size). Their normal rule runs
//    with the Bézier net's length scale rather than the Bfr points' box, which moves the
//    degeneracy switch only at points within ~1e-8 of degenerate.
//  - The other Catmull-Clark quads (boundaries, creases, corners, extraordinary vertices) are
//    evaluated through the pieces Bfr's patch tree of the face consists of, built by Far's
//    adaptive PatchTable with Bfr's options (surfaces/subdivision_pieces.h): regular pieces
//    as bicubic Bézier patches through the vector kernels (the deepest from their B-spline
//    points), Gregory pieces through Far's basis. The Bfr surfaces of Bézier and pieces faces
//    are released once those are checked. Every such face is compared with its Bfr surface
//    when built, inside one piece of each construction (inside every piece under Chaikin's
//    crease rule), to 1e-9 of its size for P and the first derivatives; a face that
//    disagreed would stay with Bfr. N-gons, their sub-faces, Loop and bilinear faces are
//    Bfr's.
//  - Irregular faces are Bfr's approximation at the approximation levels of
//    SubdivisionOptions (Bfr's defaults: smooth 2, sharp 6); regular faces are exact bicubic
//    B-spline (Catmull-Clark) or quartic box-spline (Loop) patches.
//  - Derivatives are Bfr's. Inside the Gregory patches that cap extraordinary corners (the
//    1/2^level corner square of an irregular face) OpenSubdiv differentiates with the rational
//    interior weights held fixed (Far's patchBasis.cpp: "the approximation ... has proved
//    adequate"), so there dPdu, dPdv and hence N differ from the exact derivatives of the
//    evaluated P by ~1% (the test GregoryCornerDerivativesAreBfrsApproximation holds it);
//    elsewhere they are exact.
//  - Second derivatives are Bfr's, except that OpenSubdiv 3.5 returns them negated inside the
//    middle ("rotated") sub-triangles of a Loop patch tree; that sign is corrected here.
//  - Threading: every face's Bfr::Surface (or pieces) and its patch points are built once, in
//    the constructor; Evaluate only reads them, so any number of threads may evaluate at once.
//  - OpenSubdiv types stay in subdivision_surface.cpp and its internal subdivision_pieces.*.
#pragma once

#include "surfaces/obj_cage_reader.h"
#include "surfaces/surface.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace patchlight {

enum class SubdivisionScheme {
  Catmark,   ///< Catmull-Clark (any polygons)
  Loop,      ///< Loop (triangles only)
  Bilinear,  ///< bilinear (the cage's own polygons, flat)
};

/// "catmark" | "loop" | "bilinear" → the scheme; nullopt for anything else.
std::optional<SubdivisionScheme> ParseSubdivisionScheme(std::string_view name);
/// The scheme's name as ParseSubdivisionScheme accepts it.
std::string_view SubdivisionSchemeName(SubdivisionScheme scheme);

/// How to build a SubdivisionSurface.
struct SubdivisionOptions {
  SubdivisionScheme scheme = SubdivisionScheme::Catmark;
  int approxLevelSmooth = 2;  ///< Bfr's refinement level for smooth irregular features (1..10)
  int approxLevelSharp = 6;   ///< Bfr's refinement level for sharp features (1..10)
  /// Regular interior Catmull-Clark faces as bicubic Bézier patches (the vector kernels);
  /// false evaluates them through Bfr (the oracle the tests hold the Bézier path to).
  bool regularFacesAsBezier = true;
  /// The other Catmull-Clark quads through the pieces of their Bfr patch trees (Bézier or
  /// B-spline where regular, Gregory at irregular corners: surfaces/subdivision_pieces.h);
  /// false evaluates them through Bfr (the oracle of tests/subdivision_pieces_test.cpp).
  bool otherQuadsAsPieces = true;
};

/// Counts for `patchlight info`.
struct SubdivisionInfo {
  int faces = 0;           ///< base faces, holes included
  int patches = 0;         ///< patches of the PatchSet
  int irregularFaces = 0;  ///< faces Bfr does not represent as a single regular patch
  int bezierFaces = 0;     ///< regular interior Catmull-Clark faces evaluated as Bézier patches
  /// Other Catmull-Clark quads evaluated through the pieces of their Bfr patch trees (Far's
  /// adaptive patches: bicubic Bézier where regular, Gregory at irregular corners).
  int pieceFaces = 0;
  int bezierPieces = 0;           ///< regular pieces of those faces as bicubic Bézier patches
  int bsplinePieces = 0;          ///< deeper regular pieces, evaluated from their B-spline points
  int gregoryPieces = 0;          ///< Gregory pieces of those faces
  int piecesRejected = 0;         ///< quads whose pieces disagreed with Bfr (Bfr evaluates them)
  int extraordinaryVertices = 0;  ///< interior valence ≠ regular, or boundary valence ≠ regular
  int creases = 0;                ///< edges with sharpness > 0
  int corners = 0;                ///< vertices with sharpness > 0
  int holes = 0;
  int boundaryEdges = 0;
  std::size_t memoryBytes = 0;  ///< Bfr surfaces, patch points and pieces kept for evaluation
};

/// Which part of a base face a patch covers.
struct SubdivisionPatchFace {
  int face = 0;     ///< base face (cage face index)
  int subFace = 0;  ///< Bfr sub-face, or quadrant of a split quad; 0 for a single-patch face
};

/// A subdivision limit surface as a PatchSet.
class SubdivisionSurface final : public PatchSet {
 public:
  /// Builds the surface; nullptr and a one-line `error` (naming the cage and, where it applies,
  /// the line of the offending face) when the cage does not suit the scheme (a non-triangle
  /// face under Loop, a face larger than Bfr supports) or OpenSubdiv rejects its topology.
  static std::unique_ptr<SubdivisionSurface> Create(const ObjCage& cage,
                                                    const SubdivisionOptions& options,
                                                    std::string& error);
  ~SubdivisionSurface() override;

  int NumPatches() const override;
  PatchDomain Domain(int patch) const override;
  void Evaluate(int patch, std::span<const glm::dvec2> uv, std::span<SurfaceSample> out,
                std::span<SecondDerivatives> second = {}) const override;
  /// Float rows (PatchSet::EvaluateRows): regular faces and Far's Bézier pieces write them from
  /// the float kernel (surfaces/bezier_kernels.h), the others are Evaluate's values rounded.
  void EvaluateRows(int patch, std::span<const glm::dvec2> uv, float* rows,
                    std::size_t stride) const override;
  /// Evaluate's P alone: regular faces and Far's Bézier pieces from the positions kernel.
  void EvaluatePositions(int patch, std::span<const glm::dvec2> uv,
                         std::span<glm::dvec3> out) const override;
  /// The bounds of all Bfr patch points of the patch's face (a convex hull that contains it).
  Bounds3 PatchBounds(int patch) const override;

  /// The base face and sub-face of a patch.
  SubdivisionPatchFace PatchFace(int patch) const;
  /// The patch of (face, subFace), or −1 for a hole or a sub-face that does not exist.
  int FacePatch(int face, int subFace = 0) const;
  int NumFaces() const;
  /// Patches of a face: 0 (hole), 1 (quad, Loop triangle), the face size (sub-faces) or 4
  /// (a quad split into quadrants in a mesh with N-gons).
  int NumFacePatches(int face) const;

  /// True when EvaluateFace takes Bfr's tiled QUAD_SUBFACES coordinates for this face (an
  /// N-gon under Catmull-Clark or bilinear); false for quads and Loop triangles, whose (u,v)
  /// is the unit square or triangle even when the quad is split into quadrant patches.
  bool FaceHasSubFaces(int face) const;

  /// Evaluates base face `face` in Bfr's parameterization of the whole face: for a quad u along
  /// the edge from its first to its second vertex and v from the first to its last; for a Loop
  /// triangle the unit triangle; for an N-gon the tiled (u,v) of QUAD_SUBFACES (sub-face k over
  /// [k mod d, k mod d + ½] × [k div d, k div d + ½], d = Bfr's tiling width). Derivatives are
  /// with respect to those coordinates. Coordinates are clamped into the face's domain. A hole
  /// yields samples with normalDefined = false and zero vectors.
  void EvaluateFace(int face, std::span<const glm::dvec2> uv, std::span<SurfaceSample> out,
                    std::span<SecondDerivatives> second = {}) const;

  const SubdivisionInfo& Info() const;
  const SubdivisionOptions& Options() const;
  /// The base cage the surface was built from.
  const ObjCage& Cage() const;

 private:
  struct Impl;
  explicit SubdivisionSurface(std::unique_ptr<Impl> impl);
  // Evaluate, EvaluateRows and EvaluatePositions: the patch's face to its Bézier patch, its Far
  // pieces or Bfr, each call given what it needs (subdivision_surface.cpp).
  template <class Bezier, class Pieces, class Bfr>
  void Route(int patch, const Bezier& bezier, const Pieces& pieces, const Bfr& bfr) const;
  std::unique_ptr<Impl> impl_;
};

/// What a vertex of a refined cage is, for the refined-cage normal study.
enum class CageVertexClass : std::uint8_t {
  Regular,        ///< interior, smooth, regular valence (4 quads, 6 triangles)
  Extraordinary,  ///< interior, smooth, any other valence
  Boundary,       ///< on the cage's boundary or next to a hole face
  Sharp,          ///< interior, on a crease or corner (an incident edge or itself sharp > 0)
  NoLimit,        ///< no limit surface here: every incident face a hole, or a boundary under
                  ///< interpolateboundary 0
};

/// The level-k control mesh of a subdivision surface and the exact limit of each of its
/// vertices. Face i has faceSizes[i] vertices, faceIndices from the sum of the sizes before it.
struct RefinedCage {
  int refineLevel = 0;  ///< k: uniform refinements of the base cage
  std::vector<glm::dvec3> positions;
  std::vector<int> faceSizes;    ///< 4 (Catmull-Clark), 3 (Loop); the base polygons at k = 0
  std::vector<int> faceIndices;  ///< counter-clockwise, like the cage
  std::vector<bool> faceHoles;   ///< a child of a hole face (no surface, no triangles)
  /// The non-hole faces as counter-clockwise triangles: a quad (v0,v1,v2,v3) becomes (v0,v1,v2)
  /// and (v0,v2,v3). Far orders every child quad like its parent's (u,v), so within a base
  /// quad every cell is cut along the same (u,v) diagonal, (0,0)→(1,1), as NormalMesh cuts its
  /// grid cells. An N-gon (k = 0 only) is fanned from corner 0.
  std::vector<std::array<std::uint32_t, 3>> triangles;
  /// Far::PrimvarRefiner::Limit: the exact limit point of each vertex, and the unit limit
  /// normal normalize(dPdu × dPdv) from Far's limit tangent masks ((0,0,0) with NoLimit or
  /// where the tangents are parallel).
  std::vector<glm::dvec3> limitPositions;
  std::vector<glm::dvec3> limitNormals;
  std::vector<CageVertexClass> vertexClasses;

  int NumVertices() const { return static_cast<int>(positions.size()); }
  int NumFaces() const { return static_cast<int>(faceSizes.size()); }
};

/// Largest refinement level RefineCage accepts (Far takes up to 15; memory runs out first).
inline constexpr int kMaxRefineLevel = 10;
/// Largest face count of a refined cage (quads ×4 per level): ~4M faces keeps a refinement,
/// its Far topology and its limit data under ~1.5 GB.
inline constexpr std::int64_t kMaxRefinedFaces = std::int64_t{1} << 22;

/// Refines the surface's base cage uniformly `levels` times (Far::TopologyRefiner::RefineUniform
/// with the same scheme, tags and options as the surface, positions by
/// Far::PrimvarRefiner::Interpolate) and takes the exact limit position and tangents of every
/// level-k vertex (PrimvarRefiner::Limit). False and a one-line *error, naming the cage, for a
/// level outside 0..kMaxRefineLevel, a refined cage above kMaxRefinedFaces faces, the bilinear
/// scheme (its limit surface is the cage's own facets: no normal at a vertex), or level 0 of a
/// Catmull-Clark cage with non-quad faces (Far's limit masks assume quads).
/// Far's limit masks depend on each vertex's rule at level k only: they are exact wherever the
/// vertex and its incident edges are smooth or infinitely sharp, but a vertex on a semi-sharp
/// feature that has not decayed by level k gets the sharp rule's limit (class Sharp, which the
/// study reports with the boundary, apart from the smooth vertices).
bool RefineCage(const SubdivisionSurface& surface, int levels, RefinedCage* out,
                std::string* error);

}  // namespace patchlight
