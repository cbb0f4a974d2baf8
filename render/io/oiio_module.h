// patchlight — render/io: the OpenImageIO module. Debian's OpenImageIO pulls in hundreds of
// shared libraries (OpenCV, ffmpeg, gdcm, ...) whose loading and static initializers would
// dominate a short render (docs/performance.md has the figures), so no patchlight program
// links it. What needs it — TIFF output, reading
// images (tests, comparisons), and drawing text (the error map's colour bar) — lives in a
// separate shared object, patchlight_oiio.so (render/io/oiio/oiio_module_impl.cpp), that render
// loads with dlopen on first need. PNG output does not need it (render/io/png_writer.h).
//
// The two sides share this header only. The module exports one C function, kOiioModuleEntry,
// which stores the kOiioModuleVersion it was built with and returns its OiioModule (owned by
// the module, alive until the process ends). The loader refuses a module of another version
// before calling anything else in it. Both sides are built from the same sources with the
// same compiler, so the C++ types below may cross.
//
// Where the loader looks, in order (the first existing file wins):
//   1. $PATCHLIGHT_OIIO_MODULE, the path of the .so (if set, nothing else is tried);
//   2. the folder of the running program (/proc/self/exe): the build tree;
//   3. <program folder>/../<libdir>/patchlight/: an installed tree, wherever it was moved;
//   4. the compiled-in install folder, CMAKE_INSTALL_FULL_LIBDIR/patchlight.
//
// Threading: LoadOiioModule is thread-safe (std::call_once); the module's functions may be
// called from any thread.
#pragma once

#include "render/image.h"
#include "render/io/image_io.h"
#include "render/options.h"
#include "render/scene/scene.h"

#include <span>
#include <string>
#include <utility>
#include <vector>

namespace patchlight {

/// Bumped whenever OiioModule or the types it passes change.
inline constexpr int kOiioModuleVersion = 2;
/// The module's file name.
inline constexpr const char* kOiioModuleFile = "patchlight_oiio.so";
/// Its one exported symbol: extern "C" OiioModule* patchlight_oiio_module(int* version).
inline constexpr const char* kOiioModuleEntry = "patchlight_oiio_module";
/// The environment variable naming the module's path.
inline constexpr const char* kOiioModuleEnv = "PATCHLIGHT_OIIO_MODULE";

enum class TextAlignX { Left, Right, Center };
enum class TextAlignY { Baseline, Top, Bottom, Center };

/// What patchlight asks of OpenImageIO. Every function returns false with a one-line *error
/// (naming the path where there is one) on failure and never throws.
class OiioModule {
 public:
  /// Writes `image` to `path` as `format` ("openexr" or "tiff") with `bits` per channel (TIFF:
  /// 8 or 16; EXR: always float, with the AOV channels). WriteImage writes EXR through the
  /// OpenEXR module instead (render/io/exr_module.h); this EXR writer stays as the reference
  /// tests/exr_writer_test.cpp holds that one to. Writes `path` itself: the caller
  /// writes a temporary and renames it (image_io.h's contract). Everything else (metadata,
  /// encoding) as image_io.h describes.
  virtual bool Write(const std::string& path, const std::string& format, const Image& image,
                     const ImageMetadata& metadata, int bits, std::string* error) const = 0;
  /// ReadImage, ReadImageChannels and ReadImageAttributes of image_io.h.
  virtual bool Read(const std::string& path, Image* image, std::string* error,
                    std::string* description) const = 0;
  virtual bool ReadChannels(const std::string& path, std::span<const std::string> names, int* width,
                            int* height, std::vector<float>* values, std::string* error) const = 0;
  virtual bool ReadAttributes(const std::string& path,
                              std::vector<std::pair<std::string, std::string>>* attributes,
                              std::string* error) const = 0;
  /// ReadRenderedImage's read (image_io.h) before decoding: every channel as stored (8- and
  /// 16-bit codes k as k/255 or k/65535, unassociated; R, G, B, A in image->rgba, the rest in
  /// image->aov under their names), the offset and frame, and *info.
  virtual bool ReadStored(const std::string& path, Image* image, ImageFileInfo* info,
                          std::string* error) const = 0;
  /// The width and height in pixels `text` takes at `size` px in `font` (e.g. "DejaVuSans").
  /// False if the font cannot be loaded.
  virtual bool TextSize(const std::string& text, int size, const std::string& font, int* width,
                        int* height) const = 0;
  /// Draws `text` (premultiplied `rgba` colour) into `image` at (x, y) with the given
  /// alignment, compositing over the pixels.
  virtual bool DrawText(Image& image, int x, int y, const std::string& text, int size,
                        const std::string& font, const float rgba[4], TextAlignX alignX,
                        TextAlignY alignY, std::string* error) const = 0;

 protected:
  ~OiioModule() = default;  // owned by the module: never deleted through this interface
};

/// The module, loaded on the first call from the places listed above; the result (module or
/// error) is kept for the rest of the process. Null with *error saying what is missing, e.g.
/// "patchlight's OpenImageIO module patchlight_oiio.so, not found next to the program or in
/// /usr/local/lib/patchlight (set PATCHLIGHT_OIIO_MODULE)"; callers prefix what they needed it
/// for.
const OiioModule* LoadOiioModule(std::string* error);

namespace detail {
/// Loads the module from exactly `path`, uncached (tests; LoadOiioModule's last step).
const OiioModule* LoadOiioModuleFrom(const std::string& path, std::string* error);
/// The candidate paths LoadOiioModule tries when the environment variable is not set.
std::vector<std::string> OiioModuleCandidates();
}  // namespace detail

}  // namespace patchlight
