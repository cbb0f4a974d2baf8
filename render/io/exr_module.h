// patchlight — render/io: the OpenEXR module. EXR output goes through OpenEXR's own library
// (Debian's libopenexr-dev) instead of OpenImageIO: loading OpenImageIO brings about 260 shared
// objects and costs about 0.5 s of CPU and 100 MB of memory per process, while OpenEXR is five
// small libraries (docs/performance.md has the figures). Like the OpenImageIO module, no
// patchlight program links it: the writer lives in a separate shared object, patchlight_exr.so
// (render/io/exr/exr_module_impl.cpp), that render loads with dlopen the first time an EXR is
// written, so a PNG render loads neither. Reading EXR files (merge, tests) stays on OpenImageIO.
//
// The module exports one C function, kExrModuleEntry, which stores the kExrModuleVersion it was
// built with and returns its ExrModule (owned by the module, alive until the process ends); the
// loader refuses another version. It looks where the OpenImageIO module is looked for
// (render/io/oiio_module.h), under its own environment variable, kExrModuleEnv.
//
// Threading: LoadExrModule is thread-safe (std::call_once); Write may be called from any thread.
#pragma once

#include "render/image.h"
#include "render/io/image_io.h"

#include <string>
#include <vector>

namespace patchlight {

/// Bumped whenever ExrModule or the types it passes change.
inline constexpr int kExrModuleVersion = 2;
/// The module's file name.
inline constexpr const char* kExrModuleFile = "patchlight_exr.so";
/// Its one exported symbol: extern "C" ExrModule* patchlight_exr_module(int* version).
inline constexpr const char* kExrModuleEntry = "patchlight_exr_module";
/// The environment variable naming the module's path.
inline constexpr const char* kExrModuleEnv = "PATCHLIGHT_EXR_MODULE";

/// What patchlight asks of OpenEXR.
class ExrModule {
 public:
  /// Writes `image` to `path` as a scanline EXR, straight from the image's buffers (no copy of
  /// the image): R, G, B, A (premultiplied) and the AOV channels, all 32-bit float, ZIP
  /// compression (16 rows per block), the region as the data window inside the frame's display
  /// window, Software, comments (ImageDescription), capDate (the reproducible DateTime of
  /// image_io.h) and the typed attributes; the same header OpenImageIO's EXR writer gave these
  /// images, so OpenImageIO reads the same pixels, channels, windows and attributes back
  /// (tests/exr_writer_test.cpp). `threads` (≥ 1) compress the blocks, the calling thread
  /// writes them in order: the same bytes for any number. Writes `path` itself (the caller
  /// writes a temporary and renames it). False with a one-line *error on failure; never throws.
  virtual bool Write(const std::string& path, const Image& image, const ImageMetadata& metadata,
                     int threads, std::string* error) const = 0;

 protected:
  ~ExrModule() = default;  // owned by the module: never deleted through this interface
};

/// The module, loaded on the first call (the search of render/io/oiio_module.h, with
/// kExrModuleEnv); the result is kept for the rest of the process. Null with *error saying
/// what is missing; callers prefix what they needed it for.
const ExrModule* LoadExrModule(std::string* error);

namespace detail {
/// Loads the module from exactly `path`, uncached (tests).
const ExrModule* LoadExrModuleFrom(const std::string& path, std::string* error);
/// The candidate paths LoadExrModule tries when the environment variable is not set.
std::vector<std::string> ExrModuleCandidates();
}  // namespace detail

}  // namespace patchlight
