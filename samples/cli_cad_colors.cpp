// CAD colours as materials: one object per colour group of a coloured CAD model.
#include "samples/cli_cad_colors.h"

#include "surfaces/cad_reader.h"

namespace patchlight {

CadColoredScene ApplyCadColors(const RenderSettings& settings, const SceneFile& file,
                               const std::vector<LoadedModel>& models) {
  CadColoredScene out{.file = file, .surfaces = {}};
  std::vector<Material>& materials = out.file.materials;
  std::vector<ObjectDesc>& objects = out.file.objects;
  objects.clear();
  if (materials.empty()) materials.push_back(Material{});  // Scene{}'s material 0
  for (size_t i = 0; i < file.objects.size() && i < models.size(); ++i) {
    const ObjectDesc& desc = file.objects[i];
    const LoadedModel& model = models[i];
    const bool named = desc.hasMaterial || settings.material.has_value();
    if (named || !model.cad || model.cad->colorGroups.empty()) {
      objects.push_back(desc);
      out.surfaces.push_back(model.surface);
      continue;
    }
    const Material base = materials.at(desc.material);
    for (const CadColorGroup& group : model.cad->colorGroups) {
      ObjectDesc part = desc;
      if (group.color) {
        Material m = base;
        m.color = *group.color;
        materials.push_back(m);
        part.material = static_cast<int>(materials.size()) - 1;
      }
      objects.push_back(part);
      out.surfaces.push_back(group.surface);
    }
  }
  return out;
}

}  // namespace patchlight
