// patchlight — render/scene: animated cameras, and what a frame of an animation renders.
//
// A scene file's camera may be animated by keys (values of eye, target, up, fov and
// ortho_height at given frames) or by a turntable (N frames around the model). A frame is an
// integer in [0, kMaxFrame]; frame f of a scene depends only on the scene, f and the seed:
//
//   - keyed parts: each part (eye, target, up, fov, ortho_height) is its own track through the
//     keys that give it, a piecewise cubic Hermite curve with PCHIP tangents (Fritsch–Carlson
//     monotone, per coordinate): C1, through every key bit for bit, never beyond the keys on
//     either side in any coordinate (so a fov between two keys stays between them), and held
//     at the first and last key outside their range;
//   - turntable: the eye orbits the target about the up axis, right-handed, by 360°·f/N from
//     `start`; frame N is frame 0, and the distance to the target is the resolved camera's;
//   - the sample jitter: RenderOptions::seed becomes FrameSeed(seed, f), which is the seed
//     itself at frame 0, so a render without frames (frame 0) is what it always was, and
//     distinct frames of one seed get distinct jitter (noise does not stand still on the
//     screen while the model turns).
#pragma once

#include "render/scene/render_settings.h"
#include "render/scene/scene.h"

#include <glm/ext/vector_double1.hpp>
#include <glm/vec3.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace patchlight {

struct SceneFile;

/// Largest frame number (of --frames, keys and turntables): nine digits, far beyond any
/// animation, and frame arithmetic stays well inside int.
inline constexpr int kMaxFrame = 999'999'999;

/// One animated camera part: its values at key frames, frames strictly increasing.
template <int N>
struct KeyTrack {
  std::vector<int> frames;
  std::vector<glm::vec<N, double>> values;

  bool Empty() const { return frames.empty(); }
};

/// The keyed parts of a camera; a part with no keys is not animated.
struct CameraKeys {
  KeyTrack<3> eye, target, up;
  KeyTrack<1> fovDegrees, orthoHeight;

  bool Empty() const {
    return eye.Empty() && target.Empty() && up.Empty() && fovDegrees.Empty() && orthoHeight.Empty();
  }
};

/// N frames around the model: the eye orbits the target about the up axis.
struct Turntable {
  int frames = 1;             ///< N ≥ 1: frame N looks like frame 0
  double startDegrees = 0.0;  ///< azimuth added at every frame (frame 0 is the camera turned by it)
  /// Elevation of the eye above the plane through the target normal to up, in [-89, 89]
  /// degrees; unset keeps the resolved camera's.
  std::optional<double> elevationDegrees;
};

/// A scene file's camera animation: keys or a turntable, or neither (a still camera).
struct CameraPath {
  CameraKeys keys;
  std::optional<Turntable> turntable;

  bool Animated() const { return !keys.Empty() || turntable.has_value(); }
};

/// The value of `track` at time t (a frame, or between frames): the key's value, bit for bit,
/// at a key frame; the first or last key's before or after them; the PCHIP cubic between.
/// `track` must not be empty.
template <int N>
glm::vec<N, double> EvaluateTrack(const KeyTrack<N>& track, double t);

/// The keyed parts at time t as a layer of camera settings (the parts without keys unset).
CameraSettings KeyedCameraAt(const CameraKeys& keys, double t);

/// `base` turned for frame `frame` of `turntable` (see the top of this file). `base` must have
/// eye ≠ target and the view not along up.
CameraDesc TurntableCamera(const CameraDesc& base, const Turntable& turntable, int frame);

/// The seed of frame `frame`'s sample jitter: seed XOR a bijective 32-bit mix of the frame
/// (murmur3's finalizer, which maps 0 to 0): `seed` itself at frame 0, distinct seeds for
/// distinct frames.
uint32_t FrameSeed(uint32_t seed, int frame);

/// What frame `frame` of the scene `file` renders: the file's settings, its camera path at the
/// frame laid over them (a command-line camera part beats a keyed one, as layers do), `over` on
/// top, resolved (render_settings.h) with `surfaces` (surfaces[i] is file.objects[i]'s model);
/// then the turntable, if any, turns the resolved (or framed) camera, and the seed becomes
/// FrameSeed(seed, frame). Frame 0 of a scene without animation is exactly Resolve's render.
/// An animated camera whose look-at frame does not exist at `frame` (eye = target, or up along
/// the view) is an error: empty optional and one line naming `sceneName` and the frame.
std::optional<ResolvedRender> ResolveFrame(
    const SceneFile& file, const std::string& sceneName, const RenderSettings& over,
    std::span<const std::shared_ptr<const PatchSet>> surfaces, int frame, std::string* error);

}  // namespace patchlight
