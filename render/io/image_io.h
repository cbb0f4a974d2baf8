// patchlight — render: image files. PNG is written by patchlight itself (zlib,
// render/io/png_writer.h); EXR through OpenEXR's own library in patchlight's OpenEXR module,
// patchlight_exr.so (render/io/exr_module.h); TIFF and every read go through OpenImageIO in
// patchlight's OpenImageIO module, patchlight_oiio.so (render/io/oiio_module.h). Both modules
// are loaded on first need, so a program that writes only PNG loads neither, and one that writes
// EXR never loads OpenImageIO. Without its module, a write or read fails with a one-line message
// naming the file and the module (non-zero exit in the CLI).
//
// Formats by extension (case-insensitive):
//  - .exr: linear float RGBA, premultiplied (the EXR convention), then the image's AOV channels
//    (Image::aovChannels, render/aov.h), all 32-bit float. ImageWriteOptions::bits does not
//    apply (the caller rejects --bits for EXR).
//  - .png, .tif/.tiff: 8-bit (or 16-bit, ImageWriteOptions::bits) sRGB-encoded RGBA with
//    unassociated alpha (colour divided by coverage before encoding, as those formats expect).
//    They cannot hold AOVs: WriteImage refuses an image that has some.
//
// Metadata: Software and ImageDescription always; the ImageMetadata::attributes (render settings,
// RenderAttributes) into every format, typed in EXR (int, float, string, v3f), as text where
// the format stores only text (PNG tEXt chunks, under the same keywords OpenImageIO's PNG
// writer used: "Software", "Description", the attribute names, "oiio:ColorSpace"). TIFF keeps only
// its own tags (Software, ImageDescription, ...): OpenImageIO's TIFF writer drops other names, so
// the settings reach a TIFF through ImageDescription only.
//
// Regions (Image::IsRegion, render --region; docs/outputs.md): EXR stores the region as its
// data window and the frame as its display window, so OpenImageIO and oiiotool place it; TIFF
// the same through OpenImageIO (XPosition/YPosition and the PixarImageFullWidth/Length tags);
// PNG, which has no display window, holds the cropped pixels with the offset in an oFFs chunk
// and the frame's size as the texts kPngFullWidthKey and kPngFullHeightKey. Every read below
// gives the offset and frame back in Image::x, y, fullWidth, fullHeight.
//
// Memory: the image is converted and written in strips of scanlines (TIFF: kWriteStripRows; PNG:
// kPngStripRows, a few strips per thread at a time; EXR: OpenEXR's 16-row blocks, read straight
// from the image's arrays), so writing needs a few MB beyond the image itself, whatever its size.
//
// Error contract: false plus a one-line message naming the path. A write goes to a temporary
// file in the target folder that is renamed into place only when complete, so a failed write
// never leaves a partial file and never replaces a good one.
#pragma once

#include "render/image.h"
#include "render/options.h"
#include "render/scene/scene.h"

#include <glm/vec3.hpp>

#include <span>
#include <string>
#include <variant>
#include <vector>

namespace patchlight {

/// One image attribute ("patchlight:spp" = 16).
struct ImageAttribute {
  std::string name;
  std::variant<int, float, std::string, glm::vec3> value;
};

struct ImageMetadata {
  std::string software = "patchlight 0.1.0";  ///< "Software"
  std::string description;                    ///< "ImageDescription", e.g. DescribeRender()
  std::vector<ImageAttribute> attributes;     ///< e.g. RenderAttributes()
};

struct ImageWriteOptions {
  int bits = 8;  ///< PNG and TIFF: 8 or 16 bits per channel; EXR: ignored (always float)
  /// zlib level of PNG (0–9; 0 stores uncompressed). Levels 1–5 deflate with zlib's run-length
  /// strategy (render/io/png_writer.cpp), fast, and the level barely matters with it; levels
  /// 6–9 use zlib's default strategy: smaller files, slower.
  int pngCompression = 4;
  int threads = 0;  ///< PNG and EXR: threads compressing (0: all cores), like RenderOptions'
};

/// The text keywords of a region PNG's frame size (decimal pixels).
inline constexpr const char* kPngFullWidthKey = "patchlight:fullWidth";
inline constexpr const char* kPngFullHeightKey = "patchlight:fullHeight";

/// Rows converted and written per write_scanlines call (a 3840-wide 16-bit RGBA strip of 64
/// rows is 2 MB).
inline constexpr int kWriteStripRows = 64;

/// Writes `image` (linear, premultiplied RGBA, plus AOVs for EXR) to `path`; see the contract
/// above. False for bits other than 8 or 16, or AOVs in a format other than EXR.
bool WriteImage(const std::string& path, const Image& image, const ImageMetadata& metadata,
                const ImageWriteOptions& options, std::string* error);

/// WriteImage with the default ImageWriteOptions (8-bit).
bool WriteImage(const std::string& path, const Image& image, const ImageMetadata& metadata,
                std::string* error);

/// The settings of a render as image attributes, all named "patchlight:…": mode, width,
/// height, spp (after rounding to a square), shade, shadingRate, filter, filterWidth (0: the
/// filter's own), seed, projection, eye, target, up, fov or orthoHeight, meshNormals and
/// meshLevel (mesh modes), and model: the file names (no folders) of `models`, joined by ", ".
/// `camera` is the camera the render used (the framed one when the scene asked for framing).
std::vector<ImageAttribute> RenderAttributes(const RenderOptions& options, const CameraDesc& camera,
                                             std::span<const std::string> models);

/// True when `path`'s extension names a format that holds AOVs and float data (.exr).
bool IsFloatImagePath(const std::string& path);

/// Whether WriteImage can write `path`'s format here, before any work is spent on the image:
/// a known extension, and for EXR the OpenEXR module loaded (render/io/exr_module.h), for TIFF
/// the OpenImageIO module (render/io/oiio_module.h).
/// False with WriteImage's one-line message otherwise. PNG never loads the module.
bool CanWriteImageFormat(const std::string& path, std::string* error);

/// Reads the first 4 channels (missing ones: 0, alpha 1) of any image OpenImageIO reads (through
/// the module; false with a message naming it when it is missing), as
/// stored: no colour conversion and no (un)premultiplication (8-bit k reads as k/255). Meant
/// for tests and comparisons; `description` (may be null) receives ImageDescription. The
/// region's offset and frame size are read too (Image::x, y, fullWidth, fullHeight).
bool ReadImage(const std::string& path, Image* image, std::string* error,
               std::string* description = nullptr);

/// What an image file was written as, beside its pixels (ReadRenderedImage).
struct ImageFileInfo {
  std::string format;  ///< "png", "tiff" or "openexr" (as WriteImage names them)
  int bits = 32;       ///< bits per channel: 8 or 16 (PNG, TIFF), 32 (EXR float)
  /// Software, ImageDescription, and the "patchlight:" attributes, typed where the file keeps
  /// types (EXR), in the file's order.
  ImageMetadata metadata;
};

/// Reads an image WriteImage wrote back into the Image it was given: linear premultiplied RGBA
/// (8- and 16-bit files decoded from their sRGB codes, and checked to encode back to the very
/// same codes, so that writing the result again gives the same pixels bit for bit), the AOV
/// channels of an EXR (any channels after R, G, B, A), the region's offset and frame. False
/// with a one-line error naming the path for other layouts (not R, G, B, A first; not 8-bit,
/// 16-bit or float; a data window outside the display window).
bool ReadRenderedImage(const std::string& path, Image* image, ImageFileInfo* info,
                       std::string* error);

/// Reads the named channels of an image file, interleaved per pixel in the order of `names`
/// (rows top to bottom). False with a message naming the path and the first missing channel.
bool ReadImageChannels(const std::string& path, std::span<const std::string> names, int* width,
                       int* height, std::vector<float>* values, std::string* error);

/// Every attribute of an image file as (name, value as text): strings as they are, numbers and
/// vectors in OpenImageIO's notation ("16", "0 -10 5"). For tests and `patchlight info`.
bool ReadImageAttributes(const std::string& path,
                         std::vector<std::pair<std::string, std::string>>* attributes,
                         std::string* error);

}  // namespace patchlight
