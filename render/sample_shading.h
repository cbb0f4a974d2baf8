// patchlight — render: the shading pass. Every visible sample of a tile is shaded at its own
// (u,v): the tile's samples are grouped by patch (a counting sort), each group is evaluated
// with one batched PatchSet::Evaluate call, and the exact normal is carried to world space by
// the inverse transpose of worldFromObject, flipped for SceneObject::flipNormals, and turned
// toward the viewer (two-sided lighting) before Shade().
//
// The mesh modes (facet, Gouraud, mesh-normal Phong) shade the diced micropolygons instead,
// from per-vertex data kept by the dicer; wireframe draws patch boundaries and isolines u, v =
// k/4 over a dark fill, hidden-line (only what the depth test kept).
//
// Where a surface has no normal (normalDefined false, a cone apex: measure zero) the sample is
// lit as if it faced the viewer (N = V), so it is never black by accident and never NaN.
#pragma once

#include "render/camera.h"
#include "render/dicer.h"
#include "render/rasterizer.h"
#include "render/scene.h"

#include <glm/mat3x3.hpp>

#include <span>
#include <string>
#include <vector>

namespace patchlight {

/// Everything the pass reads, prepared once per render; read-only (shared by threads).
struct ShadingSetup {
  RenderMode mode = RenderMode::Phong;
  const Scene* scene = nullptr;
  const Camera* camera = nullptr;
  std::vector<PreparedLight> lights;
  std::vector<glm::dmat3> normalFromObject;  ///< inverse transpose of each worldFromObject
};

/// Builds the setup: prepares `lights` and the per-object normal matrices.
ShadingSetup MakeShadingSetup(const Scene& scene, const Camera& camera, RenderMode mode,
                              std::span<const Light> lights);

/// True for the modes the pass implements; otherwise false and a one-line message.
bool ShadingModeSupported(RenderMode mode, std::string* error);

/// Facet, Gouraud and mesh-normal Phong shade the diced mesh: they need DiceOptions::keepWorld.
bool ModeShadesMesh(RenderMode mode);

/// Per-vertex data of the mesh modes, once per diced patch (needs worldP/worldN): Gouraud's
/// vertex colours (lit with the exact normal), mesh Phong's area-weighted vertex normals.
void PrepareMeshData(DicedPatch& patch, const ShadingSetup& setup);

/// Reusable per-thread buffers (no allocation per sample).
struct ShadingScratch {
  std::vector<uint32_t> start, cursor, order;
  std::vector<glm::dvec2> uv;
  std::vector<SurfaceSample> eval;
};

/// Colours every hit sample of `samples` (un-premultiplied; kNoHit samples get 0).
/// `patches[id]` is the diced patch a sample's id names. In Depth mode the colour is the raw
/// depth (normalized by the caller over the whole image) and [*minDepth, *maxDepth] is widened
/// to the hit depths of samples inside pixels [x0,x1)×[y0,y1). Returns the samples shaded.
int64_t ShadeSamples(const TileSamples& samples, std::span<const DicedPatch* const> patches,
                     const ShadingSetup& setup, ShadingScratch& scratch,
                     std::vector<glm::vec3>& colour, int x0, int y0, int x1, int y1,
                     float* minDepth, float* maxDepth);

}  // namespace patchlight
