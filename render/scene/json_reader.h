// patchlight — render/scene: the JSON walking shared by the scene-file readers (internal).
//
// Included only by render/scene's .cpp files, so nlohmann-json stays out of the public headers.
// JsonReader checks one value at a time against what the scene file's reference
// (scene_file.h) says, and keeps the first failure as the one-line message of the error
// contract: `scene.json: /lights/2/position: expected an array of 3 numbers`.
#pragma once

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>

namespace patchlight {
struct CameraPath;
struct CameraSettings;
}  // namespace patchlight

namespace patchlight::detail {

// Keys keep their file order, so materials are numbered as written.
using Json = nlohmann::ordered_json;

template <typename Range>
inline std::string JoinNames(const Range& names) {
  std::string out;
  for (std::string_view n : names) out += (out.empty() ? "" : ", ") + std::string(n);
  return out;
}

inline std::string Fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

inline bool IsZero(glm::dvec3 v) {
  return v.x == 0.0 && v.y == 0.0 && v.z == 0.0;
}

// JSON Pointer escaping (RFC 6901): '~' → "~0", '/' → "~1".
inline std::string PointerToken(std::string_view key) {
  std::string out;
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

// Messages are one line: a string from the file may hold escaped control characters ("\n",
// "\u001b"), which must not break the line or reach a terminal; each becomes '?'.
inline std::string OneLine(std::string s) {
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return s;
}

// Checks JSON values one at a time; the first failure is kept, later calls return false at once.
class JsonReader {
 public:
  explicit JsonReader(std::string displayName) : name_(std::move(displayName)) {}

  const std::string& Error() const { return error_; }

  bool Fail(const std::string& path, const std::string& what) {
    if (error_.empty()) error_ = OneLine(name_ + ": " + (path.empty() ? "/" : path) + ": " + what);
    return false;
  }

  // `j` must be an object whose keys are all in `allowed`.
  bool Keys(const Json& j, const std::string& path,
            std::initializer_list<std::string_view> allowed) {
    if (!j.is_object()) return Fail(path, "expected an object");
    for (const auto& [key, value] : j.items()) {
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        return Fail(path + "/" + PointerToken(key),
                    "unknown key (expected one of " + JoinNames(allowed) + ")");
    }
    return true;
  }

  bool Number(const Json& j, const std::string& path, double* out) {
    if (!j.is_number()) return Fail(path, "expected a number");
    *out = j.get<double>();
    return true;
  }
  bool Number(const Json& j, const std::string& path, float* out) {
    double d = 0.0;
    if (!Number(j, path, &d)) return false;
    if (!std::isfinite(float(d))) return Fail(path, "number out of range, got " + Fmt(d));
    *out = float(d);
    return true;
  }
  // A number with a lower bound (inclusive or strict) and an optional upper bound.
  template <typename T>
  bool Number(const Json& j, const std::string& path, T* out, double lo, bool strict,
              double hi = INFINITY) {
    if (!Number(j, path, out)) return false;
    const double v = double(*out);
    if ((strict ? !(v > lo) : !(v >= lo)) || !(v <= hi)) {
      std::string range = std::string(strict ? "> " : "≥ ") + Fmt(lo);
      if (std::isfinite(hi)) range += " and ≤ " + Fmt(hi);
      return Fail(path, "expected a number " + range + ", got " + Fmt(v));
    }
    return true;
  }
  bool Integer(const Json& j, const std::string& path, int64_t* out, int64_t lo, int64_t hi) {
    if (!j.is_number_integer()) return Fail(path, "expected an integer");
    if (j.is_number_unsigned() && j.get<uint64_t>() > uint64_t(INT64_MAX))
      return Fail(path, "integer out of range");
    *out = j.get<int64_t>();
    if (*out < lo || *out > hi)
      return Fail(path, "expected an integer in [" + std::to_string(lo) + ", " +
                            std::to_string(hi) + "], got " + std::to_string(*out));
    return true;
  }
  bool Integer(const Json& j, const std::string& path, int* out, int64_t lo, int64_t hi) {
    int64_t v;
    if (!Integer(j, path, &v, lo, hi)) return false;
    *out = int(v);
    return true;
  }
  bool String(const Json& j, const std::string& path, std::string* out) {
    if (!j.is_string()) return Fail(path, "expected a string");
    *out = j.get<std::string>();
    return true;
  }
  bool Bool(const Json& j, const std::string& path, bool* out) {
    if (!j.is_boolean()) return Fail(path, "expected true or false");
    *out = j.get<bool>();
    return true;
  }
  bool Vec3(const Json& j, const std::string& path, glm::dvec3* out) {
    if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() ||
        !j[2].is_number())
      return Fail(path, "expected an array of 3 numbers");
    *out = glm::dvec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
    return true;
  }
  bool Vec3(const Json& j, const std::string& path, glm::vec3* out) {
    glm::dvec3 d;
    if (!Vec3(j, path, &d)) return false;
    const glm::vec3 f(d);
    if (!std::isfinite(f.x) || !std::isfinite(f.y) || !std::isfinite(f.z))
      return Fail(path, "numbers out of range");
    *out = f;
    return true;
  }
  bool Colour(const Json& j, const std::string& path, glm::vec3* out) {
    if (!Vec3(j, path, out)) return false;
    if (out->r < 0.0f || out->g < 0.0f || out->b < 0.0f)
      return Fail(path, "expected 3 numbers ≥ 0 (linear RGB)");
    return true;
  }
  bool NonZero(const Json& j, const std::string& path, glm::dvec3* out) {
    if (!Vec3(j, path, out)) return false;
    if (IsZero(*out)) return Fail(path, "expected a non-zero vector");
    return true;
  }

 private:
  std::string name_;
  std::string error_;
};

/// Reads the animation blocks of the scene file's `camera` object, `keys` and `turntable`
/// (camera_path_reader.cpp), into `path`; `still` holds the camera's parts given outside them,
/// which the keys must not give again. Fails through `reader`.
bool ReadCameraPath(JsonReader& reader, const Json& camera, const CameraSettings& still,
                    CameraPath* path);

}  // namespace patchlight::detail
