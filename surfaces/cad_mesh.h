// patchlight — surfaces: OpenCASCADE's own mesh of a CAD file (the triangulation CAD viewers
// shade), tied to the converted model's patches so it can be held against the exact surface.
//
// Principles:
//  - The mesh comes from the OpenCASCADE module (CadModule::Mesh): BRepMesh_IncrementalMesh at a
//    linear deflection relative to the model's bounding-box diagonal and a fixed angular
//    deflection, per node its model-space position, the normal OpenCASCADE's viewer computes and
//    the face's native (U,V).
//  - A point of a mesh triangle and a point of the surface correspond through (U,V): barycentric
//    weights b give the mesh point Σ b_k P_k, the shading normal normalize(Σ b_k N_k) (what a
//    viewer's Gouraud/Phong interpolation shows) and the surface point S(Σ b_k (U,V)_k). Linear
//    interpolation of (U,V) is what maps a sample onto the surface; it is not the closest point.
//  - A face's (U,V) reaches a patch through the patch's ParamMap (PatchTrim::faceFromPatch),
//    inverted per axis; a face split into several patches (knot spans, periods) is searched for
//    the patch whose image box holds the point.
//  - Lookups are const and thread-safe after construction.
#pragma once

#include "surfaces/cad_module.h"
#include "surfaces/cad_reader.h"
#include "surfaces/mesh_normal_source.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace patchlight {

/// Tessellates a CAD file with OpenCASCADE once per options.deflections entry. On failure
/// returns nullopt and sets *error to one line naming the file.
std::optional<std::vector<CadMeshData>> MeshCadFile(const std::string& path,
                                                    const CadMeshOptions& options,
                                                    std::string* error);

/// A patch and a point of its (s,t) domain.
struct PatchPoint {
  int patch = 0;
  glm::dvec2 st{0.0};
};

/// From a face's native (U,V) to the converted model's patches.
class CadFacePatches {
 public:
  explicit CadFacePatches(const CadModel& model);

  /// The entry of model.faces for CadFace::index `faceIndex`, or −1 (the face failed).
  int Summary(int faceIndex) const;
  /// The patch of face summary `summary` whose image holds `uv` (the nearest one, clamped, if
  /// none does) and its (s,t).
  PatchPoint Locate(int summary, glm::dvec2 uv) const;

 private:
  struct PatchBox {
    int patch;
    ParamMap map;
    ParamBox box;  ///< the image of [0,1]² in (U,V)
  };
  std::vector<int> summaryOfFace_;              // by CadFace::index
  std::vector<std::vector<PatchBox>> patches_;  // by summary
};

/// Barycentric location in one face mesh's (U,V).
struct FaceMeshHit {
  std::uint32_t triangle = 0;
  glm::dvec3 barycentric{1.0, 0.0, 0.0};
};

/// A point-location grid over one face mesh's triangles in (U,V).
class FaceMeshLocator {
 public:
  FaceMeshLocator() = default;
  explicit FaceMeshLocator(const CadFaceMesh& mesh);
  /// The triangle holding `uv` (within a relative 1e-9 of its edges); where none does, the
  /// triangle of the cell nearest in the barycentric sense (its most negative weight largest).
  /// nullopt only for a mesh without triangles.
  std::optional<FaceMeshHit> Locate(const CadFaceMesh& mesh, glm::dvec2 uv) const;

 private:
  glm::dvec2 min_{0.0}, cellSize_{1.0};
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> cellStart_;  // nx·ny + 1
  std::vector<std::uint32_t> cellTriangles_;
};

/// The barycentric blend of a face mesh's node values, renormalized for normals.
glm::dvec3 Blend(const std::vector<glm::dvec3>& values, const std::array<std::uint32_t, 3>& tri,
                 const glm::dvec3& b);

/// OpenCASCADE's mesh as a normal source looked up by (patch, s, t): the renderer's error mode
/// and mesh shading read it in place of patchlight's own grid mesh.
class CadMeshNormals final : public MeshNormalSource {
 public:
  CadMeshNormals(const CadModel& model, CadMeshData mesh);

  /// The mesh's interpolated unit normal (object space) at patch `patch`'s (s,t): the face's
  /// (U,V) there, its mesh triangle, the blend of its node normals. nullopt where the patch's
  /// face has no mesh.
  std::optional<glm::dvec3> NormalAt(int patch, glm::dvec2 st) const override;
  /// The unit normal of that triangle (flat shading of the same mesh).
  std::optional<glm::dvec3> FaceNormalAt(int patch, glm::dvec2 st) const override;
  /// "occt, deflection D" (relative to the model's diagonal).
  std::string Label() const override;

  const CadMeshData& Data() const { return mesh_; }

 private:
  std::optional<std::pair<const CadFaceMesh*, FaceMeshHit>> Find(int patch, glm::dvec2 st) const;

  CadMeshData mesh_;
  std::vector<int> patchMesh_;             // per patch, its face's entry in mesh_.faces, or −1
  std::vector<ParamMap> patchMap_;         // per patch, (s,t) → the face's (U,V)
  std::vector<FaceMeshLocator> locators_;  // per mesh_.faces entry
};

}  // namespace patchlight
