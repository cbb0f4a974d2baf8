// libFuzzer target: the scene (JSON) reader on arbitrary bytes.
//
// Properties beyond "no crash, no sanitizer report, no exception": a failure comes with a
// one-line message naming the source; a success stays within the documented render limits.
#include "render/limits.h"
#include "render/scene/scene_file.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace patchlight;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::string error;
  std::optional<SceneFile> scene = ReadSceneText(text, "fuzz.json", "base", &error);
  if (!scene) {
    if (!error.starts_with("fuzz.json") || error.find('\n') != std::string::npos) std::abort();
    return 0;
  }
  const RenderSettings& o = scene->settings;
  auto within = [](std::optional<int> v, int hi) { return !v || (*v >= 1 && *v <= hi); };
  if (!within(o.width, kMaxImageSide) || !within(o.height, kMaxImageSide) ||
      !within(o.samplesPerPixel, kMaxSamplesPerPixel))
    std::abort();
  for (const ObjectDesc& object : scene->objects) {
    if (object.material < 0 || size_t(object.material) >= scene->materials.size()) std::abort();
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r)
        if (!std::isfinite(object.worldFromObject[c][r])) std::abort();
  }
  // Key tracks: one frame per value, frames strictly increasing within [0, kMaxFrame].
  auto ordered = [](const auto& track) {
    if (track.frames.size() != track.values.size()) return false;
    for (size_t i = 0; i < track.frames.size(); ++i)
      if (track.frames[i] < (i == 0 ? 0 : track.frames[i - 1] + 1) || track.frames[i] > kMaxFrame)
        return false;
    return true;
  };
  const CameraKeys& keys = scene->cameraPath.keys;
  if (!ordered(keys.eye) || !ordered(keys.target) || !ordered(keys.up) ||
      !ordered(keys.fovDegrees) || !ordered(keys.orthoHeight))
    std::abort();
  if (scene->cameraPath.turntable && !keys.Empty()) std::abort();
  return 0;
}
