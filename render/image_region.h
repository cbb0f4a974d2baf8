// patchlight — render: regions of a frame. Render writes a region when RenderOptions::region
// asks for one (pbrt-v4's pixel bounds, [x0, x1) × [y0, y1)); this file parses them, cuts an
// image into them and assembles region images into the frame again (patchlight merge).
//
// Principles: a region image knows its place (Image::x, y) and its frame (fullWidth,
// fullHeight); assembly copies pixels, never blends them, so the frame it gives is bit for bit
// the one a single render gives when the regions cover it. Overlaps are allowed when the
// pixels they share are identical (every channel, compared as bits), refused otherwise.
//
// Error contract: false plus a one-line message; for a merge, naming the image (its name in
// RegionPart) and what is wrong: another frame size or channel set, a pixel that differs from
// an earlier image covering it, or the first pixel no image covers.
#pragma once

#include "render/image.h"
#include "render/options.h"

#include <span>
#include <string>
#include <string_view>

namespace patchlight {

/// Parses "X0,Y0,X1,Y1" (four integers, max exclusive) into *region. Only the syntax and
/// X0 < X1, Y0 < Y1 are checked here; Render checks that the region lies inside the frame.
bool ParseRegion(std::string_view text, PixelRegion* region, std::string* error);

/// "X0,Y0,X1,Y1", ParseRegion's syntax.
std::string FormatRegion(const PixelRegion& region);

/// The pixels of the frame `image` covers.
PixelRegion RegionOf(const Image& image);

/// The pixels of `image` inside `region` (frame coordinates, which must lie inside the image),
/// AOVs included, as a region image of the same frame.
Image CropImage(const Image& image, const PixelRegion& region);

/// One input of AssembleRegions: an image and the name its errors use (its file).
struct RegionPart {
  std::string name;
  const Image* image = nullptr;
};

/// Whether `part` can join `first` in an assembly: the same frame size and channels, and a
/// region inside the frame. False with AssembleRegions' one-line message otherwise.
bool RegionFits(const RegionPart& part, const RegionPart& first, std::string* error);

/// Assembles `parts` into their common frame (*frame: the whole frame, offset 0): see the
/// principles and the error contract above. *frame is left empty on failure.
bool AssembleRegions(std::span<const RegionPart> parts, Image* frame, std::string* error);

}  // namespace patchlight
