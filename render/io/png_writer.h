// patchlight — render: the PNG writer (zlib only; OpenImageIO is not loaded to write a PNG).
//
// What it writes, chunk by chunk, so that a file decodes and reads back (OpenImageIO,
// `oiiotool --info -v`) like the ones OpenImageIO's PNG writer wrote before it:
//   IHDR   RGBA, 8 or 16 bits, no interlace
//   gAMA, sRGB (absolute colorimetric), cHRM   the sRGB colour space
//   tEXt   "Software", "Description" (ImageDescription), each ImageMetadata attribute under
//          its own name as text (detail::AttributeText), and "oiio:ColorSpace" = "sRGB"
//   oFFs, tEXt   only for a region of a larger frame (Image::IsRegion): its offset in pixels
//          (oFFs, which OpenImageIO reads as the origin) and the frame's size as the texts
//          kPngFullWidthKey and kPngFullHeightKey (decimal)
//   IDAT   one per strip of kPngStripRows rows (see below)
//   IEND
// Pixels: the same encoding as every 8/16-bit output (render/io/image_encode.h).
//
// Speed: each strip of kPngStripRows rows is encoded, filtered and deflated on its own (oneTBB,
// strips in parallel), as a raw deflate stream ended with Z_SYNC_FLUSH (byte-aligned, not
// final), and the strips' streams are concatenated into one zlib stream whose Adler-32 is
// combined from the strips' (adler32_combine). Strip boundaries are fixed, so the file is the
// same byte for byte whatever the number of threads. Each row gets the filter (None, Sub, Up,
// Average or Paeth) with the smallest sum of |signed residual bytes|, libpng's heuristic. Strips
// flow through a pipeline, encoded in parallel and written in order as they come, a few per
// thread in flight, so writing holds only a few strips' buffers.
//
// Error contract: false plus a one-line message (without the path; WriteImage prefixes it).
// The file at `path` is written directly; WriteImage writes to a temporary and renames.
#pragma once

#include "render/io/image_io.h"

#include <string>

namespace patchlight {

/// Rows per independently compressed strip (a 1920-wide 8-bit strip of 32 rows is 240 KB raw).
inline constexpr int kPngStripRows = 32;

/// Writes `image` (linear, premultiplied RGBA) to `path` as a PNG with `bits` (8 or 16) per
/// channel at zlib level `compression` (0–9, clamped), strips compressed on `threads` threads
/// (0: all cores; the file is the same for any count). No AOVs (the caller checks).
bool WritePng(const std::string& path, const Image& image, const ImageMetadata& metadata, int bits,
              int compression, int threads, std::string* error);

}  // namespace patchlight
