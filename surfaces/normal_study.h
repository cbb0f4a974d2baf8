// patchlight — surfaces: normal-accuracy studies, how far mesh-derived normals are from the
// exact ones.
//
// Principles:
//  - The error of an estimate a against the exact normal b is the angle atan2(|a×b|, a·b) in
//    degrees (acos cannot resolve small angles). A zero estimate counts as 180°.
//  - Sites (never mixed): `vertex` — mesh vertices whose whole neighbourhood is regular;
//    `boundary` — vertices on an open patch edge or on a seam whose exact normals differ;
//    `near-degenerate` — degenerate vertices (poles, collapsed edges) and their 1-ring;
//    `interior-sample` — seeded random points inside the triangles all of whose corners are of
//    the `vertex` class, where the vertex normals are interpolated barycentrically (what a
//    renderer shading with mesh normals shows) and compared with the exact normal at the
//    point's own (u,v). Vertices where the surface has no normal (a cone apex) are skipped.
//  - `face` has no vertex normals: at the vertex sites it reports each triangle corner's face
//    normal against the vertex's exact normal; at interior samples the triangle's normal.
//  - Convergence order per method and site: p = −slope of the least-squares line through
//    (log N, log error), so error ∝ N^−p; given for the RMS and the maximum. Where every level's
//    maximum is at most kExactDegrees the method is exact there and no order is given.
//  - Refined control cages of subdivision models (source RefinedCage, RunRefinedCageStudy):
//    the level-k control mesh (RefineCage: k uniform refinements by Far) gets vertex normals by
//    each method from its triangles (quads cut from corner 0 to corner 2), compared with the
//    exact limit normal at each vertex's own limit point (Far's limit tangent masks). Its rows
//    carry level = 2^k (cells per base-face edge, so slopes read as for patch grids) and the
//    method label "refined:<method>"; sites `vertex` (regular interior), `extraordinary`
//    (interior, irregular valence) and `boundary` (cage boundary, next to a hole, or on a
//    crease/corner, where the limit normal is one-sided). `face` compares each triangle
//    corner's face normal with the vertex's limit normal. No interior samples.
//  - Trimmed patches (PatchSet::Trim): mesh vertices and interior samples whose (u,v) a trim
//    cuts away are no site at all (exact point test; a welded vertex by its first reference).
//    Vertices kept next to cut-away ones still average the normals of all their triangles.
//  - Sites with no points at a level produce no row. Never NaN in any output.
#pragma once

#include "surfaces/mesh_normals.h"
#include "surfaces/subdivision_surface.h"
#include "surfaces/surface.h"

#include <glm/vec3.hpp>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace patchlight {

/// Errors at or below this (degrees) count as exact: double rounding of unit normals is
/// ≈ 1e-14°, so 1e-9° leaves five orders of margin while no real discretization is that good.
inline constexpr double kExactDegrees = 1e-9;

enum class StudySite { Vertex, InteriorSample, Boundary, NearDegenerate, Extraordinary };

/// All sites, in the order above.
std::span<const StudySite> AllStudySites();
/// "vertex", "interior-sample", "boundary", "near-degenerate", "extraordinary".
std::string_view StudySiteName(StudySite site);

/// What the mesh normals were computed on.
enum class StudySource {
  LimitTessellation,  ///< a grid of N×N cells per patch on the limit/patch surface
  RefinedCage,        ///< the level-k refined control cage of a subdivision model
};

/// The method column of a row: the method's name for LimitTessellation, "refined:<name>" for
/// RefinedCage, so the two kinds of rows cannot be confused in a CSV.
std::string StudyMethodLabel(StudySource source, NormalMethod method);

/// atan2(|a×b|, a·b) in degrees; 180 when either vector is zero.
double AngleDegrees(const glm::dvec3& a, const glm::dvec3& b);

/// Statistics of a list of errors in degrees.
struct ErrorStats {
  std::int64_t count = 0;
  double maxDeg = 0.0;
  double rmsDeg = 0.0;
  double meanDeg = 0.0;
  double p99Deg = 0.0;  ///< nearest-rank 99th percentile
};
/// Summarizes `errorsDeg` (reordered in place); all zeros for an empty list.
ErrorStats SummarizeErrors(std::vector<double>& errorsDeg);

/// What to study.
struct StudyOptions {
  std::vector<int> levels{8, 16, 32, 64};  ///< N per patch edge, each in 1..kMaxMeshLevel
  std::vector<NormalMethod> methods{AllNormalMethods().begin(), AllNormalMethods().end()};
  double jitter = 0.0;     ///< see MeshOptions
  std::uint64_t seed = 1;  ///< jitter and interior sample points
  int samplesPerTriangle = 4;
};

/// One line of the study's table.
struct StudyRow {
  int level = 0;
  NormalMethod method = NormalMethod::Area;
  StudySite site = StudySite::Vertex;
  ErrorStats stats;
  StudySource source = StudySource::LimitTessellation;
};

/// Convergence of one (method, site) over the levels.
struct ConvergenceOrder {
  NormalMethod method = NormalMethod::Area;
  StudySite site = StudySite::Vertex;
  StudySource source = StudySource::LimitTessellation;
  int numLevels = 0;               ///< levels that had points at this site
  bool exact = false;              ///< every level's max ≤ kExactDegrees: no order
  std::optional<double> rmsOrder;  ///< −slope of log(rms) against log(N); needs 2 levels
  std::optional<double> maxOrder;  ///< the same for the maximum
};

struct StudyResult {
  std::vector<StudyRow> rows;            ///< by level, then method, then site
  std::vector<ConvergenceOrder> orders;  ///< by source, then method, then site
};

/// The class of each mesh vertex (nullopt: no exact normal, skipped).
std::vector<std::optional<StudySite>> ClassifyVertices(const NormalMesh& mesh);

/// The rows of one mesh (built by BuildMesh from `surface`) for each of `methods`; the mesh's
/// normals are left at the last method.
std::vector<StudyRow> StudyMesh(const PatchSet& surface, NormalMesh& mesh,
                                std::span<const NormalMethod> methods, int samplesPerTriangle,
                                std::uint64_t seed);

/// Least-squares slope of log(error) against log(level); nullopt with fewer than two points
/// or a non-positive value.
std::optional<double> LogLogSlope(std::span<const double> levels, std::span<const double> errors);

/// Orders for every (source, method, site) that appears in `rows`.
std::vector<ConvergenceOrder> ConvergenceOrders(std::span<const StudyRow> rows);

/// Runs the whole study; false and a one-line *error for an impossible option.
bool RunNormalStudy(const PatchSet& surface, const StudyOptions& options, StudyResult* result,
                    std::string* error);

/// The level column of a refined cage's rows: 2^k cells per base-face edge.
inline int RefinedCageStudyLevel(int refineLevel) {
  return 1 << refineLevel;
}

/// The rows (source RefinedCage, level RefinedCageStudyLevel(cage.refineLevel)) of one refined
/// cage for each of `methods`.
std::vector<StudyRow> StudyRefinedCage(const RefinedCage& cage,
                                       std::span<const NormalMethod> methods);

/// Refines `surface` at each of `refineLevels` (RefineCage), appends the rows to result->rows
/// and recomputes result->orders over all rows; false and a one-line *error (RefineCage's) on
/// a bad level, with *result untouched.
bool RunRefinedCageStudy(const SubdivisionSurface& surface, std::span<const int> refineLevels,
                         std::span<const NormalMethod> methods, StudyResult* result,
                         std::string* error);

/// The table as CSV: model,level,method,site,count,max_deg,rms_deg,mean_deg,p99_deg
/// (17 significant digits, so the values survive the round trip).
std::string StudyCsv(const StudyResult& result, std::string_view model);

/// The study as JSON: {"model", "jitter", "seed", "samples_per_triangle", "rows": [objects
/// with the CSV's columns], "orders": [{"method", "site", "levels", "exact", "rms_order",
/// "max_order"}]} — an order that does not exist is null; "method" is StudyMethodLabel's.
std::string StudyJson(const StudyResult& result, std::string_view model,
                      const StudyOptions& options);

/// The outputs' formatting, shared with the CAD mesh study: a finite double with 17 significant
/// digits ("null" if not finite), a JSON string literal, a CSV field (quoted where needed).
std::string StudyNumber(double x);
std::string StudyJsonString(std::string_view s);
std::string StudyCsvField(std::string_view s);

}  // namespace patchlight
