// The scene file's camera animation blocks: `keys` and `turntable` (scene_file.h lists them).
#include "render/scene/camera_path.h"
#include "render/scene/json_reader.h"

#include <string>

namespace patchlight::detail {
namespace {

// "[lo, kMaxFrame]", for messages.
std::string FrameRange(int lo) {
  std::string range = "[";
  range += std::to_string(lo);
  range += ", ";
  range += std::to_string(kMaxFrame);
  return range + "]";
}

// A key's value of one camera part, appended to the part's track.
template <int N>
void Append(KeyTrack<N>* track, int frame, glm::vec<N, double> value) {
  track->frames.push_back(frame);
  track->values.push_back(value);
}

bool ReadKey(JsonReader& r, const Json& k, const std::string& path, const CameraSettings& still,
             int frame, CameraKeys* keys) {
  // A part is still (outside the keys) or keyed, never both: which one wins would be a guess.
  auto stillToo = [&](const char* name, bool givenStill) {
    return givenStill && !r.Fail(path + "/" + name,
                                 std::string(name) +
                                     " is also given outside the keys (a part is either still or "
                                     "keyed)");
  };
  glm::dvec3 v;
  if (k.contains("eye")) {
    if (stillToo("eye", still.eye.has_value()) || !r.Vec3(k["eye"], path + "/eye", &v))
      return false;
    Append(&keys->eye, frame, v);
  }
  if (k.contains("target")) {
    if (stillToo("target", still.target.has_value()) || !r.Vec3(k["target"], path + "/target", &v))
      return false;
    Append(&keys->target, frame, v);
  }
  if (k.contains("up")) {
    if (stillToo("up", still.up.has_value()) || !r.NonZero(k["up"], path + "/up", &v)) return false;
    Append(&keys->up, frame, v);
  }
  double x = 0.0;
  if (k.contains("fov")) {
    if (stillToo("fov", still.fovDegrees.has_value()) || !r.Number(k["fov"], path + "/fov", &x))
      return false;
    if (!(x > 0.0 && x < 180.0))
      return r.Fail(path + "/fov", "expected degrees in (0, 180), got " + Fmt(x));
    Append(&keys->fovDegrees, frame, glm::dvec1(x));
  }
  if (k.contains("ortho_height")) {
    if (stillToo("ortho_height", still.orthoHeight.has_value()) ||
        !r.Number(k["ortho_height"], path + "/ortho_height", &x, 0.0, true))
      return false;
    Append(&keys->orthoHeight, frame, glm::dvec1(x));
  }
  return true;
}

bool ReadKeys(JsonReader& r, const Json& j, const CameraSettings& still, CameraKeys* keys) {
  if (!j.is_array() || j.empty())
    return r.Fail("/camera/keys",
                  "expected a non-empty array of keys {frame, eye, target, up, fov, "
                  "ortho_height}");
  int previous = -1;
  for (size_t i = 0; i < j.size(); ++i) {
    const std::string path = "/camera/keys/" + std::to_string(i);
    const Json& k = j[i];
    if (!r.Keys(k, path, {"frame", "eye", "target", "up", "fov", "ortho_height"})) return false;
    if (!k.contains("frame"))
      return r.Fail(path + "/frame",
                    "missing (expected the key's frame, an integer in " + FrameRange(0) + ")");
    int frame = 0;
    if (!r.Integer(k["frame"], path + "/frame", &frame, 0, kMaxFrame)) return false;
    if (frame <= previous)
      return r.Fail(path + "/frame", "expected frames in increasing order, got " +
                                         std::to_string(frame) + " after " +
                                         std::to_string(previous));
    previous = frame;
    if (k.size() == 1)
      return r.Fail(path,
                    "the key gives only its frame (expected eye, target, up, fov or "
                    "ortho_height too)");
    if (!ReadKey(r, k, path, still, frame, keys)) return false;
  }
  return true;
}

bool ReadTurntable(JsonReader& r, const Json& j, Turntable* t) {
  const std::string path = "/camera/turntable";
  if (!r.Keys(j, path, {"frames", "start", "elevation"})) return false;
  if (!j.contains("frames"))
    return r.Fail(path + "/frames", "missing (expected the frames of a full turn, an integer in " +
                                        FrameRange(1) + ")");
  if (!r.Integer(j["frames"], path + "/frames", &t->frames, 1, kMaxFrame)) return false;
  if (j.contains("start") && !r.Number(j["start"], path + "/start", &t->startDegrees)) return false;
  // ±89°: at ±90° the view would run along up, and the look-at frame would not exist.
  if (j.contains("elevation") && !r.Number(j["elevation"], path + "/elevation",
                                           &t->elevationDegrees.emplace(), -89.0, false, 89.0))
    return false;
  return true;
}

}  // namespace

bool ReadCameraPath(JsonReader& r, const Json& camera, const CameraSettings& still,
                    CameraPath* path) {
  if (camera.contains("keys") && camera.contains("turntable"))
    return r.Fail("/camera/turntable", "a camera has keys or a turntable, not both");
  if (camera.contains("keys") && !ReadKeys(r, camera["keys"], still, &path->keys)) return false;
  if (camera.contains("turntable") &&
      !ReadTurntable(r, camera["turntable"], &path->turntable.emplace()))
    return false;
  return true;
}

}  // namespace patchlight::detail
