// patchlight — surfaces: a mesh's normals looked up by (patch, u, v), for meshes that are not
// patchlight's own grid meshes (NormalMesh), e.g. OpenCASCADE's tessellation of a CAD file
// (surfaces/cad_mesh.h). The renderer's mesh modes read one in place of a NormalMesh.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <optional>
#include <string>

namespace patchlight {

class MeshNormalSource {
 public:
  virtual ~MeshNormalSource() = default;
  /// The mesh's interpolated unit normal (object space) at the mesh point that corresponds to
  /// patch `patch`'s (u,v); nullopt where the mesh does not cover that patch.
  virtual std::optional<glm::dvec3> NormalAt(int patch, glm::dvec2 uv) const = 0;
  /// The unit normal of the mesh triangle there (flat shading).
  virtual std::optional<glm::dvec3> FaceNormalAt(int patch, glm::dvec2 uv) const = 0;
  /// What the mesh is, for labels: e.g. "occt, deflection 0.001".
  virtual std::string Label() const = 0;
};

}  // namespace patchlight
