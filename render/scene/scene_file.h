// patchlight — render/scene: scene files (JSON).
//
// A scene file gives one layer of RenderSettings (render/scene/render_settings.h: the command
// line's layer goes on top), materials and objects. It does not load models: each object keeps
// its model reference ("builtin:NAME", or a path resolved against the scene file's folder) for
// the caller to load, so this file knows nothing of model formats.
//
// Error contract: a reader returns an empty optional and sets *error to one line, which names the
// file and the JSON Pointer of the offending value, `scene.json: /lights/2/position: expected an
// array of 3 numbers`, or for a JSON syntax error the file, line and column, `scene.json:4:17:
// syntax error ...`. Unknown keys are errors (a misspelt key must not be silently ignored). Nothing
// here throws.
//
// Keys (angles in degrees, colours linear RGB):
//   image:     width, height (1..kMaxImageSide), spp (1..kMaxSamplesPerPixel; render/limits.h),
//              filter (a ReconstructionFilters() name), filter_width (≥ 0 pixels, 0 = the filter's
//              own), seed (≥ 0), output (a path, kept as written: relative to the working
//              directory, like -o)
//   render:    shading_rate (> 0 pixels: the longest micropolygon edge, default 4),
//              tile_size (≥ 1), threads (≥ 0, 0 = all cores),
//              normals (a NormalMethodName, the mesh modes' method), mesh_level
//              (1..kMaxRenderMeshLevel cells per patch edge), max_error (degrees ≥ 0, 0 = the
//              largest visible; error mode), log_scale (bool; error mode)
//   camera:    eye, target, up ([x,y,z]), fov (0 < fov < 180), projection
//              ("perspective" | "orthographic"), ortho_height (> 0). A camera that gives
//              an eye is whole: the parts it leaves out are CameraDesc{}'s, and the layer holds
//              them. Without an eye, the layer holds only the parts given, and the rest are
//              framed (Resolve). eye ≠ target and up not along the view are checked when the
//              file writes both eye and target.
//              Animation (render/scene/camera_path.h), either of:
//              keys: [{frame (integer in [0, kMaxFrame], strictly increasing), and any of eye,
//              target, up, fov, ortho_height}], each part keyed by the keys that give it and
//              then not given outside them (a keyed eye makes the camera whole, like an eye);
//              turntable: {frames (N in [1, kMaxFrame]: a full turn), start (degrees, default
//              0), elevation (degrees in [-89, 89], default the camera's)}, about the target and
//              up of the camera the other parts and the framing resolve to
//   ambient:   [r,g,b] ≥ 0
//   lights:    [{type: point|directional|spot, position, direction (non-zero), intensity
//              ([r,g,b] ≥ 0), attenuation ([a,b,c], a + b·q + c·q² > 0 for all q ≥ 0),
//              cone_angle (0, 180), cone_delta [0, cone_angle], exponent ≥ 0}]; each type takes
//              only the keys it uses
//   materials: {NAME: {preset (a preset name, the base), color, ka, kd, ks, n (≥ 0),
//              specular ("phong" | "blinn"), specular_color}}
//   objects:   [{model (required), material (a name from materials, or a preset), translate
//              [x,y,z], rotate [deg, ax, ay, az], scale s | [sx,sy,sz] (non-zero; negative
//              mirrors), flip_normals (bool), scheme ("catmark" | "loop" | "bilinear")}],
//              placed by worldFromObject = T·R·S
//   mode:      one of RenderModeNames()
#pragma once

#include "render/image.h"
#include "render/options.h"
#include "render/scene/camera_path.h"
#include "render/scene/render_settings.h"
#include "render/scene/scene.h"
#include "shading/phong.h"

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace patchlight {

/// A parsed scene file: its layer of settings, its materials and its objects.
struct SceneFile {
  /// What the file gives, and nothing else (see render/scene/render_settings.h for the layers).
  RenderSettings settings;
  /// [0] is "plastic" (the file's own, if it defines one) and the material of objects that
  /// name none; then the file's materials in file order; then any preset an object names.
  std::vector<Material> materials{Material{}};
  /// Models are the caller's to load.
  std::vector<ObjectDesc> objects;
  /// The camera's keys or turntable, if animated (ResolveFrame applies it).
  CameraPath cameraPath;
};

/// Reads and parses the scene file at `path`; model paths resolve against its folder, and
/// errors name it as given.
std::optional<SceneFile> ReadSceneFile(const std::string& path, std::string* error);

/// Parses scene text. `displayName` prefixes error messages; relative model paths resolve
/// against `baseDir` (empty: left as written).
std::optional<SceneFile> ReadSceneText(std::string_view text, const std::string& displayName,
                                       const std::string& baseDir, std::string* error);

/// A light's first field outside its documented range: the field's scene-file key
/// ("direction", "cone_angle", ...) and what was expected.
struct LightFieldError {
  std::string key;
  std::string message;
};

/// Checks `light` as a scene file's lights are checked: intensity ≥ 0, a non-zero direction
/// (directional and spot), attenuation positive at every distance (point and spot), and for a
/// spot cone_angle in (0, 180), cone_delta in [0, cone_angle], exponent ≥ 0. The command line's
/// --light obeys the same rules through this function.
std::optional<LightFieldError> CheckLight(const Light& light);

/// The reconstruction filter names a scene or --filter may give: ReconstructionFilterNames()
/// of render/filters.h (OpenImageIO 2.4's Filter2D names, aliases included).
std::span<const std::string_view> FilterNames();

}  // namespace patchlight
