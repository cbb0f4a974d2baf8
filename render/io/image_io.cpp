// Image output with atomic replacement: PNG natively (render/io/png_writer.h), EXR through the
// OpenEXR module (render/io/exr_module.h), TIFF and reading images through the OpenImageIO
// module (render/io/oiio_module.h).
#include "render/io/image_io.h"

#include "render/io/exr_module.h"
#include "render/io/image_encode.h"
#include "render/io/oiio_module.h"
#include "render/io/png_writer.h"
#include "render/sample_shading.h"

#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <system_error>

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

}  // namespace

bool IsFloatImagePath(const std::string& path) {
  return Lower(fs::path(path).extension().string()) == ".exr";
}

namespace {

// The OpenImageIO format name of `path`'s extension ("png", "tiff", "openexr"), or empty.
std::string FormatOf(const fs::path& path) {
  const std::string ext = Lower(path.extension().string());
  if (ext == ".png") return "png";
  if (ext == ".tif" || ext == ".tiff") return "tiff";
  if (ext == ".exr") return "openexr";
  return "";
}

// TIFF goes through OpenImageIO: the module, or null with the one-line refusal.
const OiioModule* TiffModule(const std::string& path, std::string* error) {
  std::string why;
  const OiioModule* module = LoadOiioModule(&why);
  if (!module && error) *error = "cannot write '" + path + "': TIFF needs " + why;
  return module;
}

// EXR goes through OpenEXR: the module, or null with the one-line refusal.
const ExrModule* OpenExrModule(const std::string& path, std::string* error) {
  std::string why;
  const ExrModule* module = LoadExrModule(&why);
  if (!module && error) *error = "cannot write '" + path + "': EXR needs " + why;
  return module;
}

}  // namespace

bool CanWriteImageFormat(const std::string& path, std::string* error) {
  const fs::path target(path);
  const std::string format = FormatOf(target);
  if (format.empty()) {
    if (error)
      *error = path + ": unknown image extension '" + target.extension().string() +
               "' (expected .png, .exr, .tif or .tiff)";
    return false;
  }
  if (format == "openexr") return OpenExrModule(path, error) != nullptr;
  return format == "png" || TiffModule(path, error) != nullptr;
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
  const std::string format = FormatOf(target);
  if (format.empty()) {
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

  // EXR goes through OpenEXR, TIFF through OpenImageIO: load the module before creating
  // anything, so a missing module leaves no file behind either.
  const ExrModule* exr = nullptr;
  const OiioModule* tiff = nullptr;
  if (isFloat && !(exr = OpenExrModule(path, error))) return false;
  if (format == "tiff" && !(tiff = TiffModule(path, error))) return false;
  const std::string temp = TempPath(target);
  std::string why;
  bool ok = false;
  if (format == "png")
    ok = WritePng(temp, image, metadata, options.bits, options.pngCompression, options.threads,
                  &why);
  else if (isFloat)
    ok = exr->Write(temp, image, metadata,
                    options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency(),
                    &why);
  else
    ok = tiff->Write(temp, format, image, metadata, options.bits, &why);
  std::error_code ec;
  if (!ok) {
    fs::remove(temp, ec);
    if (why.rfind("cannot write", 0) != 0) why = "cannot write: " + why;
    return fail(why);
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
  const int strata = o.Strata();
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

namespace {

// The module for reading `path`, or null with "<path>: cannot read: ... need ..." in *error.
const OiioModule* ModuleToRead(const std::string& path, std::string* error) {
  std::string why;
  const OiioModule* module = LoadOiioModule(&why);
  if (!module && error) *error = path + ": cannot read: reading images needs " + why;
  return module;
}

}  // namespace

bool ReadImage(const std::string& path, Image* image, std::string* error,
               std::string* description) {
  const OiioModule* module = ModuleToRead(path, error);
  return module && module->Read(path, image, error, description);
}

namespace {

// sRGB decoding (IEC 61966-2-1), the inverse of detail::SrgbEncode: e/12.92 for e ≤ 0.04045,
// else ((e + 0.055)/1.055)^2.4, in double.
double SrgbDecode(double e) {
  return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
}

// Stored 8- or 16-bit values (k/max, unassociated sRGB colour, linear alpha) to the linear
// premultiplied pixels WriteImage takes, in place; then the check that encoding them again
// gives every stored code back. Each decoded colour is the centre of its code's interval, far
// from the rounding edges, so the check holds for any file patchlight wrote; it is there so
// that a merge can never change a pixel silently.
template <typename T>
bool DecodeStored(const std::string& path, Image* image, std::string* error) {
  constexpr double kMax = double(std::numeric_limits<T>::max());
  const size_t pixels = size_t(image->width) * image->height;
  std::vector<T> codes(pixels * 4), again(pixels * 4);
  for (size_t i = 0; i < codes.size(); ++i)
    codes[i] = T(std::lround(std::clamp(double(image->rgba[i]), 0.0, 1.0) * kMax));
  for (size_t p = 0; p < pixels; ++p) {
    const T* c = &codes[p * 4];
    float* out = &image->rgba[p * 4];
    // Coverage below half a code stores alpha 0 but keeps its colour (un-premultiplied by the
    // tiny coverage): a quarter code of alpha, which rounds to 0 again, carries it back.
    const bool hiddenColour = c[3] == 0 && (c[0] | c[1] | c[2]) != 0;
    const float alpha = float((hiddenColour ? 0.25 : double(c[3])) / kMax);
    for (int k = 0; k < 3; ++k) out[k] = float(SrgbDecode(c[k] / kMax)) * alpha;
    out[3] = alpha;
  }
  const detail::Srgb8Table table;
  detail::EncodePixels(image->rgba.data(), pixels, table, again.data());
  for (size_t i = 0; i < codes.size(); ++i) {
    if (codes[i] == again[i]) continue;
    const size_t p = i / 4;
    if (error)
      *error = path + ": pixel (" + std::to_string(image->x + int(p % size_t(image->width))) +
               ", " + std::to_string(image->y + int(p / size_t(image->width))) +
               ") does not survive decoding and encoding again (channel " + std::to_string(i % 4) +
               ")";
    return false;
  }
  return true;
}

}  // namespace

bool ReadRenderedImage(const std::string& path, Image* image, ImageFileInfo* info,
                       std::string* error) {
  const OiioModule* module = ModuleToRead(path, error);
  if (!module || !module->ReadStored(path, image, info, error)) return false;
  if (image->x < 0 || image->y < 0 || image->x + image->width > image->FrameWidth() ||
      image->y + image->height > image->FrameHeight()) {
    if (error) *error = path + ": its pixels (data window) lie outside its frame (display window)";
    return false;
  }
  if (info->bits == 8) return DecodeStored<uint8_t>(path, image, error);
  if (info->bits == 16) return DecodeStored<uint16_t>(path, image, error);
  return true;
}

bool ReadImageChannels(const std::string& path, std::span<const std::string> names, int* width,
                       int* height, std::vector<float>* values, std::string* error) {
  const OiioModule* module = ModuleToRead(path, error);
  return module && module->ReadChannels(path, names, width, height, values, error);
}

bool ReadImageAttributes(const std::string& path,
                         std::vector<std::pair<std::string, std::string>>* attributes,
                         std::string* error) {
  const OiioModule* module = ModuleToRead(path, error);
  return module && module->ReadAttributes(path, attributes, error);
}

}  // namespace patchlight
