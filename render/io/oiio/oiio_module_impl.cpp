// patchlight_oiio.so: everything patchlight asks of OpenImageIO (render/io/oiio_module.h), built
// as a MODULE library that render dlopen()s on first need. This is the only file that includes
// OpenImageIO; it links no patchlight archive (the encoding is header-only,
// render/io/image_encode.h), and exports one symbol, patchlight_oiio_module.
#include "render/io/image_encode.h"
#include "render/io/oiio_module.h"
#include "surfaces/module_entry.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <string>
#include <type_traits>
#include <vector>

namespace patchlight {
namespace {

// Typed where the format keeps types (EXR), as text otherwise.
void SetAttribute(OIIO::ImageSpec& spec, const ImageAttribute& a, bool typed) {
  if (!typed) {
    spec.attribute(a.name, detail::AttributeText(a));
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

// A region (Image::IsRegion) as the data window inside the frame's display window; both
// formats that go through here store the two (EXR natively, TIFF as XPosition/YPosition and
// Pixar's full-size tags).
void SetWindows(OIIO::ImageSpec& spec, const Image& image) {
  spec.x = image.x;
  spec.y = image.y;
  spec.full_x = 0;
  spec.full_y = 0;
  spec.full_width = image.FrameWidth();
  spec.full_height = image.FrameHeight();
}

// The offset and frame of the image `spec` describes, into image->x, y, fullWidth, fullHeight
// (frame coordinates: relative to the display window's corner). PNG has no display window:
// the frame's size is in patchlight's text attributes, or else the smallest frame holding the
// image at its offset.
void GetWindows(const OIIO::ImageSpec& spec, const std::string& format, Image* image) {
  image->x = spec.x - spec.full_x;
  image->y = spec.y - spec.full_y;
  image->fullWidth = spec.full_width;
  image->fullHeight = spec.full_height;
  if (format == "png") {
    image->fullWidth = spec.get_int_attribute(kPngFullWidthKey, image->x + spec.width);
    image->fullHeight = spec.get_int_attribute(kPngFullHeightKey, image->y + spec.height);
  }
}

// The DateTime written (EXR capDate, TIFF's tag). Left out, OpenImageIO stamps the time of
// writing, and then no two writes of one image are the same file, which the split renders'
// contract needs (regions, frames and ranks give the bytes of one process). So it is the time
// $SOURCE_DATE_EPOCH names (the reproducible-builds convention, seconds since 1970 UTC), or
// else the epoch itself.
std::string ReproducibleDateTime() {
  std::time_t t = 0;
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH")) {
    char* end = nullptr;
    const long long seconds = std::strtoll(epoch, &end, 10);
    if (end != epoch && *end == '\0' && seconds >= 0) t = static_cast<std::time_t>(seconds);
  }
  std::tm utc{};
  gmtime_r(&t, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y:%m:%d %H:%M:%S", &utc);
  return text;
}

bool WriteOiio(const std::string& path, const std::string& format, const Image& image,
               const ImageMetadata& metadata, int bits, std::string* error) {
  const bool isFloat = format == "openexr";
  const size_t naov = image.aovChannels.size();
  const int nch = 4 + int(naov);
  const OIIO::TypeDesc pixelType = isFloat      ? OIIO::TypeDesc::FLOAT
                                   : bits == 16 ? OIIO::TypeDesc::UINT16
                                                : OIIO::TypeDesc::UINT8;
  OIIO::ImageSpec spec(image.width, image.height, nch, pixelType);
  spec.channelnames = {"R", "G", "B", "A"};
  for (const std::string& name : image.aovChannels) spec.channelnames.push_back(name);
  SetWindows(spec, image);
  spec.alpha_channel = 3;
  for (size_t c = 0; c < naov; ++c)
    if (image.aovChannels[c] == "Z") spec.z_channel = 4 + int(c);
  spec.attribute("Software", metadata.software);
  spec.attribute("DateTime", ReproducibleDateTime());
  if (!metadata.description.empty()) spec.attribute("ImageDescription", metadata.description);
  for (const ImageAttribute& a : metadata.attributes) SetAttribute(spec, a, isFloat);
  if (isFloat) {
    spec.attribute("oiio:ColorSpace", "linear");
  } else {
    // Already unassociated: the TIFF writer stores the alpha as is.
    spec.attribute("oiio:UnassociatedAlpha", 1);
    spec.attribute("oiio:ColorSpace", "sRGB");
  }

  auto out = OIIO::ImageOutput::create(format);
  if (!out) {
    if (error) *error = "no OpenImageIO writer for " + format + ": " + OIIO::geterror();
    return false;
  }
  out->threads(1);
  bool ok = out->open(path, spec);

  // Strips of kWriteStripRows scanlines, converted into one reused buffer (EXR without AOVs
  // is written straight from the image: nothing to convert).
  std::vector<float> floatStrip;
  std::vector<uint8_t> byteStrip;
  std::vector<uint16_t> shortStrip;
  const detail::Srgb8Table srgb8;
  for (int y0 = 0; ok && y0 < image.height; y0 += kWriteStripRows) {
    const int y1 = std::min(image.height, y0 + kWriteStripRows);
    const size_t first = size_t(y0) * image.width, count = size_t(y1 - y0) * image.width;
    const float* rgba = image.rgba.data() + first * 4;
    if (isFloat && naov == 0) {
      ok = out->write_scanlines(image.y + y0, image.y + y1, 0, OIIO::TypeDesc::FLOAT, rgba);
    } else if (isFloat) {
      floatStrip.resize(count * nch);
      const float* aov = image.aov.data() + first * naov;
      for (size_t p = 0; p < count; ++p) {
        std::copy_n(rgba + p * 4, 4, &floatStrip[p * nch]);
        std::copy_n(aov + p * naov, naov, &floatStrip[p * nch + 4]);
      }
      ok = out->write_scanlines(image.y + y0, image.y + y1, 0, OIIO::TypeDesc::FLOAT,
                                floatStrip.data());
    } else if (bits == 16) {
      shortStrip.resize(count * 4);
      detail::EncodePixels(rgba, count, srgb8, shortStrip.data());
      ok = out->write_scanlines(image.y + y0, image.y + y1, 0, OIIO::TypeDesc::UINT16,
                                shortStrip.data());
    } else {
      byteStrip.resize(count * 4);
      detail::EncodePixels(rgba, count, srgb8, byteStrip.data());
      ok = out->write_scanlines(image.y + y0, image.y + y1, 0, OIIO::TypeDesc::UINT8,
                                byteStrip.data());
    }
  }
  std::string why = ok ? "" : out->geterror();
  ok = out->close() && ok;
  if (!ok) {
    if (why.empty()) why = out->geterror();
    if (error) *error = "cannot write: " + (why.empty() ? std::string("unknown error") : why);
  }
  return ok;
}

bool ReadOiio(const std::string& path, Image* image, std::string* error, std::string* description) {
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
  GetWindows(spec, in->format_name(), image);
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

bool ReadChannelsOiio(const std::string& path, std::span<const std::string> names, int* width,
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

bool ReadAttributesOiio(const std::string& path,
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

// A stored attribute as ImageAttribute: int, float, string and 3-float vectors keep their
// type (what WriteOiio writes typed), anything else becomes OpenImageIO's text of it.
ImageAttribute ToAttribute(const OIIO::ParamValue& p) {
  ImageAttribute a{p.name().string(), std::string()};
  const OIIO::TypeDesc t = p.type();
  if (t == OIIO::TypeInt) {
    a.value = p.get_int();
  } else if (t == OIIO::TypeFloat) {
    a.value = p.get_float();
  } else if (t == OIIO::TypeString) {
    a.value = p.get_string();
  } else if (t.basetype == OIIO::TypeDesc::FLOAT && t.aggregate == OIIO::TypeDesc::VEC3 &&
             !t.is_array()) {
    const float* v = static_cast<const float*>(p.data());
    a.value = glm::vec3(v[0], v[1], v[2]);
  } else {
    a.value = OIIO::ImageSpec::metadata_val(p);
  }
  return a;
}

bool ReadStoredOiio(const std::string& path, Image* image, ImageFileInfo* info,
                    std::string* error) {
  auto fail = [&](const std::string& m) {
    if (error) *error = path + ": " + m;
    return false;
  };
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // as stored: no premultiplication on read
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) return fail("cannot read: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  const std::string format = in->format_name();
  const int nch = spec.nchannels;
  if (nch < 4 || spec.channelnames[0] != "R" || spec.channelnames[1] != "G" ||
      spec.channelnames[2] != "B" || spec.channelnames[3] != "A")
    return fail("expected the channels R, G, B, A first, as patchlight writes them");
  if (format != "openexr" && nch != 4) return fail("expected 4 channels (R, G, B, A)");
  const OIIO::TypeDesc stored = spec.format;
  int bits = 0;
  if (format == "openexr" && stored == OIIO::TypeDesc::FLOAT && spec.channelformats.empty())
    bits = 32;
  else if (format != "openexr" && stored == OIIO::TypeDesc::UINT8)
    bits = 8;
  else if (format != "openexr" && stored == OIIO::TypeDesc::UINT16)
    bits = 16;
  if (bits == 0)
    return fail("stored as " + std::string(stored.c_str()) +
                ", expected what patchlight writes (EXR: 32-bit float; PNG, TIFF: 8 or 16 bits)");
  if (spec.depth > 1 || spec.z != 0) return fail("a volume image; expected a 2D image");
  const size_t pixels = size_t(spec.width) * spec.height;
  std::vector<float> all(pixels * nch);
  if (!in->read_image(0, 0, 0, nch, OIIO::TypeDesc::FLOAT, all.data()))
    return fail("cannot read pixels: " + in->geterror());
  image->width = spec.width;
  image->height = spec.height;
  GetWindows(spec, format, image);
  const size_t naov = size_t(nch - 4);
  image->aovChannels.assign(spec.channelnames.begin() + 4, spec.channelnames.end());
  image->rgba.resize(pixels * 4);
  image->aov.resize(pixels * naov);
  for (size_t p = 0; p < pixels; ++p) {
    std::copy_n(&all[p * nch], 4, &image->rgba[p * 4]);
    if (naov > 0) std::copy_n(&all[p * nch + 4], naov, &image->aov[p * naov]);
  }
  info->format = format;
  info->bits = bits;
  info->metadata = ImageMetadata{};
  info->metadata.software = spec.get_string_attribute("Software");
  info->metadata.description = spec.get_string_attribute("ImageDescription");
  for (const OIIO::ParamValue& p : spec.extra_attribs) {
    const std::string name = p.name().string();
    if (name.rfind("patchlight:", 0) != 0 || name == kPngFullWidthKey || name == kPngFullHeightKey)
      continue;
    info->metadata.attributes.push_back(ToAttribute(p));
  }
  in->close();
  return true;
}

OIIO::ImageBufAlgo::TextAlignX ToOiio(TextAlignX a) {
  using A = OIIO::ImageBufAlgo::TextAlignX;
  return a == TextAlignX::Right ? A::Right : a == TextAlignX::Center ? A::Center : A::Left;
}

OIIO::ImageBufAlgo::TextAlignY ToOiio(TextAlignY a) {
  using A = OIIO::ImageBufAlgo::TextAlignY;
  switch (a) {
    case TextAlignY::Top:
      return A::Top;
    case TextAlignY::Bottom:
      return A::Bottom;
    case TextAlignY::Center:
      return A::Center;
    default:
      return A::Baseline;
  }
}

// The interface over the functions above; exceptions (allocation, OpenImageIO internals) end
// as an error message at this boundary, never crossing into the program.
class Module final : public OiioModule {
 public:
  bool Write(const std::string& path, const std::string& format, const Image& image,
             const ImageMetadata& metadata, int bits, std::string* error) const override {
    return Guard(error, [&] { return WriteOiio(path, format, image, metadata, bits, error); });
  }
  bool Read(const std::string& path, Image* image, std::string* error,
            std::string* description) const override {
    return Guard(error, [&] { return ReadOiio(path, image, error, description); });
  }
  bool ReadChannels(const std::string& path, std::span<const std::string> names, int* width,
                    int* height, std::vector<float>* values, std::string* error) const override {
    return Guard(error,
                 [&] { return ReadChannelsOiio(path, names, width, height, values, error); });
  }
  bool ReadAttributes(const std::string& path,
                      std::vector<std::pair<std::string, std::string>>* attributes,
                      std::string* error) const override {
    return Guard(error, [&] { return ReadAttributesOiio(path, attributes, error); });
  }
  bool ReadStored(const std::string& path, Image* image, ImageFileInfo* info,
                  std::string* error) const override {
    return Guard(error, [&] { return ReadStoredOiio(path, image, info, error); });
  }
  bool TextSize(const std::string& text, int size, const std::string& font, int* width,
                int* height) const override {
    return Guard(nullptr, [&] {
      const OIIO::ROI r = OIIO::ImageBufAlgo::text_size(text, size, font);
      if (!r.defined()) return false;
      *width = r.width();
      *height = r.height();
      return true;
    });
  }
  bool DrawText(Image& image, int x, int y, const std::string& text, int size,
                const std::string& font, const float rgba[4], TextAlignX alignX, TextAlignY alignY,
                std::string* error) const override {
    return Guard(error, [&] {
      // OpenImageIO 2.4's render_text aborts (an assertion, not an error) when the text lies
      // wholly outside the image, so the text is drawn into a scratch buffer that surely holds
      // it, whatever the alignment, and composited over the image where the two overlap:
      // premultiplied "over", which is what render_text does in place.
      const OIIO::ROI extent = OIIO::ImageBufAlgo::text_size(text, size, font);
      if (!extent.defined()) {
        if (error) *error = "OpenImageIO module: cannot draw text in font '" + font + "'";
        return false;
      }
      const int pad = std::max(extent.width(), extent.height()) + size;
      OIIO::ImageBuf scratch(OIIO::ImageSpec(2 * pad, 2 * pad, 4, OIIO::TypeDesc::FLOAT),
                             OIIO::InitializePixels::Yes);
      if (!OIIO::ImageBufAlgo::render_text(scratch, pad, pad, text, size, font, {rgba, 4},
                                           ToOiio(alignX), ToOiio(alignY))) {
        if (error) *error = scratch.geterror();
        return false;
      }
      const int x0 = std::max(0, x - pad), x1 = std::min(image.width, x + pad);
      const int y0 = std::max(0, y - pad), y1 = std::min(image.height, y + pad);
      float s[4];
      for (int py = y0; py < y1; ++py)
        for (int px = x0; px < x1; ++px) {
          scratch.getpixel(px - x + pad, py - y + pad, s, 4);
          if (s[3] == 0.0f) continue;
          float* d = image.Pixel(px, py);
          for (int c = 0; c < 4; ++c) d[c] = s[c] + d[c] * (1.0f - s[3]);
        }
      return true;
    });
  }

 private:
  template <typename F>
  static bool Guard(std::string* error, F&& f) {
    try {
      return f();
    } catch (const std::exception& e) {
      if (error) *error = std::string("OpenImageIO module: ") + e.what();
    } catch (...) {
      if (error) *error = "OpenImageIO module: unknown exception";
    }
    return false;
  }
};

}  // namespace
}  // namespace patchlight

// The module's one entry point (render/io/oiio_module.h): the version it was built with, and its
// OiioModule, a function-local static alive until the process ends.
PATCHLIGHT_MODULE_ENTRY(patchlight_oiio_module, patchlight::kOiioModuleEntry,
                        patchlight::OiioModule, patchlight::Module, patchlight::kOiioModuleVersion)
