// Scene files: JSON → a layer of RenderSettings, materials and objects; and the rules a light
// obeys.
//
// nlohmann-json stays inside render/scene's .cpp files (json_reader.h). Its parse exceptions are
// caught here and turned into the one-line error contract of scene_file.h; nothing is thrown
// past ReadSceneText.

#include "render/scene/scene_file.h"

#include "render/filters.h"
#include "render/limits.h"
#include "render/scene/json_reader.h"
#include "shading/materials.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <sstream>

namespace patchlight {
using detail::Fmt;
using detail::IsZero;
using detail::JoinNames;
using detail::Json;
using detail::JsonReader;
using detail::OneLine;
using detail::PointerToken;
namespace {

// Subdivision schemes an object may name; the same three the model loader accepts.
constexpr std::array<std::string_view, 3> kSchemes = {"catmark", "loop", "bilinear"};

template <size_t N>
bool Contains(const std::array<std::string_view, N>& names, std::string_view name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// Where a number token (as nlohmann quotes it in "number overflow parsing '1e999'") first
// occurs outside a string, as a byte offset; npos if not found. The first such occurrence is
// the one that overflowed: an identical earlier token would have overflowed first.
size_t FindNumberToken(std::string_view text, std::string_view token) {
  bool inString = false;
  auto numberChar = [](char c) {
    return (c >= '0' && c <= '9') || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-';
  };
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (inString) {
      if (c == '\\')
        ++i;  // skip the escaped character
      else if (c == '"')
        inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (text.substr(i, token.size()) == token && (i == 0 || !numberChar(text[i - 1])) &&
               (i + token.size() == text.size() || !numberChar(text[i + token.size()]))) {
      return i;
    }
  }
  return std::string_view::npos;
}

// "line:column" (1-based) of byte offset `pos` in `text`.
std::string LineColumn(std::string_view text, size_t pos) {
  pos = std::min(pos, text.size());
  const size_t line = 1 + std::count(text.begin(), text.begin() + pos, '\n');
  const size_t lineStart = text.rfind('\n', pos == 0 ? std::string_view::npos : pos - 1);
  const size_t column = pos - (lineStart == std::string_view::npos ? 0 : lineStart + 1) + 1;
  return std::to_string(line) + ":" + std::to_string(column);
}

// The scene document, section by section, with JsonReader's checks.
class Reader : public JsonReader {
 public:
  Reader(std::string displayName, std::string baseDir)
      : JsonReader(std::move(displayName)), baseDir_(std::move(baseDir)) {}

  bool ReadImage(const Json& j, SceneFile* s);
  bool ReadRender(const Json& j, SceneFile* s);
  bool ReadCamera(const Json& j, SceneFile* s);
  bool ReadLight(const Json& j, const std::string& path, Light* light);
  bool ReadMaterial(const Json& j, const std::string& path, Material* m);
  bool ReadObject(const Json& j, const std::string& path, ObjectDesc* o);
  bool ReadDocument(const Json& root, SceneFile* s);

 private:
  std::string baseDir_;
};

bool Reader::ReadImage(const Json& j, SceneFile* s) {
  if (!Keys(j, "/image", {"width", "height", "spp", "filter", "filter_width", "seed", "output"}))
    return false;
  RenderSettings& o = s->settings;
  if (j.contains("width") &&
      !Integer(j["width"], "/image/width", &o.width.emplace(), 1, kMaxImageSide))
    return false;
  if (j.contains("height") &&
      !Integer(j["height"], "/image/height", &o.height.emplace(), 1, kMaxImageSide))
    return false;
  if (j.contains("spp") &&
      !Integer(j["spp"], "/image/spp", &o.samplesPerPixel.emplace(), 1, kMaxSamplesPerPixel))
    return false;
  if (j.contains("filter")) {
    if (!String(j["filter"], "/image/filter", &o.filter.emplace())) return false;
    if (!FindReconstructionFilter(*o.filter))
      return Fail("/image/filter", "unknown filter \"" + *o.filter + "\" (expected one of " +
                                       JoinNames(ReconstructionFilterNames()) + ")");
  }
  if (j.contains("filter_width") &&
      !Number(j["filter_width"], "/image/filter_width", &o.filterWidth.emplace(), 0.0, false, 64.0))
    return false;
  if (j.contains("seed")) {
    int64_t seed;
    if (!Integer(j["seed"], "/image/seed", &seed, 0, UINT32_MAX)) return false;
    o.seed = uint32_t(seed);
  }
  if (j.contains("output")) {
    if (!String(j["output"], "/image/output", &o.output.emplace())) return false;
    if (o.output->empty()) return Fail("/image/output", "expected a non-empty path");
  }
  return true;
}

bool Reader::ReadRender(const Json& j, SceneFile* s) {
  if (!Keys(j, "/render",
            {"shading_rate", "tile_size", "threads", "normals", "mesh_level", "max_error",
             "log_scale"}))
    return false;
  RenderSettings& o = s->settings;
  if (j.contains("shading_rate") && !Number(j["shading_rate"], "/render/shading_rate",
                                            &o.shadingRate.emplace(), 0.0, true, 1024.0))
    return false;
  if (j.contains("tile_size") &&
      !Integer(j["tile_size"], "/render/tile_size", &o.tileSize.emplace(), 1, 4096))
    return false;
  if (j.contains("threads") &&
      !Integer(j["threads"], "/render/threads", &o.threads.emplace(), 0, 4096))
    return false;
  // The mesh modes' normal mesh and the error heat map's scale.
  if (j.contains("normals")) {
    std::string name;
    if (!String(j["normals"], "/render/normals", &name)) return false;
    o.meshNormals = ParseNormalMethod(name);
    if (!o.meshNormals)
      return Fail("/render/normals",
                  "unknown method \"" + name +
                      "\" (expected face, uniform, area, angle, max, inv-edge or sqrt-inv-edge)");
  }
  if (j.contains("mesh_level") && !Integer(j["mesh_level"], "/render/mesh_level",
                                           &o.meshLevel.emplace(), 1, kMaxRenderMeshLevel))
    return false;
  if (j.contains("max_error") &&
      !Number(j["max_error"], "/render/max_error", &o.maxErrorDegrees.emplace(), 0.0, false, 180.0))
    return false;
  if (j.contains("log_scale") &&
      !Bool(j["log_scale"], "/render/log_scale", &o.errorLogScale.emplace()))
    return false;
  return true;
}

bool Reader::ReadCamera(const Json& j, SceneFile* s) {
  if (!Keys(j, "/camera",
            {"eye", "target", "up", "fov", "projection", "ortho_height", "keys", "turntable"}))
    return false;
  CameraSettings& c = s->settings.camera;
  if (j.contains("eye") && !Vec3(j["eye"], "/camera/eye", &c.eye.emplace())) return false;
  if (j.contains("target") && !Vec3(j["target"], "/camera/target", &c.target.emplace()))
    return false;
  if (j.contains("up") && !NonZero(j["up"], "/camera/up", &c.up.emplace())) return false;
  if (j.contains("fov")) {
    if (!Number(j["fov"], "/camera/fov", &c.fovDegrees.emplace())) return false;
    if (!(*c.fovDegrees > 0.0 && *c.fovDegrees < 180.0))
      return Fail("/camera/fov", "expected degrees in (0, 180), got " + Fmt(*c.fovDegrees));
  }
  if (j.contains("projection")) {
    std::string p;
    if (!String(j["projection"], "/camera/projection", &p)) return false;
    if (p == "perspective")
      c.projection = Projection::Perspective;
    else if (p == "orthographic")
      c.projection = Projection::Orthographic;
    else
      return Fail("/camera/projection", "expected \"perspective\" or \"orthographic\"");
  }
  if (j.contains("ortho_height") &&
      !Number(j["ortho_height"], "/camera/ortho_height", &c.orthoHeight.emplace(), 0.0, true))
    return false;
  // The look-at frame must exist: eye ≠ target, up not along the view direction. Only checked
  // when the file writes both eye and target: a target alone is laid over the framing, whose
  // eye is not known yet. A keyed up is checked frame by frame (ResolveFrame).
  if (!detail::ReadCameraPath(*this, j, c, &s->cameraPath)) return false;
  const CameraKeys& keys = s->cameraPath.keys;
  const CameraDesc defaults;
  if (c.eye && c.target && keys.up.Empty()) {
    const glm::dvec3 view = *c.target - *c.eye;
    if (IsZero(view)) return Fail("/camera/target", "the camera's eye and target coincide");
    const glm::dvec3 up = c.up.value_or(defaults.up);
    const double sine = glm::length(glm::cross(glm::normalize(view), glm::normalize(up)));
    if (sine < 1e-9)  // |sin| below 1e-9: the frame's x axis would be pure rounding
      return Fail(c.up ? "/camera/up" : "/camera/target", "up is parallel to the view direction");
  }
  // A camera with an eye, still or keyed, is whole: what it leaves out is CameraDesc's, not the
  // framing's.
  if (c.eye || !keys.eye.Empty()) {
    if (!c.target && keys.target.Empty()) c.target = defaults.target;
    if (!c.up && keys.up.Empty()) c.up = defaults.up;
    if (!c.fovDegrees && keys.fovDegrees.Empty()) c.fovDegrees = defaults.fovDegrees;
    if (!c.projection) c.projection = defaults.projection;
    if (!c.orthoHeight && keys.orthoHeight.Empty()) c.orthoHeight = defaults.orthoHeight;
  }
  return true;
}

bool Reader::ReadLight(const Json& j, const std::string& path, Light* l) {
  if (!j.is_object()) return Fail(path, "expected an object");
  if (!j.contains("type"))
    return Fail(path + "/type", "missing (expected \"point\", \"directional\" or \"spot\")");
  std::string type;
  if (!String(j["type"], path + "/type", &type)) return false;
  *l = Light{};
  if (type == "point") {
    l->type = LightType::Point;
    if (!Keys(j, path, {"type", "position", "intensity", "attenuation"})) return false;
  } else if (type == "directional") {
    l->type = LightType::Directional;
    if (!Keys(j, path, {"type", "direction", "intensity"})) return false;
  } else if (type == "spot") {
    l->type = LightType::Spot;
    if (!Keys(j, path,
              {"type", "position", "direction", "intensity", "attenuation", "cone_angle",
               "cone_delta", "exponent"}))
      return false;
  } else {
    return Fail(path + "/type",
                "expected \"point\", \"directional\" or \"spot\", got \"" + type + "\"");
  }
  if (l->type != LightType::Directional) {
    if (!j.contains("position")) return Fail(path + "/position", "missing (expected [x,y,z])");
    if (!Vec3(j["position"], path + "/position", &l->position)) return false;
  }
  if (l->type != LightType::Point) {
    if (!j.contains("direction")) return Fail(path + "/direction", "missing (expected [x,y,z])");
    if (!Vec3(j["direction"], path + "/direction", &l->direction)) return false;
  }
  if (j.contains("intensity") && !Vec3(j["intensity"], path + "/intensity", &l->intensity))
    return false;
  if (j.contains("attenuation") && !Vec3(j["attenuation"], path + "/attenuation", &l->attenuation))
    return false;
  if (j.contains("cone_angle") && !Number(j["cone_angle"], path + "/cone_angle", &l->coneAngle))
    return false;
  if (j.contains("cone_delta")) {
    if (!Number(j["cone_delta"], path + "/cone_delta", &l->coneDelta)) return false;
  } else {
    l->coneDelta = std::min(l->coneDelta, l->coneAngle);  // the default band fits any cone
  }
  if (j.contains("exponent") && !Number(j["exponent"], path + "/exponent", &l->exponent))
    return false;
  if (std::optional<LightFieldError> e = CheckLight(*l))
    return Fail(path + "/" + e->key, e->message);
  return true;
}

bool Reader::ReadMaterial(const Json& j, const std::string& path, Material* m) {
  if (!Keys(j, path, {"preset", "color", "ka", "kd", "ks", "n", "specular", "specular_color"}))
    return false;
  const std::string name = m->name;
  if (j.contains("preset")) {
    std::string preset;
    if (!String(j["preset"], path + "/preset", &preset)) return false;
    std::optional<Material> base = FindMaterialPreset(preset);
    if (!base)
      return Fail(path + "/preset", "unknown preset \"" + preset + "\" (expected one of " +
                                        JoinNames(MaterialPresetNames()) + ")");
    *m = *base;
    m->name = name;
  }
  if (j.contains("color") && !Colour(j["color"], path + "/color", &m->color)) return false;
  if (j.contains("ka") && !Number(j["ka"], path + "/ka", &m->ka, 0.0, false)) return false;
  if (j.contains("kd") && !Number(j["kd"], path + "/kd", &m->kd, 0.0, false)) return false;
  if (j.contains("ks") && !Number(j["ks"], path + "/ks", &m->ks, 0.0, false)) return false;
  if (j.contains("n") && !Number(j["n"], path + "/n", &m->n, 0.0, false)) return false;
  if (j.contains("specular")) {
    std::string spec;
    if (!String(j["specular"], path + "/specular", &spec)) return false;
    if (spec == "phong")
      m->specular = SpecularModel::Phong;
    else if (spec == "blinn")
      m->specular = SpecularModel::Blinn;
    else
      return Fail(path + "/specular", "expected \"phong\" or \"blinn\", got \"" + spec + "\"");
  }
  if (j.contains("specular_color") &&
      !Colour(j["specular_color"], path + "/specular_color", &m->specularColor))
    return false;
  return true;
}

bool Reader::ReadObject(const Json& j, const std::string& path, ObjectDesc* o) {
  if (!Keys(j, path,
            {"model", "material", "translate", "rotate", "scale", "flip_normals", "scheme"}))
    return false;
  if (!j.contains("model"))
    return Fail(path + "/model", "missing (expected a file path or \"builtin:NAME\")");
  if (!String(j["model"], path + "/model", &o->model)) return false;
  if (o->model.empty() || o->model == "builtin:")
    return Fail(path + "/model", "expected a file path or \"builtin:NAME\"");
  if (!o->model.starts_with("builtin:") && !baseDir_.empty()) {
    const std::filesystem::path p(o->model);
    if (p.is_relative())
      o->model = (std::filesystem::path(baseDir_) / p).lexically_normal().string();
  }
  if (j.contains("material")) {
    if (!String(j["material"], path + "/material", &o->materialName)) return false;
    o->hasMaterial = true;
  }
  if (j.contains("translate") && !Vec3(j["translate"], path + "/translate", &o->translate))
    return false;
  if (j.contains("rotate")) {
    const Json& r = j["rotate"];
    if (!r.is_array() || r.size() != 4 ||
        !std::all_of(r.begin(), r.end(), [](const Json& x) { return x.is_number(); }))
      return Fail(path + "/rotate", "expected an array of 4 numbers [degrees, ax, ay, az]");
    o->rotate =
        glm::dvec4(r[0].get<double>(), r[1].get<double>(), r[2].get<double>(), r[3].get<double>());
    if (IsZero(glm::dvec3(o->rotate.y, o->rotate.z, o->rotate.w)))
      return Fail(path + "/rotate", "the rotation axis (ax, ay, az) must be non-zero");
  }
  if (j.contains("scale")) {
    const Json& sc = j["scale"];
    if (sc.is_number()) {
      o->scale = glm::dvec3(sc.get<double>());
    } else if (sc.is_array() && sc.size() == 3) {
      if (!Vec3(sc, path + "/scale", &o->scale)) return false;
    } else {
      return Fail(path + "/scale", "expected a number or an array of 3 numbers");
    }
    if (o->scale.x == 0.0 || o->scale.y == 0.0 || o->scale.z == 0.0)
      return Fail(path + "/scale", "expected non-zero scale factors");
  }
  if (j.contains("flip_normals") &&
      !Bool(j["flip_normals"], path + "/flip_normals", &o->flipNormals))
    return false;
  if (j.contains("scheme")) {
    if (!String(j["scheme"], path + "/scheme", &o->scheme)) return false;
    if (!Contains(kSchemes, o->scheme))
      return Fail(path + "/scheme",
                  "expected one of " + JoinNames(kSchemes) + ", got \"" + o->scheme + "\"");
  }
  // worldFromObject = T·R·S: scale first, then rotate about the object's origin, then move.
  const glm::dvec3 axis = glm::normalize(glm::dvec3(o->rotate.y, o->rotate.z, o->rotate.w));
  o->worldFromObject = glm::translate(glm::dmat4(1.0), o->translate) *
                       glm::rotate(glm::dmat4(1.0), glm::radians(o->rotate.x), axis) *
                       glm::scale(glm::dmat4(1.0), o->scale);
  return true;
}

bool Reader::ReadDocument(const Json& root, SceneFile* s) {
  if (!Keys(root, "",
            {"image", "render", "camera", "ambient", "lights", "materials", "objects", "mode"}))
    return false;
  // Fixed order, whatever the file's: materials before the objects that name them.
  if (root.contains("image") && !ReadImage(root["image"], s)) return false;
  if (root.contains("render") && !ReadRender(root["render"], s)) return false;
  if (root.contains("camera") && !ReadCamera(root["camera"], s)) return false;
  if (root.contains("ambient")) {
    if (!Colour(root["ambient"], "/ambient", &s->settings.ambient.emplace())) return false;
  }
  if (root.contains("lights")) {
    const Json& lights = root["lights"];
    if (!lights.is_array()) return Fail("/lights", "expected an array of lights");
    // The file chose its lights: an empty array is a deliberately dark (ambient-only) scene,
    // not a request for Render's default lights.
    std::vector<Light>& list = s->settings.lights.emplace();
    for (size_t i = 0; i < lights.size(); ++i) {
      Light l;
      if (!ReadLight(lights[i], "/lights/" + std::to_string(i), &l)) return false;
      list.push_back(l);
    }
  }
  // materials[0] is plastic; the file's own "plastic" replaces it.
  std::map<std::string, int, std::less<>> index{{"plastic", 0}};
  s->materials = {*FindMaterialPreset("plastic")};
  if (root.contains("materials")) {
    const Json& mats = root["materials"];
    if (!mats.is_object()) return Fail("/materials", "expected an object {name: material}");
    for (const auto& [name, value] : mats.items()) {
      const std::string path = "/materials/" + PointerToken(name);
      if (name.empty()) return Fail(path, "a material needs a non-empty name");
      Material m;
      m.name = name;
      if (!ReadMaterial(value, path, &m)) return false;
      if (name == "plastic") {
        s->materials[0] = m;
      } else {
        index[name] = int(s->materials.size());
        s->materials.push_back(m);
      }
    }
  }
  if (root.contains("objects")) {
    const Json& objs = root["objects"];
    if (!objs.is_array()) return Fail("/objects", "expected an array of objects");
    for (size_t i = 0; i < objs.size(); ++i) {
      const std::string path = "/objects/" + std::to_string(i);
      ObjectDesc o;
      if (!ReadObject(objs[i], path, &o)) return false;
      auto it = index.find(o.materialName);
      if (it == index.end()) {
        std::optional<Material> preset = FindMaterialPreset(o.materialName);
        if (!preset)
          return Fail(path + "/material", "unknown material \"" + o.materialName +
                                              "\" (not in /materials and not a preset)");
        it = index.emplace(o.materialName, int(s->materials.size())).first;
        s->materials.push_back(*preset);
      }
      o.material = it->second;
      s->objects.push_back(std::move(o));
    }
  }
  if (root.contains("mode")) {
    std::string mode;
    if (!String(root["mode"], "/mode", &mode)) return false;
    s->settings.mode = ParseRenderMode(mode);
    if (!s->settings.mode)
      return Fail("/mode", "unknown mode \"" + mode + "\" (expected one of " +
                               JoinNames(RenderModeNames()) + ")");
  }
  return true;
}

}  // namespace

std::optional<SceneFile> ReadSceneText(std::string_view text, const std::string& displayName,
                                       const std::string& baseDir, std::string* error) {
  Json root;
  try {
    root = Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    // e.byte counts the characters read, the offending one included: convert to line:column.
    const size_t pos = std::min<size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    // Keep nlohmann's description, drop its "[json.exception...] parse error at ...: " prefix.
    std::string what = e.what();
    const size_t colon = what.find(": ", what.find("parse error"));
    if (colon != std::string::npos) what = what.substr(colon + 2);
    if (error) *error = OneLine(displayName + ":" + LineColumn(text, pos) + ": " + what);
    return std::nullopt;
  } catch (const Json::out_of_range& e) {
    // A number beyond double's range (1e999) is nlohmann's out_of_range 406, which carries no
    // position: find the quoted token in the text instead.
    std::string what = e.what();
    if (const size_t bracket = what.find("] "); bracket != std::string::npos)
      what = what.substr(bracket + 2);
    std::string where;
    const size_t open = what.find('\''), close = what.rfind('\'');
    if (open != std::string::npos && close > open) {
      const size_t pos =
          FindNumberToken(text, std::string_view(what).substr(open + 1, close - open - 1));
      if (pos != std::string_view::npos) where = ":" + LineColumn(text, pos);
    }
    if (error) *error = OneLine(displayName + where + ": " + what + " (expected a finite number)");
    return std::nullopt;
  } catch (const Json::exception& e) {
    // Nothing else is documented for parse(); should anything come, it is still bad input.
    if (error) *error = OneLine(displayName + ": " + e.what());
    return std::nullopt;
  }
  SceneFile scene;
  Reader reader(displayName, baseDir);
  if (!reader.ReadDocument(root, &scene)) {
    if (error) *error = reader.Error();
    return std::nullopt;
  }
  return scene;
}

std::optional<SceneFile> ReadSceneFile(const std::string& path, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (error) *error = path + ": cannot open the scene file";
    return std::nullopt;
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    if (error) *error = path + ": cannot read the scene file";
    return std::nullopt;
  }
  const std::string baseDir = std::filesystem::path(path).parent_path().string();
  return ReadSceneText(text.str(), path, baseDir, error);
}

std::optional<LightFieldError> CheckLight(const Light& l) {
  auto nonNegative = [](glm::vec3 c) { return c.r >= 0.0f && c.g >= 0.0f && c.b >= 0.0f; };
  if (!nonNegative(l.intensity)) return LightFieldError{"intensity", "expected 3 numbers ≥ 0"};
  if (l.type != LightType::Point && glm::length(l.direction) == 0.0f)
    return LightFieldError{"direction", "expected a non-zero vector"};
  if (l.type != LightType::Directional && !AttenuationValid(l.attenuation))
    return LightFieldError{"attenuation",
                           "expected [a,b,c] with a + b·q + c·q² > 0 for every distance q ≥ 0"};
  if (l.type == LightType::Spot) {
    if (!(l.coneAngle > 0.0f && l.coneAngle < 180.0f))
      return LightFieldError{"cone_angle", "expected degrees in (0, 180), got " + Fmt(l.coneAngle)};
    if (!(l.coneDelta >= 0.0f && l.coneDelta <= l.coneAngle))
      return LightFieldError{"cone_delta", "expected degrees in [0, cone_angle = " +
                                               Fmt(l.coneAngle) + "], got " + Fmt(l.coneDelta)};
    if (!(l.exponent >= 0.0f))
      return LightFieldError{"exponent", "expected a number ≥ 0, got " + Fmt(l.exponent)};
  }
  return std::nullopt;
}

std::span<const std::string_view> FilterNames() {
  return ReconstructionFilterNames();
}

}  // namespace patchlight
