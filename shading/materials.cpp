// Material presets. Each row says what it shows about the Phong model's coefficients.

#include "shading/materials.h"

#include <array>

namespace patchlight {
namespace {

struct Preset {
  std::string_view name;
  Material material;
};

// Built on first use from designated initializers, so the field defaults stay those of Material.
const std::array<Preset, 4>& Presets() {
  static const std::array<Preset, 4> kPresets = {{
      // Polished gold: a large exponent keeps the highlight tight, and the specular colour is
      // the metal's own (metals tint their reflections; dielectrics do not).
      {"metal", Material{.name = "metal",
                         .color = {0.85f, 0.62f, 0.25f},
                         .ka = 0.05f,
                         .kd = 0.35f,
                         .ks = 0.8f,
                         .n = 200.0f,
                         .specular = SpecularModel::Phong,
                         .specularColor = {1.0f, 0.82f, 0.45f}}},
      // The default: grey with a white, moderately sharp highlight.
      {"plastic", Material{.name = "plastic"}},
      // Paper: a small exponent spreads a weak highlight over most of the lit side.
      {"paper", Material{.name = "paper",
                         .color = {0.92f, 0.9f, 0.85f},
                         .ka = 0.1f,
                         .kd = 0.8f,
                         .ks = 0.15f,
                         .n = 3.0f,
                         .specular = SpecularModel::Phong,
                         .specularColor = {1.0f, 1.0f, 1.0f}}},
      // Matte: pure Lambert, ks = 0.
      {"matte", Material{.name = "matte",
                         .color = {0.8f, 0.8f, 0.8f},
                         .ka = 0.1f,
                         .kd = 0.85f,
                         .ks = 0.0f,
                         .n = 1.0f,
                         .specular = SpecularModel::Phong,
                         .specularColor = {1.0f, 1.0f, 1.0f}}},
  }};
  return kPresets;
}

}  // namespace

std::span<const std::string_view> MaterialPresetNames() {
  static constexpr std::array<std::string_view, 4> kNames = {"metal", "plastic", "paper", "matte"};
  return kNames;
}

std::optional<Material> FindMaterialPreset(std::string_view name) {
  for (const Preset& preset : Presets()) {
    if (preset.name == name) return preset.material;
  }
  return std::nullopt;
}

}  // namespace patchlight
