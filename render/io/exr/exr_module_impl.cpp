// patchlight_exr.so: EXR output through OpenEXR's own library (render/io/exr_module.h), built
// as a MODULE library that render dlopen()s the first time an EXR is written. This is the only
// file that includes OpenEXR; it links no patchlight archive and exports one symbol,
// patchlight_exr_module.
//
// Memory: OpenEXR reads the pixels through a frame buffer of slices that point into the
// image's own interleaved RGBA and AOV arrays (strides of 4 and of the AOV count), and converts
// and compresses one 16-row block at a time, so the write needs a few blocks beyond the image,
// whatever its size (no strip or full-size copy).
#include "render/io/exr_module.h"
#include "surfaces/module_entry.h"

#include <Imath/ImathBox.h>
#include <Imath/ImathVec.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfCompression.h>
#include <OpenEXR/ImfFloatAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfLineOrder.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStdIO.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>
#include <OpenEXR/ImfVecAttribute.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <exception>
#include <fstream>
#include <mutex>
#include <string>
#include <type_traits>
#include <variant>

namespace patchlight {
namespace {

// The DateTime written into capDate, the same text the OpenImageIO module writes into TIFF's
// tag (render/io/oiio/oiio_module_impl.cpp): the time $SOURCE_DATE_EPOCH names (seconds since
// 1970 UTC, the reproducible-builds convention), or else the epoch itself, so that two writes
// of one image are the same file.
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

// The typed attribute as OpenEXR's: int, float, string, v3f (what OpenImageIO's writer made of
// the same ImageSpec attributes).
void InsertAttribute(Imf::Header& header, const ImageAttribute& a) {
  std::visit(
      [&](const auto& v) {
        using V = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<V, int>) {
          header.insert(a.name, Imf::IntAttribute(v));
        } else if constexpr (std::is_same_v<V, float>) {
          header.insert(a.name, Imf::FloatAttribute(v));
        } else if constexpr (std::is_same_v<V, std::string>) {
          header.insert(a.name, Imf::StringAttribute(v));
        } else {
          header.insert(a.name, Imf::V3fAttribute(Imath::V3f(v.x, v.y, v.z)));
        }
      },
      a.value);
}

// The header: the region as the data window inside the frame's display window (frame pixel
// (0, 0) at the display window's corner), OpenEXR's defaults for the screen window, aspect and
// line order, ZIP compression, every channel 32-bit float, then the metadata.
Imf::Header MakeHeader(const Image& image, const ImageMetadata& metadata) {
  const Imath::Box2i display(Imath::V2i(0, 0),
                             Imath::V2i(image.FrameWidth() - 1, image.FrameHeight() - 1));
  const Imath::Box2i data(Imath::V2i(image.x, image.y),
                          Imath::V2i(image.x + image.width - 1, image.y + image.height - 1));
  Imf::Header header(display, data, 1.0f, Imath::V2f(0.0f, 0.0f), 1.0f, Imf::INCREASING_Y,
                     Imf::ZIP_COMPRESSION);
  // pLinear false: OpenImageIO's choice; it only hints lossy compressors, which ZIP is not.
  for (const char* name : {"R", "G", "B", "A"})
    header.channels().insert(name, Imf::Channel(Imf::FLOAT, 1, 1, false));
  for (const std::string& name : image.aovChannels)
    header.channels().insert(name, Imf::Channel(Imf::FLOAT, 1, 1, false));
  header.insert("Software", Imf::StringAttribute(metadata.software));
  header.insert("capDate", Imf::StringAttribute(ReproducibleDateTime()));
  if (!metadata.description.empty())
    header.insert("comments", Imf::StringAttribute(metadata.description));
  for (const ImageAttribute& a : metadata.attributes) InsertAttribute(header, a);
  return header;
}

// Slices into the image's own arrays: channel c of RGBA at stride 4 floats, AOV k at stride
// naov, rows of `width` pixels; Slice::Make places the buffer's first pixel at the data
// window's corner.
Imf::FrameBuffer MakeFrameBuffer(const Image& image, const Imath::Box2i& data) {
  Imf::FrameBuffer fb;
  const size_t rgbaStride = 4 * sizeof(float);
  const char* names[] = {"R", "G", "B", "A"};
  for (int c = 0; c < 4; ++c)
    fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, image.rgba.data() + c, data, rgbaStride,
                                         rgbaStride * size_t(image.width)));
  const size_t naov = image.aovChannels.size();
  const size_t aovStride = naov * sizeof(float);
  for (size_t k = 0; k < naov; ++k)
    fb.insert(image.aovChannels[k], Imf::Slice::Make(Imf::FLOAT, image.aov.data() + k, data,
                                                     aovStride, aovStride * size_t(image.width)));
  return fb;
}

// OpenEXR's worker threads are one pool for the whole library: set to `threads` before a
// write (a ZIP block of 16 rows per task; the 1280x720 RGBA image compressed in 97 ms on one
// thread), one write at a time so no write sees the pool change under it.
std::mutex exrWrites;

bool WriteExr(const std::string& path, const Image& image, const ImageMetadata& metadata,
              int threads, std::string* error) {
  const std::lock_guard<std::mutex> lock(exrWrites);
  if (Imf::globalThreadCount() != threads) Imf::setGlobalThreadCount(threads);
  const Imf::Header header = MakeHeader(image, metadata);
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) {
    if (error) *error = std::string("cannot create the file: ") + std::strerror(errno);
    return false;
  }
  {
    // StdOFStream throws on a failed write; OutputFile's destructor, which writes the table of
    // block offsets, swallows its errors, so the stream's state is checked after it.
    Imf::StdOFStream stream(file, path.c_str());
    Imf::OutputFile out(stream, header, threads);
    out.setFrameBuffer(MakeFrameBuffer(image, header.dataWindow()));
    out.writePixels(image.height);
  }
  file.close();
  if (!file) {
    if (error) *error = std::string("cannot finish the file: ") + std::strerror(errno);
    return false;
  }
  return true;
}

// The interface; exceptions (OpenEXR's Iex errors, allocation) end as an error message at this
// boundary, never crossing into the program.
class Module final : public ExrModule {
 public:
  bool Write(const std::string& path, const Image& image, const ImageMetadata& metadata,
             int threads, std::string* error) const override {
    try {
      return WriteExr(path, image, metadata, std::max(threads, 1), error);
    } catch (const std::exception& e) {
      if (error) *error = std::string("OpenEXR: ") + e.what();
    } catch (...) {
      if (error) *error = "OpenEXR: unknown exception";
    }
    return false;
  }
};

}  // namespace
}  // namespace patchlight

// The module's one entry point (render/io/exr_module.h): the version it was built with, and its
// ExrModule, a function-local static alive until the process ends.
PATCHLIGHT_MODULE_ENTRY(patchlight_exr_module, patchlight::kExrModuleEntry, patchlight::ExrModule,
                        patchlight::Module, patchlight::kExrModuleVersion)
