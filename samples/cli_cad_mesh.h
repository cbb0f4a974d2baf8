// `render --normals occt`: OpenCASCADE's own mesh of each CAD object replaces patchlight's grid
// mesh in the mesh modes (facet, phong-mesh, error).
#pragma once

#include "render/options.h"
#include "render/scene/scene_file.h"

#include <memory>
#include <string>
#include <vector>

namespace patchlight {

/// The --normals value that selects OpenCASCADE's mesh.
inline constexpr const char* kOcctNormals = "occt";

/// Empty if `deflection` is a fraction of the model's size in (0, 1), else the message,
/// starting with `flag`.
std::string CheckDeflection(const std::string& flag, double deflection);

/// Meshes every object of `file` with OpenCASCADE at `deflection` (relative to its model's
/// diagonal) into *out (per object, for RenderOptions::externalMeshes); `surfaces` are the
/// objects' loaded surfaces, whose patches the meshes must match. False and one line if an
/// object is not a CAD file or its mesh fails.
bool OcctMeshes(const SceneFile& file, const std::vector<std::shared_ptr<const PatchSet>>& surfaces,
                double deflection, std::vector<std::shared_ptr<const MeshNormalSource>>* out,
                std::string* error);

}  // namespace patchlight
