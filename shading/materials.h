// patchlight — shading: named material presets.
//
// The presets illustrate the lecture notes' point about the specular exponent n: a large n gives
// a small, sharp highlight (polished metal), a small n a broad, dull sheen (paper), and ks = 0 no
// highlight at all (matte). Colours are linear RGB.
#pragma once

#include "shading/phong.h"

#include <optional>
#include <span>
#include <string_view>

namespace patchlight {

/// The preset names, in the order --help should list them. "plastic" is Material{}'s default.
std::span<const std::string_view> MaterialPresetNames();

/// The preset called `name` (its Material::name is set to `name`), or nullopt if there is none.
std::optional<Material> FindMaterialPreset(std::string_view name);

}  // namespace patchlight
