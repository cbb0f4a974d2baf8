// patchlight — render: the shading pass. The tile's visible samples are grouped by patch (a
// counting sort), and each sample is shaded at its own (u,v); in the exact-normal modes (phong,
// normals) RenderOptions::shade may instead ask for each pixel's samples of one patch to be
// shaded once, at the mean of their (u,v) — a point on the surface, as multisampling does it
// (the mesh modes always shade every sample). Each group is evaluated in one batched call
// (PatchSet::Evaluate; the phong mode's per-sample path takes PatchSet::EvaluateRows' rows, read by
// the lighting as they are), and the exact normal is carried to world space by the inverse
// transpose of worldFromObject, flipped for SceneObject::flipNormals, and turned toward the viewer
// (two-sided lighting) before Shade(); the phong mode does these steps and the lighting in vector
// batches (render/shading_points.h).
//
// The mesh modes shade from a NormalMesh of each object (surfaces/mesh_normals.h, level N per
// patch, one normal method), built once per render: the fine dicing still decides visibility,
// and each visible sample finds its (patch, u, v) in the mesh. Facet shades with the mesh
// triangle's own normal, Gouraud interpolates colours lit at the mesh vertices (exact
// positions, the method's vertex normals), mesh Phong lights every sample with the
// interpolated vertex normal, and Error gives the angle atan2(|a×b|, a·b) in degrees between
// that interpolated normal and the exact one (the caller maps it to colour:
// render/post/error_map.h). Wireframe draws patch boundaries and isolines u, v = k/4 over a dark
// fill, hidden-line (only what the depth test kept), from the diced micropolygons.
//
// Where a surface has no normal (normalDefined false, a cone apex: measure zero) the sample is
// lit as if it faced the viewer (N = V), so it is never black by accident and never NaN.
#pragma once

#include "render/camera.h"
#include "render/dicer.h"
#include "render/image.h"
#include "render/options.h"
#include "render/rasterizer.h"
#include "render/scene/scene.h"
#include "surfaces/mesh_normals.h"

#include <glm/mat3x3.hpp>

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace patchlight {

/// One object's mesh for the mesh modes.
struct ShadingMesh {
  NormalMesh mesh;  ///< object space
  /// Per quad patch, the mesh vertex at grid point (j, i) (u = j/N, v = i/N):
  /// gridVertex[(patch·(N+1) + i)·(N+1) + j], or −1 (a triangle-domain patch, or a point no
  /// kept triangle uses). Lets a sample inside a dropped zero-area triangle (next to a pole)
  /// interpolate over that triangle's own corners, the pole counted twice.
  std::vector<std::int32_t> gridVertex;
  /// Gouraud: each mesh vertex lit in world space with the method's vertex normal, two-sided.
  std::vector<glm::vec3> vertexColour;
  /// RenderOptions::externalMeshes' entry: when set, `mesh` is empty and normals come from it.
  std::shared_ptr<const MeshNormalSource> external;
};

/// Where a sample falls in a ShadingMesh: three mesh vertices (possibly repeated, at a pole),
/// their weights, and the triangle's own unit normal (object space; (0,0,0) if none).
struct MeshPoint {
  std::array<std::uint32_t, 3> vertex{};
  glm::dvec3 barycentric{1.0, 0.0, 0.0};
  glm::dvec3 faceNormal{0.0};
};

/// Finds (patch, u, v) in `mesh`; false only if no triangle of the patch is near (every one
/// dropped). Quad patches use the regular grid directly (the cell, then the half on either
/// side of the diagonal (j,i)→(j+1,i+1)); triangle domains use NormalMesh::Locate.
bool LookupMesh(const ShadingMesh& mesh, int patch, glm::dvec2 uv, MeshPoint* out);

/// The mesh-derived normal at a looked-up point, object space: the face normal for the `face`
/// method, else the barycentric blend of the vertex normals, renormalized; the face normal
/// where that blend vanishes, (0,0,0) if both do.
glm::dvec3 MeshNormalAt(const ShadingMesh& mesh, const MeshPoint& point);

/// The error mode's angle between two directions, degrees: atan2(|a×b|, a·b) (acos cannot
/// resolve small angles); 0 if either is zero (no error is defined there).
double ErrorAngleDegrees(const glm::dvec3& a, const glm::dvec3& b);

/// Everything the pass reads, prepared once per render; read-only (shared by threads).
struct ShadingSetup {
  RenderMode mode = RenderMode::Phong;
  ShadeFrequency shade = ShadeFrequency::PerSample;
  bool exactHits = false;  ///< RenderOptions::exactHits (render/exact_hits.h)
  const Scene* scene = nullptr;
  const Camera* camera = nullptr;
  std::vector<PreparedLight> lights;
  std::vector<glm::dmat3> normalFromObject;  ///< inverse transpose of each worldFromObject
  std::vector<ShadingMesh> meshes;           ///< per object, for the mesh modes only
};

/// Builds the setup: prepares `lights`, the per-object normal matrices and, for the mesh modes,
/// each object's ShadingMesh (options.meshLevel, options.meshNormals). False with a one-line
/// *error if a mesh cannot be built (level out of range) or the mode cannot use the method
/// (Gouraud needs vertex normals: not `face`).
bool MakeShadingSetup(const Scene& scene, const Camera& camera, const RenderOptions& options,
                      std::span<const Light> lights, ShadingSetup* setup, std::string* error);

/// True for the modes the pass implements; otherwise false and a one-line message.
bool ShadingModeSupported(RenderMode mode, std::string* error);

/// Facet, Gouraud, mesh Phong and Error shade from the objects' NormalMeshes.
bool ModeShadesMesh(RenderMode mode);

/// True when the pass shades once per pixel and visible patch: `shade` asks for it and the
/// mode lights with the exact normal (phong, normals), whose shading is smooth inside a patch.
/// The mesh modes stay per sample: facet and mesh edges fall inside pixels, and the error map
/// is a measurement.
bool ShadesPerPixel(RenderMode mode, ShadeFrequency shade);

/// Reusable per-thread buffers (no allocation per sample).
struct ShadingScratch {
  std::vector<uint32_t> start, cursor, order;
  std::vector<uint32_t> runs;      ///< GroupByPatch: the first sample of each run of equal ids
  std::vector<uint32_t> runStart;  ///< per shading point, its first sample in the patch's run
  std::vector<glm::dvec2> uv;
  std::vector<glm::dvec3> targets;  ///< per shading point: its samples' mean (x, y, depth)
  std::vector<SurfaceSample> eval;
  std::vector<glm::vec3> lit;  ///< phong: per shading point, its colour
};

/// Colours every hit sample of `samples` (un-premultiplied; kNoHit samples get 0).
/// `patches[id]` is the diced patch a sample's id names. In Depth mode the colour is the raw
/// depth (normalized by the caller over the whole image) and [*minDepth, *maxDepth] is widened
/// to the hit depths of samples inside pixels [x0,x1)×[y0,y1). In Error mode the colour is
/// the raw angle in degrees (all three channels; mapped by the caller) and *maxDepth is
/// widened to the largest angle of those samples. Returns the samples shaded.
int64_t ShadeSamples(const TileSamples& samples, std::span<const DicedPatch* const> patches,
                     const ShadingSetup& setup, ShadingScratch& scratch,
                     std::vector<glm::vec3>& colour, int x0, int y0, int x1, int y1,
                     float* minDepth, float* maxDepth);

}  // namespace patchlight
