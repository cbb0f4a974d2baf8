// patchlight render: CAD colours as materials. A CAD file whose faces carry colours (STEP and
// IGES through XDE, surfaces/cad_reader.h) becomes one scene object per colour, each with the
// material it would have had with its colour replaced by the face colour (linear RGB, as the
// reader gives it; the material's ka, kd, ks, n and specular colour stay).
//
// Precedence: a material the user names wins over the file's colours. An object of a scene file
// that names its material, or a --material (or a scene file's top-level material) that applies
// to every object naming none, renders as given. CAD colours colour only the objects for which
// nobody named a material. Faces without a colour keep the uncoloured material. Models without
// colours stay one object, exactly as before.
#pragma once

#include "render/scene/render_settings.h"
#include "render/scene/scene_file.h"
#include "surfaces/model_loader.h"

#include <memory>
#include <vector>

namespace patchlight {

/// The scene file after the split: its materials and objects (file.objects[i] is surfaces[i]'s),
/// everything else as it was.
struct CadColoredScene {
  SceneFile file;
  std::vector<std::shared_ptr<const PatchSet>> surfaces;
};

/// Splits file.objects[i] (whose model is models[i]) by CAD colour where the rules above let
/// the colours apply.
CadColoredScene ApplyCadColors(const RenderSettings& settings, const SceneFile& file,
                               const std::vector<LoadedModel>& models);

}  // namespace patchlight
