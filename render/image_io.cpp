// Image output (and raw input for tests) through OpenImageIO, with atomic replacement.
#include "render/image_io.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <filesystem>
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

bool WriteImage(const std::string& path, const Image& image, const ImageMetadata& metadata,
                std::string* error) {
  auto fail = [&](const std::string& m) {
    if (error) *error = path + ": " + m;
    return false;
  };
  const fs::path target(path);
  const std::string ext = Lower(target.extension().string());
  std::string format;
  bool eightBit = true;
  if (ext == ".png") {
    format = "png";
  } else if (ext == ".tif" || ext == ".tiff") {
    format = "tiff";
  } else if (ext == ".exr") {
    format = "openexr";
    eightBit = false;
  } else {
    return fail("unknown image extension '" + target.extension().string() +
                "' (expected .png, .exr, .tif or .tiff)");
  }
  if (image.width < 1 || image.height < 1 ||
      image.rgba.size() != size_t(image.width) * image.height * 4)
    return fail("image has no pixels or the wrong number of values");

  OIIO::ImageSpec spec(image.width, image.height, 4, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"R", "G", "B", "A"};
  spec.alpha_channel = 3;
  spec.attribute("Software", metadata.software);
  if (!metadata.description.empty()) spec.attribute("ImageDescription", metadata.description);

  std::vector<float> pixels;
  if (eightBit) {
    // Un-premultiply (c/α, 0 where α = 0), then encode linear → sRGB without OIIO's own
    // (un)premultiplication, and tell the writer the alpha is already unassociated so the PNG
    // and TIFF writers store it as is.
    std::vector<float> straight(image.rgba);
    for (size_t p = 0; p < straight.size(); p += 4) {
      const float a = straight[p + 3];
      for (int c = 0; c < 3; ++c) straight[p + c] = a > 0.0f ? straight[p + c] / a : 0.0f;
    }
    OIIO::ImageBuf src(spec, straight.data());
    OIIO::ImageBuf srgb;
    if (!OIIO::ImageBufAlgo::colorconvert(srgb, src, "linear", "sRGB", false, "", "", nullptr, {},
                                          1))
      return fail("colour conversion to sRGB failed: " + srgb.geterror());
    pixels.resize(straight.size());
    srgb.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, pixels.data());
    spec.set_format(OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:UnassociatedAlpha", 1);
    spec.attribute("oiio:ColorSpace", "sRGB");
  } else {
    spec.attribute("oiio:ColorSpace", "linear");
  }
  const float* data = eightBit ? pixels.data() : image.rgba.data();

  auto out = OIIO::ImageOutput::create(format);
  if (!out) return fail("no OpenImageIO writer for " + format + ": " + OIIO::geterror());
  out->threads(1);
  const std::string temp = TempPath(target);
  std::error_code ec;
  bool ok = out->open(temp, spec) && out->write_image(OIIO::TypeDesc::FLOAT, data);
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

}  // namespace patchlight
