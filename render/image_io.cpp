// Image output (and raw input for tests) through OpenImageIO, with atomic replacement.
#include "render/image_io.h"

#include "render/sample_shading.h"
#include "render/scene_file.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <sstream>
#include <system_error>
#include <type_traits>

namespace patchlight {
namespace {

namespace fs = std::filesystem;

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

// A temporary name beside the target, unique per process and call, keeping the extension.
std::string TempPath(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  // Appended, not "." + ...: GCC 12's -Wrestrict misfires on a literal + std::string&& chain.
  std::string name = ".";
  name.append(target.stem().string())
      .append(".tmp")
      .append(std::to_string(getpid()))
      .append("-")
      .append(std::to_string(counter++))
      .append(target.extension().string());
  return (target.parent_path() / name).string();
}

// sRGB transfer (IEC 61966-2-1): 12.92·c for c ≤ 0.0031308, else 1.055·c^(1/2.4) − 0.055;
// input clamped to [0,1] first.
float SrgbEncode(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

// 8-bit sRGB by table: the code of a linear value c is the number of decision levels
// t_k = decode((k − ½)/255), k = 1..255, at or below c (decode: e/12.92 for e ≤ 0.04045, else
// ((e + 0.055)/1.055)^2.4) — the rounding of round(255·SrgbEncode(c)), in 8 comparisons
// instead of a pow per channel (the pow was most of an 8-bit PNG's write time).
class Srgb8Table {
 public:
  Srgb8Table() {
    for (int k = 1; k <= 255; ++k) {
      const double e = (k - 0.5) / 255.0;
      levels_[size_t(k - 1)] = float(e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4));
    }
  }
  uint8_t operator()(float c) const {
    if (!(c > 0.0f)) return 0;  // also NaN, which never reaches here by contract
    return uint8_t(std::upper_bound(levels_.begin(), levels_.end(), c) - levels_.begin());
  }

 private:
  std::array<float, 255> levels_{};
};

// One strip of the 8/16-bit formats: un-premultiply (c/α, 0 where α = 0), sRGB-encode the
// colour (16-bit: the formula; 8-bit: the table, same rounding), keep alpha linear, round to
// the nearest code.
template <typename T>
void EncodeStrip(const float* rgba, size_t pixels, const Srgb8Table& table, T* out) {
  constexpr float kMax = float(std::numeric_limits<T>::max());
  for (size_t p = 0; p < pixels; ++p) {
    const float* in = rgba + p * 4;
    const float a = std::clamp(in[3], 0.0f, 1.0f);
    for (int c = 0; c < 3; ++c) {
      const float straight = a > 0.0f ? in[c] / a : 0.0f;
      if constexpr (sizeof(T) == 1)
        out[p * 4 + c] = table(straight);
      else
        out[p * 4 + c] = T(SrgbEncode(straight) * kMax + 0.5f);
    }
    out[p * 4 + 3] = T(a * kMax + 0.5f);
  }
}

std::string AttributeText(const ImageAttribute& a) {
  return std::visit(
      [](const auto& v) -> std::string {
        using V = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<V, std::string>) {
          return v;
        } else if constexpr (std::is_same_v<V, glm::vec3>) {
          std::ostringstream s;
          s << v.x << " " << v.y << " " << v.z;
          return s.str();
        } else {
          std::ostringstream s;
          s << v;
          return s.str();
        }
      },
      a.value);
}

// Typed where the format keeps types (EXR), as text otherwise.
void SetAttribute(OIIO::ImageSpec& spec, const ImageAttribute& a, bool typed) {
  if (!typed) {
    spec.attribute(a.name, AttributeText(a));
    return;
  }
  std::visit(
      [&](const auto& v) {
        using V = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<V, glm::vec3>) {
          spec.attribute(a.name, OIIO::TypeVector, &v.x);
        } else {
          spec.attribute(a.name, v);
        }
      },
      a.value);
}

}  // namespace

bool IsFloatImagePath(const std::string& path) {
  return Lower(fs::path(path).extension().string()) == ".exr";
}

bool WriteImage(const std::string& path, const Image& image, const ImageMetadata& metadata,
                std::string* error) {
  return WriteImage(path, image, metadata, ImageWriteOptions{}, error);
}

bool WriteImage(const std::string& path, const Image& image, const ImageMetadata& metadata,
                const ImageWriteOptions& options, std::string* error) {
  auto fail = [&](const std::string& m) {
    if (error) *error = path + ": " + m;
    return false;
  };
  const fs::path target(path);
  const std::string ext = Lower(target.extension().string());
  std::string format;
  if (ext == ".png") {
    format = "png";
  } else if (ext == ".tif" || ext == ".tiff") {
    format = "tiff";
  } else if (ext == ".exr") {
    format = "openexr";
  } else {
    return fail("unknown image extension '" + target.extension().string() +
                "' (expected .png, .exr, .tif or .tiff)");
  }
  const bool isFloat = format == "openexr";
  const size_t pixels = size_t(std::max(image.width, 0)) * size_t(std::max(image.height, 0));
  if (image.width < 1 || image.height < 1 || image.rgba.size() != pixels * 4)
    return fail("image has no pixels or the wrong number of values");
  const size_t naov = image.aovChannels.size();
  if (image.aov.size() != pixels * naov)
    return fail("image has the wrong number of AOV values for its " + std::to_string(naov) +
                " AOV channels");
  if (naov > 0 && !isFloat)
    return fail("AOV channels need an .exr output (" + format + " holds only RGBA)");
  if (!isFloat && options.bits != 8 && options.bits != 16)
    return fail("expected 8 or 16 bits per channel, got " + std::to_string(options.bits));

  const int nch = 4 + int(naov);
  const OIIO::TypeDesc pixelType = isFloat              ? OIIO::TypeDesc::FLOAT
                                   : options.bits == 16 ? OIIO::TypeDesc::UINT16
                                                        : OIIO::TypeDesc::UINT8;
  OIIO::ImageSpec spec(image.width, image.height, nch, pixelType);
  spec.channelnames = {"R", "G", "B", "A"};
  for (const std::string& name : image.aovChannels) spec.channelnames.push_back(name);
  spec.alpha_channel = 3;
  for (size_t c = 0; c < naov; ++c)
    if (image.aovChannels[c] == "Z") spec.z_channel = 4 + int(c);
  spec.attribute("Software", metadata.software);
  if (!metadata.description.empty()) spec.attribute("ImageDescription", metadata.description);
  for (const ImageAttribute& a : metadata.attributes) SetAttribute(spec, a, isFloat);
  if (isFloat) {
    spec.attribute("oiio:ColorSpace", "linear");
  } else {
    // Already unassociated: the PNG and TIFF writers store the alpha as is.
    spec.attribute("oiio:UnassociatedAlpha", 1);
    spec.attribute("oiio:ColorSpace", "sRGB");
  }
  if (format == "png")
    spec.attribute("png:compressionLevel", std::clamp(options.pngCompression, 0, 9));

  auto out = OIIO::ImageOutput::create(format);
  if (!out) return fail("no OpenImageIO writer for " + format + ": " + OIIO::geterror());
  out->threads(1);
  const std::string temp = TempPath(target);
  std::error_code ec;
  bool ok = out->open(temp, spec);

  // Strips of kWriteStripRows scanlines, converted into one reused buffer (EXR without AOVs
  // is written straight from the image: nothing to convert).
  std::vector<float> floatStrip;
  std::vector<uint8_t> byteStrip;
  std::vector<uint16_t> shortStrip;
  const Srgb8Table srgb8;
  for (int y0 = 0; ok && y0 < image.height; y0 += kWriteStripRows) {
    const int y1 = std::min(image.height, y0 + kWriteStripRows);
    const size_t first = size_t(y0) * image.width, count = size_t(y1 - y0) * image.width;
    const float* rgba = image.rgba.data() + first * 4;
    if (isFloat && naov == 0) {
      ok = out->write_scanlines(y0, y1, 0, OIIO::TypeDesc::FLOAT, rgba);
    } else if (isFloat) {
      floatStrip.resize(count * nch);
      const float* aov = image.aov.data() + first * naov;
      for (size_t p = 0; p < count; ++p) {
        std::copy_n(rgba + p * 4, 4, &floatStrip[p * nch]);
        std::copy_n(aov + p * naov, naov, &floatStrip[p * nch + 4]);
      }
      ok = out->write_scanlines(y0, y1, 0, OIIO::TypeDesc::FLOAT, floatStrip.data());
    } else if (options.bits == 16) {
      shortStrip.resize(count * 4);
      EncodeStrip(rgba, count, srgb8, shortStrip.data());
      ok = out->write_scanlines(y0, y1, 0, OIIO::TypeDesc::UINT16, shortStrip.data());
    } else {
      byteStrip.resize(count * 4);
      EncodeStrip(rgba, count, srgb8, byteStrip.data());
      ok = out->write_scanlines(y0, y1, 0, OIIO::TypeDesc::UINT8, byteStrip.data());
    }
  }
  std::string why = ok ? "" : out->geterror();
  ok = out->close() && ok;
  if (!ok) {
    if (why.empty()) why = out->geterror();
    fs::remove(temp, ec);
    return fail("cannot write: " + (why.empty() ? std::string("unknown error") : why));
  }
  fs::rename(temp, target, ec);
  if (ec) {
    fs::remove(temp, ec);
    return fail("cannot move the finished file into place: " + ec.message());
  }
  return true;
}

std::vector<ImageAttribute> RenderAttributes(const RenderOptions& o, const CameraDesc& camera,
                                             std::span<const std::string> models) {
  std::vector<ImageAttribute> a;
  auto add = [&](const char* name, decltype(ImageAttribute::value) value) {
    a.push_back({std::string("patchlight:") + name, std::move(value)});
  };
  const int strata = std::max(1, int(std::lround(std::sqrt(double(o.samplesPerPixel)))));
  add("mode", std::string(RenderModeName(o.mode)));
  add("width", o.width);
  add("height", o.height);
  add("spp", strata * strata);
  add("shade", std::string(o.shade == ShadeFrequency::PerPixel ? "per-pixel" : "per-sample"));
  add("shadingRate", float(o.shadingRate));
  add("filter", o.filter);
  add("filterWidth", o.filterWidth);
  add("seed", int(o.seed));
  const bool ortho = camera.projection == Projection::Orthographic;
  add("projection", std::string(ortho ? "orthographic" : "perspective"));
  add("eye", glm::vec3(camera.eye));
  add("target", glm::vec3(camera.target));
  add("up", glm::vec3(camera.up));
  if (ortho) {
    add("orthoHeight", float(camera.orthoHeight));
  } else {
    add("fov", float(camera.fovDegrees));
  }
  if (ModeShadesMesh(o.mode)) {
    add("meshNormals", std::string(NormalMethodName(o.meshNormals)));
    add("meshLevel", o.meshLevel);
  }
  // File names only: an absolute path would leak the user's folders into a shared image.
  std::string names;
  for (const std::string& m : models)
    names += (names.empty() ? "" : ", ") + fs::path(m).filename().string();
  if (!names.empty()) add("model", names);
  return a;
}

bool ReadImage(const std::string& path, Image* image, std::string* error,
               std::string* description) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // as stored: no premultiplication on read
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) {
    if (error) *error = path + ": cannot read: " + OIIO::geterror();
    return false;
  }
  const OIIO::ImageSpec& spec = in->spec();
  const int nch = spec.nchannels;
  std::vector<float> all(size_t(spec.width) * spec.height * nch);
  if (!in->read_image(0, 0, 0, nch, OIIO::TypeDesc::FLOAT, all.data())) {
    if (error) *error = path + ": cannot read pixels: " + in->geterror();
    return false;
  }
  if (description) *description = spec.get_string_attribute("ImageDescription");
  image->width = spec.width;
  image->height = spec.height;
  image->rgba.assign(size_t(spec.width) * spec.height * 4, 0.0f);
  for (size_t p = 0; p < size_t(spec.width) * spec.height; ++p) {
    for (int c = 0; c < 4; ++c) {
      const float fallback = c == 3 ? 1.0f : 0.0f;
      image->rgba[p * 4 + c] = c < nch ? all[p * nch + c] : fallback;
    }
  }
  in->close();
  return true;
}

bool ReadImageChannels(const std::string& path, std::span<const std::string> names, int* width,
                       int* height, std::vector<float>* values, std::string* error) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    if (error) *error = path + ": cannot read: " + OIIO::geterror();
    return false;
  }
  const OIIO::ImageSpec& spec = in->spec();
  std::vector<int> index;
  for (const std::string& name : names) {
    const auto it = std::find(spec.channelnames.begin(), spec.channelnames.end(), name);
    if (it == spec.channelnames.end()) {
      if (error) *error = path + ": no channel named \"" + name + "\"";
      return false;
    }
    index.push_back(int(it - spec.channelnames.begin()));
  }
  const int nch = spec.nchannels;
  std::vector<float> all(size_t(spec.width) * spec.height * nch);
  if (!in->read_image(0, 0, 0, nch, OIIO::TypeDesc::FLOAT, all.data())) {
    if (error) *error = path + ": cannot read pixels: " + in->geterror();
    return false;
  }
  const size_t pixels = size_t(spec.width) * spec.height;
  values->resize(pixels * names.size());
  for (size_t p = 0; p < pixels; ++p)
    for (size_t c = 0; c < index.size(); ++c)
      (*values)[p * names.size() + c] = all[p * nch + size_t(index[c])];
  *width = spec.width;
  *height = spec.height;
  in->close();
  return true;
}

bool ReadImageAttributes(const std::string& path,
                         std::vector<std::pair<std::string, std::string>>* attributes,
                         std::string* error) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    if (error) *error = path + ": cannot read: " + OIIO::geterror();
    return false;
  }
  attributes->clear();
  for (const OIIO::ParamValue& p : in->spec().extra_attribs) {
    const bool isString = p.type() == OIIO::TypeString;
    attributes->emplace_back(p.name().string(),
                             isString ? p.get_string() : OIIO::ImageSpec::metadata_val(p));
  }
  in->close();
  return true;
}

}  // namespace patchlight
