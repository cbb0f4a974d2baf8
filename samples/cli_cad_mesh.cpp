// OpenCASCADE's mesh of the CAD objects as the mesh modes' normal source.
#include "samples/cli_cad_mesh.h"

#include "surfaces/cad_mesh.h"

#include <cstdio>

namespace patchlight {

std::string CheckDeflection(const std::string& flag, double deflection) {
  if (deflection > 0.0 && deflection < 1.0) return "";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", deflection);
  return flag + ": expected a fraction of the model's size in (0, 1), got " + buffer;
}

bool OcctMeshes(const SceneFile& file, const std::vector<std::shared_ptr<const PatchSet>>& surfaces,
                double deflection, std::vector<std::shared_ptr<const MeshNormalSource>>* out,
                std::string* error) {
  *error = CheckDeflection("--deflection", deflection);
  if (!error->empty()) return false;
  out->assign(file.objects.size(), nullptr);
  for (size_t o = 0; o < file.objects.size() && o < surfaces.size(); ++o) {
    const std::string& path = file.objects[o].model;
    if (!IsCadFileName(path)) {
      *error = "--normals occt: " + path +
               " is not a CAD file (.step, .stp, .iges, .igs, .brep): only those have "
               "OpenCASCADE's mesh";
      return false;
    }
    // The reader is deterministic: this second reading gives the patches already loaded, in the
    // same order, with the face of each (checked by the count).
    std::optional<CadModel> model = ReadCadFile(path, CadReadOptions{}, error);
    if (!model) return false;
    if (model->surface->NumPatches() != surfaces[o]->NumPatches()) {
      *error = path + ": a second reading gave " + std::to_string(model->surface->NumPatches()) +
               " patches, not " + std::to_string(surfaces[o]->NumPatches());
      return false;
    }
    std::optional<std::vector<CadMeshData>> meshes =
        MeshCadFile(path, CadMeshOptions{.deflections = {deflection}}, error);
    if (!meshes) return false;
    (*out)[o] = std::make_shared<const CadMeshNormals>(*model, std::move(meshes->front()));
  }
  return true;
}

}  // namespace patchlight
