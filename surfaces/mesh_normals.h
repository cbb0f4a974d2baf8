// patchlight — surfaces: triangle meshes of a PatchSet and their mesh-derived vertex normals.
//
// Principles:
//  - Tessellation: every patch is cut on a regular N×N parameter grid (N = level per patch
//    edge); a quad domain gives N² cells, each split along the diagonal (j,i)→(j+1,i+1), a
//    triangle domain gives the N² sub-triangles of the unit triangle. Triangles are
//    counter-clockwise in (u,v), so they face along dPdu × dPdv.
//  - Jitter (optional, seeded): interior grid points move by up to `jitter`·h in u and in v
//    (h = 1/N, jitter < 0.25 keeps every triangle positively oriented). Boundary points are
//    never moved, so they stay at k/N on their edge and seams still weld.
//  - Welding: a patch edge is welded to another patch edge only when the whole edge matches,
//    point for point (forward or reversed, within weldTolerance × the model's size). Points
//    that merely touch (the teapot's handle meets its body at one point, where the normals
//    differ by over 100°) stay apart. An edge collapsed to one point (a pole, the teapot's lid
//    and bottom) becomes one vertex, joined to the poles of its neighbours through their
//    shared side edges; triangles that then have a repeated vertex, or zero area, are dropped,
//    so a pole's estimate comes from its true neighbours only.
//  - Lookup: the triangles of patch p are triangles[patchTriangleStart[p] ..
//    patchTriangleStart[p+1]); every triangle keeps its corners' (u,v) in its own patch, so a
//    renderer that knows (patch, triangle) interpolates at once, and Locate finds the triangle
//    of a (patch, u, v).
//  - Everything is double precision and deterministic for a given (level, jitter, seed). Never
//    NaN: a zero vertex normal (a vertex with no triangle) is reported as (0,0,0).
#pragma once

#include "surfaces/surface.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace patchlight {

/// How a vertex normal is estimated from the triangles around it. At a vertex, each incident
/// triangle contributes its corner edges e1, e2 (counter-clockwise) and c = e1 × e2.
enum class NormalMethod {
  Face,         ///< no vertex normal: each triangle's own normal (flat shading)
  Uniform,      ///< Gouraud 1971: Σ c/|c| (mean of unit face normals)
  Area,         ///< Σ c (area-weighted)
  Angle,        ///< Thürmer & Wüthrich 1998: Σ α·c/|c|, α = atan2(|c|, e1·e2)
  Max,          ///< Max 1999: Σ c/(|e1|²|e2|²), i.e. weight sin α/(|e1||e2|)
  InvEdge,      ///< Σ (c/|c|)/(|e1||e2|)
  SqrtInvEdge,  ///< Σ (c/|c|)/sqrt(|e1||e2|)
};

/// All methods, in the order above.
std::span<const NormalMethod> AllNormalMethods();
/// "face", "uniform", "area", "angle", "max", "inv-edge", "sqrt-inv-edge".
std::string_view NormalMethodName(NormalMethod method);
/// The inverse of NormalMethodName; nullopt for anything else.
std::optional<NormalMethod> ParseNormalMethod(std::string_view name);

/// How to build a mesh.
struct MeshOptions {
  int level = 16;               ///< N, grid cells per patch edge (1..kMaxMeshLevel)
  double jitter = 0.0;          ///< interior jitter in units of h = 1/N, 0 ≤ jitter < 0.25
  std::uint64_t seed = 1;       ///< jitter seed (per patch: seeded from (seed, patch))
  double weldTolerance = 1e-7;  ///< relative to the model's bounding-box diagonal
};

/// Largest level BuildMesh accepts.
inline constexpr int kMaxMeshLevel = 4096;

/// Per-vertex flags.
enum MeshVertexFlag : std::uint8_t {
  kVertexBoundary = 1,    ///< on an open patch edge, or on a seam whose exact normals differ
  kVertexDegenerate = 2,  ///< a pole/collapsed edge or a vanishing Jacobian (normal.h)
  kVertexNoNormal = 4,    ///< the surface has no normal here (a cone apex)
};

/// A patch's (u,v) for a mesh vertex.
struct MeshVertexRef {
  int patch = 0;       ///< patch index in the PatchSet
  glm::dvec2 uv{0.0};  ///< parameter point in that patch's domain
};

/// Barycentric location of a point in a mesh triangle.
struct MeshHit {
  std::uint32_t triangle = 0;
  glm::dvec3 barycentric{1.0, 0.0, 0.0};  ///< weights of the triangle's corners 0, 1, 2
};

/// A welded triangle mesh of a PatchSet, with one normal method's normals.
struct NormalMesh {
  int level = 0;                          ///< MeshOptions::level it was built at
  int numPatches = 0;                     ///< of the PatchSet
  std::vector<PatchDomain> patchDomains;  ///< per patch
  std::vector<glm::dvec3> positions;      ///< per welded vertex, object space
  /// One (patch, u, v) per vertex (its first occurrence; a welded vertex has several).
  std::vector<MeshVertexRef> vertexRefs;
  /// The exact unit normal of the surface at the vertex ((0,0,0) with kVertexNoNormal).
  std::vector<glm::dvec3> exactNormals;
  std::vector<std::uint8_t> vertexFlags;                ///< MeshVertexFlag bits
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< counter-clockwise, zero-area dropped
  std::vector<int> trianglePatch;                       ///< the patch each triangle lies on
  std::vector<std::array<glm::dvec2, 3>> triangleUV;    ///< corners' (u,v) in trianglePatch
  std::vector<std::uint32_t> patchTriangleStart;        ///< numPatches + 1 entries
  /// For Locate: per patch, level² cells × 2 slots, the triangle index or −1 (none/dropped).
  std::vector<std::int32_t> cellTriangles;
  std::vector<glm::dvec3> triangleNormals;  ///< unit ((0,0,0) never: zero-area ones dropped)

  NormalMethod method = NormalMethod::Area;
  /// Unit vertex normals of `method`; empty for NormalMethod::Face.
  std::vector<glm::dvec3> vertexNormals;

  int NumVertices() const { return static_cast<int>(positions.size()); }
  int NumTriangles() const { return static_cast<int>(triangles.size()); }

  /// The normal a renderer shades with at a point of a triangle: the triangle's normal for
  /// Face, else normalize(Σ b_k · vertexNormal_k). (0,0,0) if that vanishes.
  glm::dvec3 ShadingNormal(std::uint32_t triangle, const glm::dvec3& barycentric) const;

  /// The triangle of patch `patch` containing `uv` (clamped into the domain), with barycentric
  /// coordinates in (u,v); nullopt only where the covering triangle was dropped (zero area).
  std::optional<MeshHit> Locate(int patch, glm::dvec2 uv) const;
};

/// Tessellates and welds `surface` (no normals yet: call ComputeMeshNormals). Returns false with
/// a one-line *error for an impossible option (level or jitter out of range).
bool BuildMesh(const PatchSet& surface, const MeshOptions& options, NormalMesh* mesh,
               std::string* error);

/// Fills mesh.triangleNormals-based mesh.vertexNormals for `method` and sets mesh.method.
void ComputeMeshNormals(NormalMesh& mesh, NormalMethod method);

/// BuildMesh followed by ComputeMeshNormals: the one call a renderer makes.
std::optional<NormalMesh> MakeNormalMesh(const PatchSet& surface, const MeshOptions& options,
                                         NormalMethod method, std::string* error);

/// Vertex normals of any triangle mesh (counter-clockwise triangles) by `method` (not Face):
/// unit vectors, (0,0,0) where the weighted sum vanishes. Triangles with a repeated vertex or
/// zero area contribute nothing.
std::vector<glm::dvec3> ComputeVertexNormals(
    std::span<const glm::dvec3> positions, std::span<const std::array<std::uint32_t, 3>> triangles,
    NormalMethod method);

/// The unit normal of a triangle, (0,0,0) if it has zero area.
glm::dvec3 TriangleNormal(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);

}  // namespace patchlight
